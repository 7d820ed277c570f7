use maglaunch::scenario::load_simulation;
fn main() {
    let sim = load_simulation("paper-lateral", &[]).unwrap();
    let f = sim.dynamics.levitation.field().unwrap();
    println!("range {:?}", f.table.range_m());
    println!("eval {:?}", f.table.eval(0.002, 0.003));
    println!("m {} c {}", f.moment_up_a_m2, f.vertical_damping_n_s_m);
}
