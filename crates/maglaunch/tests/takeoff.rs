//! The UAV takeoff (paper section 5): calm air, head- and tailwind.

use maglaunch::launch::takeoff::{AfterSeparation, Mount, SeparationRule, Takeoff, TakeoffRun};
use maglaunch::models::wind::WindField;
use maglaunch::scenario::load_simulation;
use maglaunch::vehicle::uav::Uav;
use maglaunch_ode::{Method, Options};
use nalgebra::Vector3;

fn takeoff(wind_x: f64) -> (Takeoff, [f64; 13]) {
    let o: Vec<String> = [
        "cart.mass_kg=2.80",
        "cart.com.x_m=0.0",
        "cart.inertia_kg_m2.xx=0.0149",
        "cart.inertia_kg_m2.yy=0.0898",
        "cart.inertia_kg_m2.zz=0.1010",
        "aero.cda_m2=0.036",
        "motor.thrust_profile=[{until_s = 20.0, thrust_n = 50.0}]",
        "initial.height_m=0.00328",
        "motor.application_point.height_m=0.0543",
        "simulation.t_end_s=6.0",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let sim = load_simulation("paper-longitudinal", &o).unwrap();
    let mut cart = sim.dynamics.clone();
    cart.models.wind = WindField { constant_t_m_s: Vector3::new(wind_x, 0.0, 0.0), ..WindField::calm() };
    let mount = Mount {
        position_b_m: Vector3::new(0.0, 0.0, -0.10),
        incidence_rad: (0.12_f64 / 3.1).atan(),
        latch_force_n: 0.0,
    };
    let rule = SeparationRule { on_lift: true, airspeed_m_s: None, track_length_m: Some(60.0) };
    (Takeoff::new(cart, Uav::bullit(), mount, rule, AfterSeparation::Cut, 0.0), sim.initial_state)
}

fn fly(wind_x: f64) -> TakeoffRun {
    let (t, y0) = takeoff(wind_x);
    t.run(y0, 6.0, Options::new(Method::Dop853, 1e-8, 1e-10).max_step(0.01), 100.0).unwrap()
}

#[test]
fn xval_calm_takeoff_separates_as_in_the_paper() {
    let r = fly(0.0);
    let s = r.separation.expect("separation");
    eprintln!("{s:?} events {:?} stats {:?}", r.events, r.stats);
    assert!((s.t_s - 2.2).abs() < 0.1, "t {}", s.t_s);
}
