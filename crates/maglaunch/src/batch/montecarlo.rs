//! Monte Carlo dispersions: every run's inputs drawn from its own random stream.
//!
//! Run `i` of a Monte Carlo with seed `s` draws from ChaCha8 keyed by `s` on stream `i`
//! (`rand_chacha`'s 64-bit stream id: a counter-based generator, each stream independent and
//! reachable without drawing the others), its dispersions in the order the scenario lists
//! them. A run's inputs therefore depend only on `(s, i)`: the same for any number of
//! threads, any shard layout, and any subset of runs re-run after a crash.
//!
//! Distributions (`rand_distr`): normal (mean default: the scenario's value; optional
//! truncation to `[lo, hi]` by rejection), uniform on `[lo, hi)`,
//! triangular, whole numbers uniform on `lo..=hi`, and an equally likely choice from a list.

use super::params::{Base, ParamPath, ParamValue, MAX_EXACT_WHOLE};
use super::{InputKind, RunInputs};
use crate::scenario::config::{
    ChoiceConfig, DistributionConfig, IntegerConfig, MonteCarloConfig, NormalConfig, TriangularConfig,
    UniformConfig,
};
use crate::scenario::{Config, Problem, ScenarioError, ValidationError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal, Triangular, Uniform};

/// Most runs one Monte Carlo may have.
pub const MAX_RUNS: u64 = 100_000_000;

/// A checked distribution, ready to draw.
#[derive(Debug, Clone)]
enum Draw {
    Normal { dist: Normal<f64>, lo: f64, hi: f64 },
    Uniform(Uniform<f64>),
    Triangular(Triangular<f64>),
    Integer(Uniform<i64>),
    Choice(Vec<toml::Value>),
}

/// A Monte Carlo, checked against its base scenario.
#[derive(Debug, Clone)]
pub struct MonteCarlo {
    pub runs: u64,
    pub seed: u64,
    /// The table it was made from (recorded in its output's origin).
    pub config: MonteCarloConfig,
    paths: Vec<ParamPath>,
    draws: Vec<Draw>,
}

/// The `[montecarlo]` table of the base scenario, if it has one.
pub fn config_of(base: &Base) -> Option<&MonteCarloConfig> {
    match &base.scenario().config {
        Config::Launch(c) => c.montecarlo.as_ref(),
        Config::FreeFlight(c) => c.montecarlo.as_ref(),
    }
}

impl MonteCarlo {
    /// Checks `cfg` against `base`: every path a field, every distribution well formed; all
    /// problems at once.
    pub fn new(base: &Base, cfg: &MonteCarloConfig) -> Result<Self, ScenarioError> {
        let mut problems = Vec::new();
        let mut problem = |path: String, value: String, allowed: &str| {
            problems.push(Problem { path, value, allowed: allowed.to_owned() })
        };
        if !(1..=MAX_RUNS).contains(&cfg.runs) {
            problem("montecarlo.runs".into(), cfg.runs.to_string(), "1 to 100000000");
        }
        if i64::try_from(cfg.seed).is_err() {
            // The resolved scenario a plan's shards read back is TOML, whose integers are i64.
            problem("montecarlo.seed".into(), cfg.seed.to_string(), "0 to 9223372036854775807 (2^63 - 1)");
        }
        let (mut paths, mut draws, set) = (Vec::new(), Vec::new(), base.set_paths());
        for (k, d) in cfg.dispersions.iter().enumerate() {
            let at = format!("montecarlo.dispersion[{k}]");
            let path = match base.path(&d.path) {
                Ok(p) => p,
                Err(e) => {
                    problem(
                        format!("{at}.path"),
                        format!("{:?}", d.path),
                        &format!("a field of the scenario ({e})"),
                    );
                    continue;
                }
            };
            if paths.contains(&path) {
                problem(format!("{at}.path"), format!("{:?}", d.path), "a path no other dispersion names");
                continue;
            }
            let centred_on_base =
                matches!(d.distribution, DistributionConfig::Normal(NormalConfig { mean: None, .. }));
            if !centred_on_base && set.contains(&path.as_str()) {
                problem(
                    format!("{at}.path"),
                    format!("{:?}", d.path),
                    "a path no --set fixes (this distribution ignores the scenario's value, so the --set one would be lost; only a normal without `mean` is centred on it)",
                );
                continue;
            }
            let draw =
                draw_of(base, &path, &d.distribution).map_err(|(value, allowed)| (value, allowed.to_owned()));
            match draw.and_then(|draw| fits_field(base, &path, &d.distribution).map(|()| draw)) {
                Ok(draw) => {
                    paths.push(path);
                    draws.push(draw);
                }
                Err((value, allowed)) => problem(at, value, &allowed),
            }
        }
        if cfg.dispersions.is_empty() {
            problem("montecarlo.dispersion".into(), "[]".into(), "at least one dispersion");
        }
        if !problems.is_empty() {
            let origin = format!("`{}` [montecarlo]", base.scenario().name());
            return Err(ScenarioError::Invalid { origin, problems: ValidationError { problems } });
        }
        Ok(Self { runs: cfg.runs, seed: cfg.seed, config: cfg.clone(), paths, draws })
    }

    pub fn paths(&self) -> &[ParamPath] {
        &self.paths
    }

    /// Each input column's kind, by its dispersion (not by the values a block happened to
    /// draw), so that every shard and block of a batch has the columns of the whole batch:
    /// whole numbers for an integer dispersion (and a choice of integers), text for a choice
    /// with a value that is not a number, numbers otherwise.
    pub fn input_kinds(&self) -> Vec<InputKind> {
        self.draws
            .iter()
            .map(|d| match d {
                Draw::Integer(_) => InputKind::Int,
                Draw::Choice(values) => InputKind::of(
                    values.iter().map(|v| ParamValue::Other(v.clone())).collect::<Vec<_>>().iter(),
                ),
                _ => InputKind::Float,
            })
            .collect()
    }

    /// The inputs of run `index`: its own stream's draws.
    pub fn run(&self, index: u64) -> RunInputs {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(index);
        let values = self.paths.iter().cloned().zip(self.draws.iter().map(|d| d.sample(&mut rng))).collect();
        RunInputs { index, values }
    }

    /// The inputs of runs `range` (a shard's block, or all).
    pub fn runs_in(&self, range: std::ops::Range<u64>) -> Vec<RunInputs> {
        range.map(|i| self.run(i)).collect()
    }
}

type Bad = (String, &'static str);

/// Whether every value the distribution may give is a value of the field at `path` (checked before any
/// run: a uniform on a seed would make every run invalid): continuous draws need a field that
/// takes fractions, whole draws one that takes whole numbers (and stay within what the runs
/// table holds exactly), and every choice is a value of the field.
fn fits_field(base: &Base, path: &ParamPath, d: &DistributionConfig) -> Result<(), (String, String)> {
    let problem = |allowed: String| Err((as_written(d), allowed));
    match d {
        DistributionConfig::Normal(_)
        | DistributionConfig::Uniform(_)
        | DistributionConfig::Triangular(_) => {
            if !base.accepts(path, &ParamValue::Number(0.5)) {
                return problem(format!(
                    "a distribution of whole numbers (`integer = {{ lo, hi }}`): `{path}` takes whole numbers only"
                ));
            }
        }
        DistributionConfig::Integer(IntegerConfig { lo, hi }) => {
            if lo.unsigned_abs() > MAX_EXACT_WHOLE.unsigned_abs()
                || hi.unsigned_abs() > MAX_EXACT_WHOLE.unsigned_abs()
            {
                return problem(format!(
                    "whole numbers within +-{MAX_EXACT_WHOLE} (2^53 - 1, what the runs table keeps exactly)"
                ));
            }
            if !base.accepts(path, &ParamValue::Other(toml::Value::Integer(*lo))) {
                return problem(format!(
                    "a distribution of values `{path}` takes (it takes no whole number)"
                ));
            }
        }
        DistributionConfig::Choice(ChoiceConfig { values }) => {
            if let Some(v) = values.iter().find(|v| !base.accepts(path, &ParamValue::Other((*v).clone()))) {
                return problem(format!("values `{path}` takes (`{v}` is not one)"));
            }
        }
    }
    Ok(())
}

/// A distribution as the scenario writes it (`normal = { sd = -0.1 }`), for messages.
fn as_written(d: &DistributionConfig) -> String {
    match toml::Value::try_from(d) {
        Ok(toml::Value::Table(t)) => {
            t.iter().map(|(k, v)| format!("{k} = {v}")).collect::<Vec<_>>().join(", ")
        }
        _ => format!("{d:?}"),
    }
}

fn draw_of(base: &Base, path: &ParamPath, d: &DistributionConfig) -> Result<Draw, Bad> {
    let finite = |x: f64| x.is_finite();
    match d {
        DistributionConfig::Normal(NormalConfig { mean, sd, lo, hi }) => {
            let scenario_mean = mean.is_none().then(|| base.number_at(path));
            let mean = mean.or(scenario_mean.flatten());
            // A mean from the scenario is part of what is refused: name its field and value.
            let written = || match scenario_mean {
                Some(at) => {
                    let at = at.map_or("not a number".to_owned(), |v| v.to_string());
                    format!("{} about the scenario's {path} = {at}", as_written(d))
                }
                None => as_written(d),
            };
            let Some(mean) = mean.filter(|m| finite(*m)) else {
                return Err((
                    as_written(d),
                    "a normal with a finite mean (or a number in the scenario at its path)",
                ));
            };
            let (lo, hi) = (lo.unwrap_or(f64::NEG_INFINITY), hi.unwrap_or(f64::INFINITY));
            // The window keeps at least 0.1 sd of mean +- 3 sd: an acceptance of 4e-4 or more.
            let overlap = hi.min(mean + 3.0 * sd) - lo.max(mean - 3.0 * sd);
            let reachable = lo < hi && overlap >= 0.1 * sd;
            if !(finite(*sd) && *sd > 0.0) || lo.is_nan() || hi.is_nan() || !reachable {
                return Err((
                    written(),
                    "a normal with finite sd > 0; truncated, lo < hi keeping 0.1 sd or more of mean +- 3 sd",
                ));
            }
            let dist = Normal::new(mean, *sd).map_err(|_| (written(), "a valid normal"))?;
            Ok(Draw::Normal { dist, lo, hi })
        }
        DistributionConfig::Uniform(UniformConfig { lo, hi }) => {
            let ok = finite(*lo) && finite(*hi) && lo < hi;
            let u = Uniform::new(*lo, *hi).ok().filter(|_| ok);
            u.map(Draw::Uniform).ok_or((as_written(d), "a uniform with finite lo < hi"))
        }
        DistributionConfig::Triangular(TriangularConfig { lo, mode, hi }) => {
            let ok = [lo, mode, hi].iter().all(|x| finite(**x)) && lo < hi && (lo..=hi).contains(&mode);
            let t = Triangular::new(*lo, *hi, *mode).ok().filter(|_| ok);
            t.map(Draw::Triangular)
                .ok_or((as_written(d), "a triangular with finite lo <= mode <= hi, lo < hi"))
        }
        DistributionConfig::Integer(IntegerConfig { lo, hi }) => {
            let u = Uniform::new_inclusive(*lo, *hi).ok();
            u.map(Draw::Integer).ok_or((as_written(d), "whole numbers with lo <= hi"))
        }
        DistributionConfig::Choice(ChoiceConfig { values }) => {
            if values.is_empty() {
                return Err(("values = []".into(), "a choice of at least one value"));
            }
            Ok(Draw::Choice(values.clone()))
        }
    }
}

impl Draw {
    fn sample(&self, rng: &mut ChaCha8Rng) -> ParamValue {
        match self {
            Draw::Normal { dist, lo, hi } => {
                // Rejection: `new` keeps the acceptance at 4e-4 or more, so that 10^6 draws all
                // falling outside has a chance below e^-400; the clamp is never reached.
                for _ in 0..1_000_000 {
                    let x = dist.sample(rng);
                    if (*lo..=*hi).contains(&x) {
                        return ParamValue::Number(x);
                    }
                }
                ParamValue::Number(dist.mean().clamp(*lo, *hi))
            }
            Draw::Uniform(u) => ParamValue::Number(u.sample(rng)),
            Draw::Triangular(t) => ParamValue::Number(t.sample(rng)),
            Draw::Integer(u) => ParamValue::Other(toml::Value::Integer(u.sample(rng))),
            Draw::Choice(values) => ParamValue::Other(values[rng.random_range(0..values.len())].clone()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::config::DispersionConfig;
    use crate::scenario::Scenario;

    fn base() -> Base {
        Base::new(Scenario::load("paper-longitudinal", &[]).unwrap()).unwrap()
    }

    fn cfg(dispersions: Vec<(&str, DistributionConfig)>) -> MonteCarloConfig {
        let dispersions = dispersions
            .into_iter()
            .map(|(p, d)| DispersionConfig { path: p.into(), distribution: d })
            .collect();
        MonteCarloConfig { runs: 4000, seed: 7, dispersions }
    }

    #[test]
    fn analytic_streams_depend_only_on_seed_and_index() {
        let b = base();
        let mc = MonteCarlo::new(
            &b,
            &cfg(vec![("cart.mass_kg", DistributionConfig::Uniform(UniformConfig { lo: 1.0, hi: 2.0 }))]),
        )
        .unwrap();
        assert_eq!(mc.run(17), mc.runs_in(10..20)[7]);
        assert_ne!(mc.run(17), mc.run(18));
        let other_seed = MonteCarlo { seed: 8, ..mc.clone() };
        assert_ne!(mc.run(17), other_seed.run(17));
    }

    #[test]
    fn analytic_draws_follow_their_distributions() {
        let b = base();
        let c = cfg(vec![
            (
                "cart.mass_kg",
                DistributionConfig::Normal(NormalConfig { mean: None, sd: 0.05, lo: None, hi: Some(1.408) }),
            ),
            (
                "cart.com.x_m",
                DistributionConfig::Triangular(TriangularConfig { lo: 0.0, mode: 0.0, hi: 0.003 }),
            ),
            (
                "track.on_contact",
                DistributionConfig::Choice(ChoiceConfig { values: vec!["stop".into(), "penalty".into()] }),
            ),
            (
                "motor.thrust_profile.0.thrust_n",
                DistributionConfig::Integer(IntegerConfig { lo: 19, hi: 21 }),
            ),
        ]);
        let mc = MonteCarlo::new(&b, &c).unwrap();
        let runs = mc.runs_in(0..4000);
        let col = |k: usize| runs.iter().map(|r| r.values[k].1.clone()).collect::<Vec<_>>();
        let mass: Vec<f64> = col(0).iter().map(|v| v.as_f64().unwrap()).collect();
        // A normal truncated at its mean: a half normal below 1.408, mean 1.408 - sd sqrt(2/pi).
        assert!(mass.iter().all(|&m| m <= 1.408));
        let mean = mass.iter().sum::<f64>() / 4000.0;
        let expected = 1.408 - 0.05 * (2.0 / std::f64::consts::PI).sqrt();
        assert!((mean - expected).abs() < 4.0 * 0.05 * 0.6 / 4000f64.sqrt(), "{mean} vs {expected}");
        // Triangular on [0, 3 mm] with its mode at 0: mean 1 mm.
        let com = col(1).iter().map(|v| v.as_f64().unwrap()).sum::<f64>() / 4000.0;
        assert!((com - 0.001).abs() < 4.0 * 0.000707 / 4000f64.sqrt(), "{com}");
        let stops = col(2).iter().filter(|v| v.to_text() == "stop").count();
        assert!((stops as f64 - 2000.0).abs() < 4.0 * 31.7, "{stops}");
        let ints: Vec<f64> = col(3).iter().map(|v| v.as_f64().unwrap()).collect();
        assert!(
            ints.iter().all(|x| [19.0, 20.0, 21.0].contains(x))
                && ints.contains(&19.0)
                && ints.contains(&21.0)
        );
    }

    #[test]
    fn analytic_bad_dispersions_are_listed_together() {
        let b = base();
        let c = cfg(vec![
            (
                "cart.mass_kg",
                DistributionConfig::Normal(NormalConfig { mean: None, sd: -1.0, lo: None, hi: None }),
            ),
            ("cart.nope", DistributionConfig::Uniform(UniformConfig { lo: 0.0, hi: 1.0 })),
            ("cart.com.x_m", DistributionConfig::Uniform(UniformConfig { lo: 1.0, hi: 1.0 })),
            ("cart.com.y_m", DistributionConfig::Choice(ChoiceConfig { values: vec![] })),
        ]);
        let e = MonteCarlo::new(&b, &MonteCarloConfig { runs: 0, ..c }).unwrap_err().to_string();
        for needle in
            ["montecarlo.runs", "dispersion[0]", "dispersion[1].path", "dispersion[2]", "dispersion[3]"]
        {
            assert!(e.contains(needle), "{needle} missing in {e}");
        }
    }
}
