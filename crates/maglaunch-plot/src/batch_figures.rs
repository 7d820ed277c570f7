//! Figures of a batch's runs table: histograms of the key metrics, the empirical CDF of the
//! separation airspeed margin (with the 1.3 x stall line), and each input against the key
//! metrics (scatter). Runs without a value (no separation, an error) are left out and
//! counted in the panel's title.

use crate::{Figure, Panel, Series};
use maglaunch::batch::{Table, Values};

/// The metrics the histograms and scatter plots show, when the table has values for them.
const KEY_METRICS: [&str; 4] = ["sep_airspeed_over_stall", "peak_accel_g", "sep_t_s", "min_gap_m"];

fn present(table: &Table, name: &str) -> Option<Vec<f64>> {
    let v: Vec<f64> = table.column(name).and_then(Values::floats)?.iter().flatten().copied().collect();
    (!v.is_empty()).then_some(v)
}

/// A step outline of a histogram of `x` in `bins` equal bins.
fn histogram(name: &str, x: &[f64], missing: usize, bins: usize) -> Panel {
    let (lo, hi) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let width = if hi > lo { (hi - lo) / bins as f64 } else { lo.abs().max(1e-9) * 0.01 };
    let mut counts = vec![0usize; bins];
    for &v in x {
        counts[(((v - lo) / width) as usize).min(bins - 1)] += 1;
    }
    let (mut px, mut py) = (vec![lo], vec![0.0]);
    for (k, &c) in counts.iter().enumerate() {
        let (a, b) = (lo + k as f64 * width, lo + (k + 1) as f64 * width);
        px.extend([a, b]);
        py.extend([c as f64, c as f64]);
    }
    px.push(lo + bins as f64 * width);
    py.push(0.0);
    let title = format!(
        "{name}: {} runs{}",
        x.len(),
        if missing > 0 { format!(" ({missing} without a value)") } else { String::new() }
    );
    Panel::new(title, name, "runs").with(Series::line("count", px, py))
}

/// Histograms of the key metrics.
pub fn histograms(table: &Table) -> Option<Figure> {
    let n = table.rows();
    let panels: Vec<Panel> = KEY_METRICS
        .iter()
        .filter_map(|m| present(table, m).map(|x| histogram(m, &x, n - x.len(), 30)))
        .collect();
    (!panels.is_empty()).then(|| Figure::new("Distributions of the key metrics", panels))
}

/// The empirical CDF of the separation airspeed over the stall speed.
pub fn margin_cdf(table: &Table, factor: f64) -> Option<Figure> {
    let mut x = present(table, "sep_airspeed_over_stall")?;
    x.sort_by(f64::total_cmp);
    let n = x.len() as f64;
    let p: Vec<f64> = (1..=x.len()).map(|i| i as f64 / n).collect();
    let missing = table.rows() - x.len();
    let title = format!("Separation airspeed margin, {} runs ({missing} without separation)", x.len());
    let panel = Panel::new(title, "separation airspeed / stall speed", "fraction of runs at or below")
        .with(Series::line("empirical CDF", x, p))
        .with(Series::line(format!("{factor} x stall"), vec![factor, factor], vec![0.0, 1.0]).color(1));
    Some(Figure::new("CDF of the separation airspeed margin", vec![panel]))
}

/// Each numeric input against the first key metric with values, one panel per input.
pub fn scatter(table: &Table, inputs: &[String]) -> Option<Figure> {
    let metric = KEY_METRICS.iter().find(|m| present(table, m).is_some())?;
    let y = table.column(metric).and_then(Values::floats)?;
    let panels: Vec<Panel> = inputs
        .iter()
        .filter_map(|input| {
            let x = table.column(input).and_then(Values::numbers)?;
            let (px, py): (Vec<f64>, Vec<f64>) =
                x.iter().zip(y).filter_map(|(a, b)| Some(((*a)?, (*b)?))).unzip();
            (!px.is_empty()).then(|| {
                Panel::new(format!("{metric} against {input}"), input.clone(), *metric)
                    .with(Series::markers("run", px, py))
            })
        })
        .collect();
    (!panels.is_empty()).then(|| Figure::new(format!("{metric} against each input"), panels))
}

#[cfg(test)]
mod tests {
    use super::*;
    use maglaunch::batch::Column;

    #[test]
    fn analytic_histogram_counts_every_value_once() {
        let x: Vec<f64> = (0..100).map(f64::from).collect();
        let p = histogram("x", &x, 0, 10);
        let s = &p.series[0];
        // Each bin appears as two points of its count; the total is the number of values.
        let total: f64 = s.y.iter().skip(1).step_by(2).sum();
        assert_eq!(total, 100.0);
        assert!(s.y.iter().all(|&c| c == 0.0 || c == 10.0), "{:?}", s.y);
    }

    #[test]
    fn analytic_cdf_ends_at_one_and_skips_missing_runs() {
        let t = Table {
            columns: vec![Column {
                name: "sep_airspeed_over_stall".into(),
                values: Values::Float(vec![Some(2.0), None, Some(1.5), Some(2.5)]),
            }],
            metadata: vec![],
        };
        let f = margin_cdf(&t, 1.3).unwrap();
        let cdf = &f.panels[0].series[0];
        assert_eq!(cdf.x, [1.5, 2.0, 2.5]);
        assert_eq!(cdf.y.last(), Some(&1.0));
        assert!(f.panels[0].title.contains("1 without separation"));
    }
}
