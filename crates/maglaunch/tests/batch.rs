//! Batch work: Monte Carlo determinism across threads and shards, its statistics against
//! closed forms, and the failure probability on a case whose rate is known.

use maglaunch::analysis::envelope::{find_limit, EnvelopeSpec};
use maglaunch::batch::montecarlo::MonteCarlo;
use maglaunch::batch::shards::{self, Shard};
use maglaunch::batch::stats::{batch_stats, mean_sd};
use maglaunch::batch::InputKind;
use maglaunch::batch::{self, Base, BatchOptions, Progress, Values};
use maglaunch::scenario::config::{
    ChoiceConfig, DispersionConfig, DistributionConfig, MonteCarloConfig, NormalConfig, TriangularConfig,
    UniformConfig,
};
use maglaunch::scenario::Scenario;

fn base(preset: &str) -> Base {
    Base::new(Scenario::load(preset, &[]).unwrap()).unwrap()
}

fn mc(base: &Base, runs: u64, dispersions: Vec<(&str, DistributionConfig)>) -> MonteCarlo {
    let dispersions =
        dispersions.into_iter().map(|(p, d)| DispersionConfig { path: p.into(), distribution: d }).collect();
    MonteCarlo::new(base, &MonteCarloConfig { runs, seed: 11, dispersions }).unwrap()
}

fn table_in_pool(threads: usize, base: &Base, m: &MonteCarlo, range: std::ops::Range<u64>) -> batch::Table {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        batch::montecarlo_table(base, m, range, &BatchOptions::default(), &Progress::default()).unwrap()
    })
}

#[test]
fn regress_montecarlo_is_bit_identical_for_threads_and_shards() {
    let b = base("paper-takeoff-calm");
    let m = mc(
        &b,
        12,
        vec![
            (
                "uav.mass_kg",
                DistributionConfig::Normal(NormalConfig { mean: None, sd: 0.02, lo: None, hi: None }),
            ),
            ("cart.com.x_m", DistributionConfig::Uniform(UniformConfig { lo: -0.01, hi: 0.01 })),
            (
                "wind.constant_m_s.0",
                DistributionConfig::Triangular(TriangularConfig { lo: -5.0, mode: 0.0, hi: 5.0 }),
            ),
        ],
    );
    let one = table_in_pool(1, &b, &m, 0..12);
    let two = table_in_pool(2, &b, &m, 0..12);
    assert_eq!(one.rows(), 12);
    assert_eq!(one.to_parquet().unwrap(), two.to_parquet().unwrap(), "1 and 2 threads");
    // Not a table of identical rows: the inputs and the separation times differ run to run.
    let sep = one.column("sep_t_s").and_then(Values::floats).unwrap();
    let distinct: std::collections::BTreeSet<u64> = sep.iter().flatten().map(|t| t.to_bits()).collect();
    assert_eq!(distinct.len(), 12, "{sep:?}");

    let dir = std::env::temp_dir().join(format!("maglaunch-mc-shards-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for index in 0..4 {
        let shard = Shard { index, count: 4 };
        let part = table_in_pool(2, &b, &m, shard.block(12));
        shards::write_shard(&dir, &shard, &part).unwrap();
    }
    let merged = shards::merge(&dir, 12).unwrap();
    assert_eq!(merged.to_parquet().unwrap(), one.to_parquet().unwrap(), "4 shards merged");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn xval_top_speed_statistics_follow_the_thrust_dispersion() {
    // paper-longitudinal: the cart alone under +T for 1 s, then -20 N. Nothing else pushes
    // it along the track (no drag), so its top speed is T * 1 s / m: linear in the thrust,
    // and its sample mean and standard deviation are the thrust's times 1 s / m.
    let b = base("paper-longitudinal");
    let (mean_n, sd_n, runs) = (20.0, 2.0, 200);
    let m = mc(
        &b,
        runs,
        vec![(
            "motor.thrust_profile.0.thrust_n",
            DistributionConfig::Normal(NormalConfig { mean: Some(mean_n), sd: sd_n, lo: None, hi: None }),
        )],
    );
    let table = table_in_pool(2, &b, &m, 0..runs);
    let thrust: Vec<f64> = table
        .column("motor.thrust_profile.0.thrust_n")
        .and_then(Values::floats)
        .unwrap()
        .iter()
        .flatten()
        .copied()
        .collect();
    let stats = batch_stats(&table, &["motor.thrust_profile.0.thrust_n".into()]);
    let speed = &stats.metrics["cart_max_speed_m_s"];
    assert_eq!(speed.count, runs as usize);
    // 1 s of thrust over the cart's mass.
    let k = 1.0 / b.scenario().launch().unwrap().cart.mass_kg;
    let (t_mean, t_sd) = mean_sd(&thrust);
    let (t_mean, t_sd) = (t_mean.unwrap(), t_sd.unwrap());
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(rel(speed.mean.unwrap(), k * t_mean) < 1e-5, "{:?} vs {}", speed.mean, k * t_mean);
    assert!(rel(speed.sd.unwrap(), k * t_sd) < 1e-4, "{:?} vs {}", speed.sd, k * t_sd);
    assert!(
        rel(speed.percentiles["p50"], k * maglaunch::batch::stats::percentile(&sorted(&thrust), 50.0)) < 1e-5
    );
    // The draws themselves: within 4 standard errors of the distribution's moments.
    assert!((t_mean - mean_n).abs() < 4.0 * sd_n / (runs as f64).sqrt(), "{t_mean}");
    assert!((t_sd - sd_n).abs() < 4.0 * sd_n / (2.0 * runs as f64).sqrt(), "{t_sd}");
    // The input drives the speed monotonically: rank correlation 1.
    let rho = stats.sensitivity["cart_max_speed_m_s"]["motor.thrust_profile.0.thrust_n"].unwrap();
    assert!((rho - 1.0).abs() < 1e-12, "{rho}");
}

fn sorted(x: &[f64]) -> Vec<f64> {
    let mut v = x.to_vec();
    v.sort_by(f64::total_cmp);
    v
}

#[test]
fn xval_failure_probability_matches_the_fraction_beyond_the_envelope_limit() {
    // The CoM limit of paper-longitudinal (envelope search), then a uniform CoM offset that
    // straddles it: the failure rate is the fraction of the interval beyond the limit.
    let spec = EnvelopeSpec::new("cart.com.x_m", 0.0, 0.5, 1e-4);
    let limit = find_limit(&base("paper-longitudinal"), &spec).unwrap().limit;
    let (lo, hi) = (limit - 0.03, limit + 0.01);
    let true_rate = (hi - limit) / (hi - lo);
    let b = base("paper-longitudinal");
    let runs = 400;
    let m = mc(&b, runs, vec![("cart.com.x_m", DistributionConfig::Uniform(UniformConfig { lo, hi }))]);
    let table = table_in_pool(2, &b, &m, 0..runs);
    let stats = batch_stats(&table, &["cart.com.x_m".into()]);
    assert_eq!(stats.failures.len(), 1, "{:?}", stats.failures);
    let f = &stats.failures[0];
    assert!(f.wilson95[0] <= true_rate && true_rate <= f.wilson95[1], "{true_rate} outside {:?}", f.wilson95);
    // Each failing run is one beyond the limit (to the envelope's bracket), and vice versa.
    let x = table.column("cart.com.x_m").and_then(Values::floats).unwrap();
    let Some(Values::Text(status)) = table.column("status") else { panic!("status column") };
    for (x, s) in x.iter().zip(status) {
        let (x, failed) = (x.unwrap(), s.as_deref() == Some("failed"));
        if (x - limit).abs() > 1e-4 {
            assert_eq!(failed, x > limit, "x = {x}, limit {limit}");
        }
    }
    assert_eq!(f.count, status.iter().filter(|s| s.as_deref() == Some("failed")).count());
}

#[test]
fn regress_every_shard_of_a_word_choice_has_text_columns_and_a_mixed_choice_is_refused() {
    // Column kinds come from the dispersion, not from what one shard drew, so every one-run
    // shard of a choice of words is text and the merge equals the whole. A choice that mixes
    // a number with a word is refused before any run: a numeric field takes no word (it ran,
    // and every run that drew the word was invalid, with exit 0).
    let b = base("paper-longitudinal");
    let words = vec![toml::Value::String("dopri5".into()), toml::Value::String("dop853".into())];
    let m = mc(&b, 20, vec![("solver.method", DistributionConfig::Choice(ChoiceConfig { values: words }))]);
    assert_eq!(m.input_kinds(), [InputKind::Text]);
    let kinds: Vec<bool> = (0..20)
        .map(|i| {
            let t = table_in_pool(1, &b, &m, i..i + 1);
            matches!(t.column("solver.method"), Some(Values::Text(_)))
        })
        .collect();
    assert!(kinds.iter().all(|&text| text), "every one-run shard has a text column: {kinds:?}");
    let whole = table_in_pool(2, &b, &m, 0..20);
    let Some(Values::Text(cells)) = whole.column("solver.method") else { panic!("text column") };
    assert!(
        cells.iter().any(|c| c.as_deref() == Some("dopri5"))
            && cells.iter().any(|c| c.as_deref() == Some("dop853"))
    );
    let mixed = vec![toml::Value::Float(1.4), toml::Value::String("heavy".into())];
    let cfg = MonteCarloConfig {
        runs: 4,
        seed: 1,
        dispersions: vec![DispersionConfig {
            path: "cart.mass_kg".into(),
            distribution: DistributionConfig::Choice(ChoiceConfig { values: mixed }),
        }],
    };
    let refused = MonteCarlo::new(&b, &cfg).unwrap_err().to_string();
    assert!(refused.contains("`\"heavy\"` is not one"), "{refused}");
    let numeric = mc(
        &b,
        4,
        vec![(
            "cart.mass_kg",
            DistributionConfig::Choice(ChoiceConfig { values: vec![1.4.into(), 1.5.into()] }),
        )],
    );
    assert_eq!(numeric.input_kinds(), [InputKind::Float], "a choice of numbers is a number column");
}

#[test]
fn regress_a_list_column_of_seeds_runs_each_seed_exactly() {
    // A whole-number column is read as integers (it was read as floats, which the seed
    // field refuses: every run of a seed list was refused). Each run then has its own seed's
    // gusts: two seeds, two different top speeds.
    use maglaunch::batch::sweep::RunList;
    let b = base("mc-takeoff-dispersions");
    let list = RunList::parse(&b, "seeds.csv", "wind.turbulence.seed\n5\n9007199254740991\n").unwrap();
    let seeds: Vec<_> = list.rows.iter().map(|r| r[0].clone()).collect();
    let int = |i| batch::ParamValue::Other(toml::Value::Integer(i));
    assert_eq!(seeds, [int(5), int(9_007_199_254_740_991)]);
    let opts = BatchOptions::default();
    let speeds: Vec<f64> = list
        .rows
        .iter()
        .map(|r| {
            let m = batch::run_one(&b, &[(list.paths[0].clone(), r[0].clone())], &opts);
            // Run, not refused (the uncontrolled glider may fail its climb-out: a verdict).
            assert_ne!(m.outcome, batch::Outcome::Error, "{:?}", m.message);
            let at = batch::METRICS.iter().position(|m| m.name == "sep_t_s").unwrap();
            m.values[at].unwrap()
        })
        .collect();
    assert_ne!(speeds[0], speeds[1], "the seeds give different wind");
}

#[test]
fn regress_a_turbulent_montecarlo_is_bit_identical_on_one_and_two_threads() {
    // Each run's turbulence seed is drawn; its wind is a function of the seed and time alone,
    // so the thread a run lands on changes nothing.
    let b = base("mc-takeoff-dispersions");
    let seeds =
        DistributionConfig::Integer(maglaunch::scenario::config::IntegerConfig { lo: 1, hi: 1_000_000 });
    let m = mc(&b, 8, vec![("wind.turbulence.seed", seeds)]);
    let one = table_in_pool(1, &b, &m, 0..8);
    let two = table_in_pool(2, &b, &m, 0..8);
    assert_eq!(one.to_parquet().unwrap(), two.to_parquet().unwrap(), "1 and 2 threads");
    let sep = one.column("sep_t_s").and_then(Values::floats).unwrap();
    let distinct: std::collections::BTreeSet<u64> = sep.iter().flatten().map(|t| t.to_bits()).collect();
    assert_eq!(distinct.len(), 8, "every seed its own gusts: {sep:?}");
}
