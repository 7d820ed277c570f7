//! Benchmarks: the cart's right-hand side with the closed-form law and with the field model,
//! and whole runs (2 s of simulated time at rtol 1e-8, 1 kHz output): `paper-longitudinal`
//! (closed form), the same with the field model, `paper-lateral`, and the calm takeoff
//! (`paper-takeoff-calm`: cart and UAV, 6 s).
//! Run with `cargo bench -p maglaunch --bench launch`.

use criterion::{criterion_group, criterion_main, Criterion};
use maglaunch::launch::Simulation;
use maglaunch::scenario::load_simulation;
use maglaunch_ode::OdeSystem;
use std::hint::black_box;

fn sim(name: &str, overrides: &[&str]) -> Simulation {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    load_simulation(name, &o).unwrap()
}

/// The field model on the longitudinal scenario: same cart, same motion, zero-field cooled.
const FIELD: &[&str] = &["levitation.model=field"];

fn rhs(c: &mut Criterion) {
    for (label, s) in [
        ("cart_rhs_closed_form", sim("paper-longitudinal", &[])),
        ("cart_rhs_field_model", sim("paper-longitudinal", FIELD)),
    ] {
        let mut y = s.initial_state;
        y[0] = 3.0; // mid-track, moving, pitched, off centre: every model active
        y[1] = 0.001;
        y[7] = 8.0;
        y[11] = 0.05;
        let mut dy = [0.0; 13];
        let cart = s.cart().expect("a cart scenario");
        c.bench_function(label, |b| b.iter(|| cart.rhs(black_box(0.5), black_box(&y), &mut dy)));
    }
}

fn runs(c: &mut Criterion) {
    let cases = [
        ("paper_longitudinal_run", sim("paper-longitudinal", &[])),
        ("paper_longitudinal_run_10hz_output", sim("paper-longitudinal", &["simulation.output_rate_hz=10"])),
        ("paper_longitudinal_field_model_run", sim("paper-longitudinal", FIELD)),
        ("paper_lateral_run", sim("paper-lateral", &[])),
        ("paper_takeoff_calm_run", sim("paper-takeoff-calm", &[])),
    ];
    for (label, s) in cases {
        c.bench_function(label, |b| b.iter(|| black_box(&s).run().unwrap()));
    }
}

criterion_group!(benches, rhs, runs);
criterion_main!(benches);
