//! Wall-clock benchmark of the batch path (see `benches/README.md`): N calm takeoffs as a
//! Monte Carlo (thrust scattered +-10 %), metrics only, on every core.
//!
//! `cargo run --release -p maglaunch --example batch_bench -- [N] [THREADS] [PATH=VALUE ...]`
//! (default 10000, every core; overrides of the base scenario, e.g. `solver.atol=1e-8`); prints
//! runs per second and the projected time of 10^5 runs.
use maglaunch::batch::{self, montecarlo::MonteCarlo, Base, BatchOptions, Progress};
use maglaunch::scenario::config::{DispersionConfig, DistributionConfig, MonteCarloConfig, UniformConfig};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let threads: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let overrides: Vec<String> = args.iter().skip(3).cloned().collect();
    let base =
        Base::new(maglaunch::scenario::Scenario::load("paper-takeoff-calm", &overrides).unwrap()).unwrap();
    let spread = DistributionConfig::Uniform(UniformConfig { lo: 45.0, hi: 55.0 });
    let dispersions =
        vec![DispersionConfig { path: "motor.thrust_profile.0.thrust_n".into(), distribution: spread }];
    let mc = MonteCarlo::new(&base, &MonteCarloConfig { runs: n, seed: 1, dispersions }).unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let (opts, progress) = (BatchOptions::default(), Progress::default());
    let started = Instant::now();
    let table = pool.install(|| batch::montecarlo_table(&base, &mc, 0..n, &opts, &progress).unwrap());
    let wall = started.elapsed().as_secs_f64();
    let completed = match table.column("status") {
        Some(batch::Values::Text(s)) => s.iter().filter(|s| s.as_deref() == Some("completed")).count(),
        _ => 0,
    };
    println!(
        "{n} calm takeoffs on {} threads: {wall:.2} s, {:.0} runs/s ({completed} completed); 10^5 runs would take {:.0} s",
        pool.current_num_threads(),
        n as f64 / wall,
        1e5 * wall / n as f64
    );
}
