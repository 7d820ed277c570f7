//! Statistics of a runs table: each metric's moments and percentiles, the probability of
//! each way a run fails with its Wilson score interval, and the rank correlation of every
//! metric with every numeric input.
//!
//! - Mean and sample standard deviation (`n - 1`), over the runs that have the metric.
//! - Percentiles by linear interpolation between order statistics (position `p (n - 1)`:
//!   NumPy's default, Hyndman and Fan's type 7).
//! - Failure probability `k / n` per failure kind, with the Wilson score interval at 95 %
//!   (`z = 1.959964`): `(p + z^2/2n +- z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)`, which
//!   stays inside [0, 1] and is not degenerate at `k = 0` (Wilson 1927; Brown, Cai and
//!   DasGupta 2001 recommend it over the normal approximation).
//! - Spearman's rank correlation: Pearson's correlation of the ranks, ties given their mean
//!   rank, over the runs that have both values; `None` when either is constant.

use crate::output::table::{Table, Values};
use serde::Serialize;
use std::collections::BTreeMap;

pub const PERCENTILES: [f64; 5] = [1.0, 5.0, 50.0, 95.0, 99.0];
const Z95: f64 = 1.959_963_984_540_054;

/// One metric's distribution over the runs that have it. A statistic that is undefined (no
/// run has the metric; one run has no sd) is left out of `mc.json`, not written as `null`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricStats {
    pub count: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sd: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
    /// At [`PERCENTILES`], keyed `p1`, `p5`, `p50`, `p95`, `p99`.
    pub percentiles: BTreeMap<String, f64>,
}

/// How often one kind of failure happened.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailureRate {
    pub kind: String,
    pub count: usize,
    pub probability: f64,
    /// Wilson score interval at 95 %.
    pub wilson95: [f64; 2],
}

/// Mean and sample standard deviation (`None` for the sd of fewer than two values).
pub fn mean_sd(x: &[f64]) -> (Option<f64>, Option<f64>) {
    if x.is_empty() {
        return (None, None);
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let sd = (x.len() > 1).then(|| (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt());
    (Some(mean), sd)
}

/// The `p`-th percentile (0-100) of sorted values, type 7.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p / 100.0;
    let (i, frac) = (h.floor() as usize, h - h.floor());
    match sorted.get(i + 1) {
        Some(next) => sorted[i] + frac * (next - sorted[i]),
        None => sorted[i],
    }
}

pub fn metric_stats(values: &[Option<f64>]) -> MetricStats {
    let mut x: Vec<f64> = values.iter().flatten().copied().collect();
    x.sort_by(f64::total_cmp);
    let (mean, sd) = mean_sd(&x);
    let percentiles = if x.is_empty() {
        BTreeMap::new()
    } else {
        PERCENTILES.iter().map(|&p| (format!("p{p}"), percentile(&x, p))).collect()
    };
    MetricStats { count: x.len(), mean, sd, min: x.first().copied(), max: x.last().copied(), percentiles }
}

/// Wilson score interval at 95 % for `k` successes in `n` trials.
pub fn wilson95(k: usize, n: usize) -> [f64; 2] {
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = Z95 * Z95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z95 / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    [(centre - half).max(0.0), (centre + half).min(1.0)]
}

/// The failure rate of each kind named in the `failure` column, most frequent first.
pub fn failure_rates(failures: &[Option<String>]) -> Vec<FailureRate> {
    let n = failures.len();
    let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
    for f in failures.iter().flatten() {
        *counts.entry(f).or_default() += 1;
    }
    let mut rates: Vec<FailureRate> = counts
        .into_iter()
        .map(|(kind, count)| FailureRate {
            kind: kind.to_owned(),
            count,
            probability: count as f64 / n as f64,
            wilson95: wilson95(count, n),
        })
        .collect();
    rates.sort_by(|a, b| b.count.cmp(&a.count).then(a.kind.cmp(&b.kind)));
    rates
}

/// Ranks from 1, ties at their mean rank.
fn ranks(x: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && x[order[j + 1]] == x[order[i]] {
            j += 1;
        }
        let mean_rank = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            r[k] = mean_rank;
        }
        i = j + 1;
    }
    r
}

fn pearson(a: &[f64], b: &[f64]) -> Option<f64> {
    let (ma, _) = mean_sd(a);
    let (mb, _) = mean_sd(b);
    let (ma, mb) = (ma?, mb?);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    (va > 0.0 && vb > 0.0).then(|| (cov / (va * vb).sqrt()).clamp(-1.0, 1.0))
}

/// Spearman's rank correlation over the pairs where both are present.
pub fn spearman(a: &[Option<f64>], b: &[Option<f64>]) -> Option<f64> {
    let (x, y): (Vec<f64>, Vec<f64>) = a.iter().zip(b).filter_map(|(x, y)| Some(((*x)?, (*y)?))).unzip();
    if x.len() < 3 {
        return None;
    }
    pearson(&ranks(&x), &ranks(&y))
}

/// The statistics `mc.json` reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatchStats {
    /// The table's rows: the batch's `runs`, which its description (written beside these
    /// statistics) already holds, so not written a second time.
    #[serde(skip)]
    pub runs: usize,
    pub completed: usize,
    /// Takeoffs that released the UAV but ended before their climb-out was decided (counted
    /// as completed; the run was too short for the rule's time limit). Not in `mc.json`: the
    /// runs table has the empty `climb_out_complete` cells.
    #[serde(skip)]
    pub undecided_climb_outs: usize,
    pub metrics: BTreeMap<String, MetricStats>,
    pub failures: Vec<FailureRate>,
    /// Spearman's rho of each metric (outer key) with each numeric input (inner key), where
    /// it is defined (three or more runs with both, neither constant).
    #[serde(serialize_with = "defined_only")]
    pub sensitivity: BTreeMap<String, BTreeMap<String, Option<f64>>>,
}

impl BatchStats {
    /// The share of completed runs (for takeoffs: launched and climbed out) and its Wilson
    /// score interval at 95 %.
    pub fn completed_rate(&self) -> (f64, [f64; 2]) {
        let n = self.runs.max(1);
        (self.completed as f64 / n as f64, wilson95(self.completed, n))
    }
}

impl BatchStats {
    /// A landing batch's captures: how many of how many runs, the share and its Wilson score
    /// interval at 95 % (`None` for a batch without landings).
    pub fn capture_rate(&self) -> Option<(usize, usize, f64, [f64; 2])> {
        let m = self.metrics.get("captured").filter(|m| m.count > 0)?;
        let captured = (m.mean.unwrap_or(0.0) * m.count as f64).round() as usize;
        Some((captured, m.count, captured as f64 / m.count as f64, wilson95(captured, m.count)))
    }
}

/// The sensitivities without the undefined ones (no `null` in `mc.json`).
fn defined_only<S: serde::Serializer>(
    m: &BTreeMap<String, BTreeMap<String, Option<f64>>>,
    s: S,
) -> Result<S::Ok, S::Error> {
    let defined: BTreeMap<&String, BTreeMap<&String, f64>> = m
        .iter()
        .map(|(metric, by_input)| (metric, by_input.iter().filter_map(|(i, r)| Some((i, (*r)?))).collect()))
        .collect();
    serde::Serialize::serialize(&defined, s)
}

/// The statistics of `table`, whose columns `inputs` are the inputs.
pub fn batch_stats(table: &Table, inputs: &[String]) -> BatchStats {
    let floats = |name: &str| table.column(name).and_then(Values::floats);
    let status = match table.column("status") {
        Some(Values::Text(v)) => v.clone(),
        _ => Vec::new(),
    };
    let failures = match table.column("failure") {
        Some(Values::Text(v)) => v.clone(),
        _ => Vec::new(),
    };
    // Whole-number inputs too (a sweep over a count): a rank correlation needs only an order.
    let numeric_inputs: Vec<(&String, Vec<Option<f64>>)> =
        inputs.iter().filter_map(|name| Some((name, table.column(name)?.numbers()?))).collect();
    let mut metrics = BTreeMap::new();
    let mut sensitivity = BTreeMap::new();
    for m in super::METRICS {
        let Some(values) = floats(m.name) else { continue };
        metrics.insert(m.name.to_owned(), metric_stats(values));
        let rho = numeric_inputs.iter().map(|(name, x)| ((*name).clone(), spearman(x, values))).collect();
        sensitivity.insert(m.name.to_owned(), rho);
    }
    let released = floats("sep_t_s").unwrap_or_default();
    let verdicts = floats("climb_out_complete").unwrap_or_default();
    BatchStats {
        runs: table.rows(),
        completed: status.iter().filter(|s| s.as_deref() == Some("completed")).count(),
        undecided_climb_outs: released
            .iter()
            .zip(verdicts)
            .filter(|(s, v)| s.is_some() && v.is_none())
            .count(),
        metrics,
        failures: failure_rates(&failures),
        sensitivity,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xval_percentiles_match_numpy_linear() {
        // numpy.percentile([1, 2, 3, 4, 10], [1, 5, 50, 95, 99]) = 1.04, 1.2, 3, 8.8, 9.76
        let x = [1.0, 2.0, 3.0, 4.0, 10.0];
        let got: Vec<f64> = PERCENTILES.iter().map(|&p| percentile(&x, p)).collect();
        for (g, e) in got.iter().zip([1.04, 1.2, 3.0, 8.8, 9.76]) {
            assert!((g - e).abs() < 1e-12, "{got:?}");
        }
        assert_eq!(percentile(&[5.0], 99.0), 5.0);
    }

    #[test]
    fn xval_wilson_interval_matches_published_values() {
        // Brown, Cai & DasGupta (2001) / statsmodels proportion_confint(method="wilson"):
        // 0 of 10 -> [0, 0.2775]; 5 of 10 -> [0.2366, 0.7634]; 1 of 100 -> [0.00177, 0.05449].
        let close = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-4 && (a[1] - b[1]).abs() < 1e-4;
        assert!(close(wilson95(0, 10), [0.0, 0.27753]), "{:?}", wilson95(0, 10));
        assert!(close(wilson95(5, 10), [0.23659, 0.76341]), "{:?}", wilson95(5, 10));
        assert!(close(wilson95(1, 100), [0.00177, 0.05449]), "{:?}", wilson95(1, 100));
    }

    #[test]
    fn xval_spearman_matches_scipy_with_ties() {
        // scipy.stats.spearmanr([1, 2, 2, 3, 4], [2, 1, 4, 3, 5]): Pearson r of the mid-ranks
        // [1, 2.5, 2.5, 4, 5] and [2, 1, 4, 3, 5] = 0.6668859288553503 (computed by hand).
        let a = [1.0, 2.0, 2.0, 3.0, 4.0].map(Some);
        let b = [2.0, 1.0, 4.0, 3.0, 5.0].map(Some);
        assert!((spearman(&a, &b).unwrap() - 0.666_885_928_855_350_3).abs() < 1e-12);
        // Monotone but non-linear: exactly 1; a constant: none; missing pairs dropped.
        let x: Vec<Option<f64>> = (1..8).map(|i| Some(f64::from(i))).collect();
        let cubed: Vec<Option<f64>> = x.iter().map(|v| v.map(|v| v.powi(3))).collect();
        assert_eq!(spearman(&x, &cubed), Some(1.0));
        assert_eq!(spearman(&x, &[Some(1.0); 7]), None);
        let mut holes = cubed.clone();
        holes[2] = None;
        assert_eq!(spearman(&x, &holes), Some(1.0));
    }

    #[test]
    fn analytic_mean_sd_and_failure_rates() {
        let (m, s) = mean_sd(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(m, Some(5.0));
        assert!((s.unwrap() - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
        let f = [None, Some("track_end".to_owned()), Some("rail_contact".into()), Some("track_end".into())];
        let rates = failure_rates(&f);
        assert_eq!(rates[0].kind, "track_end");
        assert_eq!((rates[0].count, rates[0].probability), (2, 0.5));
        assert_eq!(rates[1].kind, "rail_contact");
    }
}
