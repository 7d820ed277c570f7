//! Benchmarks: the cart's right-hand side, and the whole `paper-longitudinal` run (2 s of
//! simulated time at rtol 1e-8, 1 kHz output), the figure behind "10^5 launches in minutes".
//! Run with `cargo bench -p maglaunch --bench launch`.

use criterion::{criterion_group, criterion_main, Criterion};
use maglaunch::scenario::load_simulation;
use maglaunch_ode::OdeSystem;
use std::hint::black_box;

fn rhs(c: &mut Criterion) {
    let sim = load_simulation("paper-longitudinal", &[]).unwrap();
    let mut y = sim.initial_state;
    y[0] = 3.0; // mid-track, moving, pitched: every model active
    y[7] = 8.0;
    y[11] = 0.05;
    let mut dy = [0.0; 13];
    c.bench_function("cart_rhs", |b| b.iter(|| sim.dynamics.rhs(black_box(0.5), black_box(&y), &mut dy)));
}

fn paper_longitudinal(c: &mut Criterion) {
    let sim = load_simulation("paper-longitudinal", &[]).unwrap();
    c.bench_function("paper_longitudinal_run", |b| b.iter(|| black_box(&sim).run().unwrap()));
    let coarse = load_simulation("paper-longitudinal", &["simulation.output_rate_hz=10".into()]).unwrap();
    c.bench_function("paper_longitudinal_run_10hz_output", |b| b.iter(|| black_box(&coarse).run().unwrap()));
}

criterion_group!(benches, rhs, paper_longitudinal);
criterion_main!(benches);
