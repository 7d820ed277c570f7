//! Profiling aid: evaluates the cart's RHS many times (`valgrind --tool=callgrind`).
use maglaunch::scenario::load_simulation;
use maglaunch_ode::OdeSystem;
use std::hint::black_box;

fn main() {
    let sim = load_simulation("paper-longitudinal", &[]).unwrap();
    let mut y = sim.initial_state;
    y[0] = 3.0;
    y[7] = 8.0;
    y[11] = 0.05;
    let mut dy = [0.0; 13];
    for i in 0..200_000 {
        y[2] = -0.0066 - 1e-9 * f64::from(i % 7);
        sim.dynamics.rhs(black_box(0.5), black_box(&y), &mut dy);
        black_box(&dy);
    }
}
