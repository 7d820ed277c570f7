//! Instruction-count probe for `valgrind --tool=callgrind` (see `benches/README.md`).
//!
//! `instr_probe rhs N`: N evaluations of the cart's RHS (paper-longitudinal, moving state).
//! `instr_probe run PRESET K [PATH=VALUE ...]`: K whole runs of a preset (integration and
//! observation, no I/O); `simulation.output_rate_hz=1` leaves the integration alone.
//! `instr_probe batch PRESET K`: K runs of a Monte Carlo over the preset (thrust scattered
//! +-10 %) through the batch path: inputs by path, typing, validation, build, run at the
//! batch's 100 Hz, metrics (one thread).
//! One unit of work costs the difference of two counts (N and 2N, or K = 1 and K = 2), so
//! loading, building and process start-up cancel out.
use maglaunch::scenario::load_simulation;
use maglaunch_ode::OdeSystem;
use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage =
        "usage: instr_probe rhs N | instr_probe run PRESET K [PATH=VALUE ...] | instr_probe batch PRESET K";
    match args.get(1).map(String::as_str) {
        Some("rhs") => {
            let n: u32 = args.get(2).and_then(|s| s.parse().ok()).expect(usage);
            let sim = load_simulation("paper-longitudinal", &[]).unwrap();
            let mut y = sim.initial_state;
            y[0] = 3.0;
            y[1] = 0.001;
            y[7] = 8.0;
            y[11] = 0.05;
            let mut dy = [0.0; 13];
            for i in 0..n {
                y[2] = -0.0066 - 1e-9 * f64::from(i % 7);
                sim.cart().expect("a cart scenario").rhs(black_box(0.5), black_box(&y), &mut dy);
                black_box(&dy);
            }
        }
        Some("run") => {
            let preset = args.get(2).expect(usage);
            let k: u32 = args.get(3).and_then(|s| s.parse().ok()).expect(usage);
            let overrides: Vec<String> = args[4..].to_vec();
            let sim = load_simulation(preset, &overrides).unwrap();
            for _ in 0..k {
                black_box(sim.run().unwrap());
            }
        }
        Some("batch") => {
            use maglaunch::batch::{self, montecarlo::MonteCarlo, Base, BatchOptions, Progress};
            use maglaunch::scenario::config::{
                DispersionConfig, DistributionConfig, MonteCarloConfig, UniformConfig,
            };
            let preset = args.get(2).expect(usage);
            let k: u64 = args.get(3).and_then(|s| s.parse().ok()).expect(usage);
            let base = Base::new(maglaunch::scenario::Scenario::load(preset, &[]).unwrap()).unwrap();
            let path = "motor.thrust_profile.0.thrust_n";
            let nominal = base.number_at(&base.path(path).unwrap()).unwrap();
            let spread = DistributionConfig::Uniform(UniformConfig { lo: 0.9 * nominal, hi: 1.1 * nominal });
            let cfg = MonteCarloConfig {
                runs: k,
                seed: 1,
                dispersions: vec![DispersionConfig { path: path.into(), distribution: spread }],
            };
            let mc = MonteCarlo::new(&base, &cfg).unwrap();
            let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
            let (opts, progress) = (BatchOptions::default(), Progress::default());
            black_box(pool.install(|| batch::montecarlo_table(&base, &mc, 0..k, &opts, &progress).unwrap()));
        }
        _ => panic!("{usage}"),
    }
}
