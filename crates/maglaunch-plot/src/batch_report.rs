//! `report.html` of a sweep or a Monte Carlo: one self-contained page (inline SVG, no script,
//! no external reference) read from the runs table and its statistics alone, so that a merged
//! sharded batch writes the same page as an unsharded one.
//!
//! What it shows, in the order a reader asks:
//! - the outcome: P(success) and, for landings, P(capture), each with its Wilson 95 % interval,
//!   and the failures by kind;
//! - what separates failures from successes: for every numeric input, the probability that a
//!   failed run's value exceeds a successful run's (the Mann-Whitney AUC; 0.5 is no
//!   separation), and a scatter of the two most separating inputs coloured by outcome; the
//!   failure rate by category for a categorical input (a choice of names; a whole-number input
//!   with few values);
//! - the inputs as drawn (histograms, or counts per category);
//! - the convergence of the estimate: the running P(success) with its interval against the
//!   number of runs;
//! - the key metrics' distributions, and for a sweep over a 2-D grid, heat maps of the outcome
//!   and of the key metrics over the grid (a 1-D sweep: the metrics against the input).
//!
//! Axes are in engineering units: lengths below half a metre in mm, angles in degrees, loads
//! in g as the metrics give them; each metric is named by its meaning.

use maglaunch::batch::{BatchKind, BatchSummary, Table, Values, METRICS};
use std::collections::BTreeMap;
use std::fmt::Write;

/// The metrics the report shows, those with values.
const KEY_METRICS: [&str; 6] = [
    "sep_airspeed_over_stall",
    "peak_accel_g",
    "sep_t_s",
    "min_gap_m",
    "landing_peak_load_n",
    "stopping_distance_m",
];

/// An input with at most this many distinct whole-number values is shown as categories; with
/// more (a seed), as an identifier (each value one realisation, nothing to correlate).
const MAX_CATEGORIES: usize = 20;

const PALETTE: [&str; 8] =
    ["#d62728", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#bcbd22", "#17becf", "#7f7f7f"];
const SUCCESS: &str = "#1f77b4";

/// The page.
pub fn html(table: &Table, summary: &BatchSummary) -> String {
    let r = Report::new(table, summary);
    let mut h = String::new();
    let what = match summary.info.kind {
        BatchKind::Sweep => "Sweep",
        BatchKind::Montecarlo => "Monte Carlo",
    };
    let title = format!("{what} of {}: {} runs", summary.info.scenario, table.rows());
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title>\n<style>{STYLE}</style></head><body>\n<h1>{}</h1>\n",
        esc(&title),
        esc(&title)
    );
    r.outcome(&mut h);
    r.separation(&mut h);
    r.inputs_drawn(&mut h);
    r.convergence(&mut h);
    r.metrics(&mut h);
    if summary.info.kind == BatchKind::Sweep {
        r.grid(&mut h);
    }
    h.push_str("</body></html>\n");
    h
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}\
table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}\
td:first-child,th:first-child{text-align:left}figure{display:inline-block;margin:0.5em}\
figcaption{font-size:0.9em;color:#444;max-width:700px}svg{background:#fff}";

/// One run's outcome class: `None` for a success, else the failure's kind.
type Class = Option<String>;

struct Report<'a> {
    table: &'a Table,
    summary: &'a BatchSummary,
    classes: Vec<Class>,
    /// The failure kinds, most frequent first (their colours by this order).
    kinds: Vec<String>,
    units: BTreeMap<String, String>,
}

/// At most this many points in a scatter (every k-th run beyond), and vertices in a running
/// estimate: a page stays a few MB for a million runs.
const MAX_POINTS: usize = 5000;

impl<'a> Report<'a> {
    fn new(table: &'a Table, summary: &'a BatchSummary) -> Self {
        let text = |name: &str| match table.column(name) {
            Some(Values::Text(v)) => v.clone(),
            _ => vec![None; table.rows()],
        };
        let (status, failure) = (text("status"), text("failure"));
        let classes: Vec<Class> = status
            .iter()
            .zip(&failure)
            .map(|(s, f)| match s.as_deref() {
                Some("completed") => None,
                _ => Some(f.clone().or_else(|| s.clone()).unwrap_or_else(|| "error".into())),
            })
            .collect();
        let kinds = kinds_of(&classes);
        Self { table, summary, classes, kinds, units: table.units() }
    }

    fn colour(&self, class: &Class) -> &'static str {
        match class {
            None => SUCCESS,
            Some(k) => PALETTE[self.kinds.iter().position(|x| x == k).unwrap_or(0) % PALETTE.len()],
        }
    }

    /// A numeric column in display units: values, axis label.
    fn quantity(&self, name: &str) -> Option<(Vec<Option<f64>>, String)> {
        let raw: Vec<Option<f64>> = match self.table.column(name)? {
            Values::Float(v) => v.clone(),
            Values::Int(v) => v.iter().map(|x| Some(*x as f64)).collect(),
            Values::Text(_) => return None,
        };
        let unit = self.units.get(name).cloned().unwrap_or_default();
        let largest = raw.iter().flatten().fold(0.0_f64, |a, v| a.max(v.abs()));
        let (scale, shown) = match unit.as_str() {
            "m" if largest < 0.5 => (1e3, "mm".to_owned()),
            "rad" => (180.0 / std::f64::consts::PI, "deg".to_owned()),
            "rad/s" => (180.0 / std::f64::consts::PI, "deg/s".to_owned()),
            "1" | "" => (1.0, String::new()),
            u => (1.0, u.to_owned()),
        };
        let meaning = METRICS.iter().find(|m| m.name == name).map_or(name, |m| m.meaning);
        let label = if shown.is_empty() { meaning.to_owned() } else { format!("{meaning} [{shown}]") };
        Some((raw.iter().map(|v| v.map(|x| x * scale)).collect(), label))
    }

    /// The inputs that are quantities (numbers; not a seed) and the categorical ones.
    fn split_inputs(&self) -> (Vec<&'a String>, Vec<&'a String>, Vec<&'a String>) {
        let (mut numeric, mut categorical, mut identifiers) = (Vec::new(), Vec::new(), Vec::new());
        for input in &self.summary.info.inputs {
            match self.table.column(input) {
                Some(Values::Float(_)) => numeric.push(input),
                Some(Values::Text(_)) => categorical.push(input),
                Some(Values::Int(v)) => {
                    let distinct: std::collections::BTreeSet<&i64> = v.iter().collect();
                    if distinct.len() <= MAX_CATEGORIES {
                        categorical.push(input)
                    } else {
                        identifiers.push(input)
                    }
                }
                None => {}
            }
        }
        (numeric, categorical, identifiers)
    }

    fn categories(&self, input: &str) -> Vec<Option<String>> {
        match self.table.column(input) {
            Some(Values::Text(v)) => v.clone(),
            Some(Values::Int(v)) => v.iter().map(|x| Some(x.to_string())).collect(),
            _ => Vec::new(),
        }
    }

    fn outcome(&self, h: &mut String) {
        let st = &self.summary.stats;
        let (p, [lo, hi]) = st.completed_rate();
        let _ = writeln!(
            h,
            "<h2>Outcome</h2>\n<p><b>P(success) = {:.4}</b> ({} of {} runs; 95 % Wilson interval [{lo:.4}, {hi:.4}]).",
            p, st.completed, st.runs
        );
        if let Some((captured, runs, p, [lo, hi])) = st.capture_rate() {
            let _ = write!(h, " <b>P(capture) = {p:.4}</b> ({captured} of {runs}; [{lo:.4}, {hi:.4}]).");
        }
        h.push_str("</p>\n");
        if st.failures.is_empty() {
            h.push_str("<p>No run failed.</p>\n");
            return;
        }
        h.push_str("<table><tr><th>failure</th><th>runs</th><th>P</th><th>95 % Wilson</th></tr>\n");
        for f in &st.failures {
            let colour = self.colour(&Some(f.kind.clone()));
            let _ = writeln!(
                h,
                "<tr><td><span style=\"color:{colour}\">&#9632;</span> {}</td><td>{}</td><td>{:.4}</td><td>[{:.4}, {:.4}]</td></tr>",
                esc(&f.kind),
                f.count,
                f.probability,
                f.wilson95[0],
                f.wilson95[1]
            );
        }
        h.push_str("</table>\n");
    }

    /// The inputs that separate failures from successes, and a scatter of the two that most do.
    fn separation(&self, h: &mut String) {
        let (numeric, categorical, identifiers) = self.split_inputs();
        let failed: Vec<bool> = self.classes.iter().map(Option::is_some).collect();
        let (n_fail, n_ok) = (failed.iter().filter(|f| **f).count(), failed.iter().filter(|f| !**f).count());
        h.push_str("<h2>What separates failures from successes</h2>\n");
        if n_fail == 0 || n_ok == 0 {
            let _ = writeln!(
                h,
                "<p>Every run {}: nothing to separate.</p>",
                if n_fail == 0 { "succeeded" } else { "failed" }
            );
        } else {
            // Each failure kind of at least 5 runs gets its own column.
            let kinds: Vec<&String> = self
                .kinds
                .iter()
                .filter(|k| self.classes.iter().filter(|c| c.as_ref() == Some(*k)).count() >= 5)
                .collect();
            let mut rows: Vec<(f64, String)> = Vec::new();
            for input in &numeric {
                let Some((x, label)) = self.quantity(input) else { continue };
                let (ok, bad) = split(&x, &failed);
                let Some(all) = auc(&bad, &ok) else { continue };
                let mut row = format!(
                    "<tr><td>{}</td><td>{}</td><td>{}</td><td><b>{all:.3}</b></td>",
                    esc(&label),
                    mean_text(&ok),
                    mean_text(&bad)
                );
                for kind in &kinds {
                    let of_kind: Vec<bool> =
                        self.classes.iter().map(|c| c.as_deref() == Some(kind)).collect();
                    let bad_k: Vec<f64> =
                        x.iter().zip(&of_kind).filter_map(|(v, k)| (*k).then_some(*v).flatten()).collect();
                    let _ = write!(
                        row,
                        "<td>{}</td>",
                        auc(&bad_k, &ok).map_or("-".into(), |a| format!("{a:.3}"))
                    );
                }
                row.push_str("</tr>");
                rows.push(((all - 0.5).abs(), row));
            }
            rows.sort_by(|a, b| b.0.total_cmp(&a.0));
            if !rows.is_empty() {
                h.push_str(
                    "<p>AUC: the probability that a failed run's value exceeds a successful run's \
                     (0.5: the input does not separate them; 0 or 1: it separates them fully), over \
                     all failures and for each failure kind of five runs or more.</p>\n\
                     <table><tr><th>input</th><th>mean, successes</th><th>mean, failures</th><th>AUC, all failures</th>",
                );
                for kind in &kinds {
                    let _ = write!(h, "<th>AUC, {}</th>", esc(kind));
                }
                h.push_str("</tr>\n");
                for (_, row) in &rows {
                    h.push_str(row);
                    h.push('\n');
                }
                h.push_str("</table>\n");
            }
            self.outcome_scatter(h, &numeric, &failed);
        }
        for input in &categorical {
            self.category_rates(h, input);
        }
        for input in &identifiers {
            let _ = writeln!(
                h,
                "<p><code>{}</code>: whole numbers with more than {MAX_CATEGORIES} values (a seed: each value \
                 one realisation of a random process), not a quantity to correlate.</p>",
                esc(input)
            );
        }
    }

    /// The two numeric inputs that most separate failures (by AUC) against each other, or the
    /// one input against a key metric, each run coloured by its outcome.
    fn outcome_scatter(&self, h: &mut String, numeric: &[&String], failed: &[bool]) {
        let mut ranked: Vec<(f64, &String)> = numeric
            .iter()
            .filter_map(|i| {
                let (x, _) = self.quantity(i)?;
                let (ok, bad) = split(&x, failed);
                Some(((auc(&bad, &ok)? - 0.5).abs(), *i))
            })
            .collect();
        ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
        let y_name = match ranked.get(1) {
            Some((_, name)) => (*name).clone(),
            None => match KEY_METRICS.iter().find(|m| self.has_values(m)) {
                Some(m) => (*m).to_owned(),
                None => return,
            },
        };
        let Some((_, x_name)) = ranked.first() else { return };
        let (Some((x, xl)), Some((y, yl))) = (self.quantity(x_name), self.quantity(&y_name)) else { return };
        let mut plot = Svg::new(&xl, &yl, range(&x), range(&y));
        // Successes first, failures over them; every k-th run of a large batch.
        let every = self.classes.len().div_ceil(MAX_POINTS).max(1);
        for pass in [false, true] {
            for (k, class) in self.classes.iter().enumerate().step_by(every) {
                if class.is_some() != pass {
                    continue;
                }
                if let (Some(a), Some(b)) = (x[k], y[k]) {
                    plot.point(a, b, self.colour(class));
                }
            }
        }
        let mut legend = vec![("success".to_owned(), SUCCESS)];
        legend.extend(self.kinds.iter().map(|k| (k.clone(), self.colour(&Some(k.clone())))));
        let thinned = if every > 1 {
            format!(" (every {every}th run of {})", self.classes.len())
        } else {
            String::new()
        };
        let caption = format!("Each run by its outcome: {} against {}{thinned}.", esc(&xl), esc(&yl));
        figure(h, &plot.finish(&legend), &caption);
    }

    fn has_values(&self, name: &str) -> bool {
        self.quantity(name).is_some_and(|(v, _)| v.iter().any(Option::is_some))
    }

    fn category_rates(&self, h: &mut String, input: &str) {
        let cats = self.categories(input);
        let mut by: BTreeMap<String, (usize, usize)> = BTreeMap::new();
        for (c, class) in cats.iter().zip(&self.classes) {
            let e = by.entry(c.clone().unwrap_or_else(|| "(none)".into())).or_default();
            e.0 += 1;
            e.1 += usize::from(class.is_some());
        }
        let _ = writeln!(
            h,
            "<p><code>{}</code> (categories):</p>\n<table><tr><th>value</th><th>runs</th><th>failed</th><th>failure rate</th></tr>",
            esc(input)
        );
        for (value, (n, f)) in by {
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td>{n}</td><td>{f}</td><td>{:.3}</td></tr>",
                esc(&value),
                f as f64 / n as f64
            );
        }
        h.push_str("</table>\n");
    }

    /// Each input as drawn: a histogram, or the counts per category.
    fn inputs_drawn(&self, h: &mut String) {
        let (numeric, categorical, identifiers) = self.split_inputs();
        if numeric.is_empty() && categorical.is_empty() && identifiers.is_empty() {
            return;
        }
        h.push_str("<h2>The inputs as drawn</h2>\n");
        for input in numeric {
            let Some((x, label)) = self.quantity(input) else { continue };
            let v: Vec<f64> = x.iter().flatten().copied().collect();
            let stats = mean_sd_text(&v);
            figure(h, &histogram_svg(&v, &label), &format!("{}: {stats}", esc(input)));
        }
        for input in identifiers {
            let v: Vec<i64> = match self.table.column(input) {
                Some(Values::Int(v)) => v.clone(),
                _ => continue,
            };
            let distinct: std::collections::BTreeSet<&i64> = v.iter().collect();
            let (lo, hi) = (v.iter().min().copied().unwrap_or(0), v.iter().max().copied().unwrap_or(0));
            let _ = writeln!(
                h,
                "<p><code>{}</code>: {} distinct whole numbers from {lo} to {hi} over {} runs.</p>",
                esc(input),
                distinct.len(),
                v.len()
            );
        }
        for input in categorical {
            let mut counts: BTreeMap<String, usize> = BTreeMap::new();
            for c in self.categories(input) {
                *counts.entry(c.unwrap_or_default()).or_default() += 1;
            }
            let shown: Vec<String> =
                counts.iter().take(12).map(|(k, n)| format!("{} x {n}", esc(k))).collect();
            let more =
                if counts.len() > 12 { format!(", ... ({} values)", counts.len()) } else { String::new() };
            let _ = writeln!(h, "<p><code>{}</code>: {}{more}</p>", esc(input), shown.join(", "));
        }
    }

    /// The running estimate of P(success) (and P(capture)) with its interval against the runs.
    fn convergence(&self, h: &mut String) {
        let n = self.classes.len();
        if n < 2 {
            return;
        }
        let ok: Vec<bool> = self.classes.iter().map(Option::is_none).collect();
        let plot = running_estimate(&ok, "P(success)");
        h.push_str("<h2>Convergence of the estimate</h2>\n");
        figure(h, &plot, "The running estimate of P(success) in run order, with its 95 % Wilson interval.");
        if let Some(Values::Float(c)) = self.table.column("captured") {
            if c.iter().any(Option::is_some) {
                let captured: Vec<bool> = c.iter().map(|v| *v == Some(1.0)).collect();
                figure(h, &running_estimate(&captured, "P(capture)"), "The running estimate of P(capture).");
            }
        }
    }

    fn metrics(&self, h: &mut String) {
        let shown: Vec<&str> = KEY_METRICS.iter().copied().filter(|m| self.has_values(m)).collect();
        if shown.is_empty() {
            return;
        }
        h.push_str("<h2>Key metrics</h2>\n");
        for m in shown {
            let Some((x, label)) = self.quantity(m) else { continue };
            let v: Vec<f64> = x.iter().flatten().copied().collect();
            let missing = x.len() - v.len();
            let note = if missing > 0 { format!(" ({missing} runs without a value)") } else { String::new() };
            figure(h, &histogram_svg(&v, &label), &format!("{}: {}{note}", esc(m), mean_sd_text(&v)));
        }
    }

    /// A sweep's grid: heat maps over two numeric inputs, or the metrics against one.
    fn grid(&self, h: &mut String) {
        // The sweep's axes: every input of numbers, whole numbers included.
        let numeric: Vec<&String> = self
            .summary
            .info
            .inputs
            .iter()
            .filter(|i| self.table.column(i).is_some_and(|c| c.numbers().is_some()))
            .collect();
        let success: Vec<Option<f64>> =
            self.classes.iter().map(|c| Some(if c.is_none() { 1.0 } else { 0.0 })).collect();
        let mut maps: Vec<(Vec<Option<f64>>, String)> = vec![(success, "success (1) or failure (0)".into())];
        maps.extend(KEY_METRICS.iter().filter(|m| self.has_values(m)).filter_map(|m| self.quantity(m)));
        match numeric.as_slice() {
            [one] => {
                let Some((x, xl)) = self.quantity(one) else { return };
                h.push_str("<h2>Over the sweep</h2>\n");
                for (y, yl) in maps {
                    let mut plot = Svg::new(&xl, &yl, range(&x), range(&y));
                    let pts: Vec<(f64, f64)> =
                        x.iter().zip(&y).filter_map(|(a, b)| Some(((*a)?, (*b)?))).collect();
                    plot.polyline(&pts, SUCCESS);
                    for (a, b) in pts {
                        plot.point(a, b, SUCCESS);
                    }
                    figure(h, &plot.finish(&[]), &esc(&format!("{yl} against {xl}")));
                }
            }
            [a, b] => {
                let (Some((x, xl)), Some((y, yl))) = (self.quantity(a), self.quantity(b)) else { return };
                let xs = distinct(&x);
                let ys = distinct(&y);
                if xs.len() * ys.len() != self.table.rows() || xs.len() < 2 || ys.len() < 2 {
                    return;
                }
                h.push_str("<h2>Over the grid</h2>\n");
                for (z, zl) in maps {
                    let svg = heat_map(&x, &y, &z, (&xs, &ys), (&xl, &yl));
                    figure(h, &svg, &esc(&format!("{zl} over {xl} and {yl}")));
                }
            }
            _ => {}
        }
    }
}

/// The failure kinds of `classes`, most frequent first.
fn kinds_of(classes: &[Class]) -> Vec<String> {
    let mut kinds: BTreeMap<String, usize> = BTreeMap::new();
    for c in classes.iter().flatten() {
        *kinds.entry(c.clone()).or_default() += 1;
    }
    let mut v: Vec<(String, usize)> = kinds.into_iter().collect();
    v.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    v.into_iter().map(|(k, _)| k).collect()
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn figure(h: &mut String, svg: &str, caption: &str) {
    let _ = writeln!(h, "<figure>{svg}<figcaption>{caption}</figcaption></figure>");
}

fn split(x: &[Option<f64>], failed: &[bool]) -> (Vec<f64>, Vec<f64>) {
    let (mut ok, mut bad) = (Vec::new(), Vec::new());
    for (v, f) in x.iter().zip(failed) {
        if let Some(v) = v {
            if *f {
                bad.push(*v)
            } else {
                ok.push(*v)
            }
        }
    }
    (ok, bad)
}

/// P(a > b) + P(a = b) / 2 over every pair (the Mann-Whitney U over the product of the
/// counts), `None` if either sample is empty.
pub fn auc(a: &[f64], b: &[f64]) -> Option<f64> {
    if a.is_empty() || b.is_empty() {
        return None;
    }
    let mut all: Vec<(f64, bool)> =
        a.iter().map(|v| (*v, true)).chain(b.iter().map(|v| (*v, false))).collect();
    all.sort_by(|x, y| x.0.total_cmp(&y.0));
    // Mid-ranks over ties.
    let mut rank_sum_a = 0.0;
    let mut i = 0;
    while i < all.len() {
        let mut j = i;
        while j + 1 < all.len() && all[j + 1].0 == all[i].0 {
            j += 1;
        }
        let mid = (i + j) as f64 / 2.0 + 1.0;
        rank_sum_a += mid * all[i..=j].iter().filter(|e| e.1).count() as f64;
        i = j + 1;
    }
    let (na, nb) = (a.len() as f64, b.len() as f64);
    Some((rank_sum_a - na * (na + 1.0) / 2.0) / (na * nb))
}

fn mean_text(v: &[f64]) -> String {
    if v.is_empty() {
        return "-".into();
    }
    num(v.iter().sum::<f64>() / v.len() as f64)
}

fn mean_sd_text(v: &[f64]) -> String {
    let (mean, sd) = maglaunch::batch::stats::mean_sd(v);
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    match (mean, sd) {
        (Some(m), Some(s)) => {
            format!("{} runs, mean {}, sd {}, from {} to {}", v.len(), num(m), num(s), num(lo), num(hi))
        }
        (Some(m), None) => format!("{} run, {}", v.len(), num(m)),
        _ => "no values".into(),
    }
}

fn num(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        let digits = if a >= 100.0 {
            1
        } else if a >= 1.0 {
            3
        } else {
            4
        };
        format!("{v:.digits$}")
    }
}

fn distinct(v: &[Option<f64>]) -> Vec<f64> {
    let mut d: Vec<f64> = v.iter().flatten().copied().collect();
    d.sort_by(f64::total_cmp);
    d.dedup();
    d
}

fn range(v: &[Option<f64>]) -> (f64, f64) {
    let (lo, hi) =
        v.iter().flatten().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi > lo {
        let pad = (hi - lo) * 0.05;
        (lo - pad, hi + pad)
    } else {
        let pad = lo.abs().max(1.0) * 0.05;
        (lo - pad, hi + pad)
    }
}

/// Round tick values over `(lo, hi)`: the step of 1, 2 or 5 times a power of ten that gives
/// the nearest to five ticks.
pub fn ticks((lo, hi): (f64, f64)) -> Vec<f64> {
    let raw = (hi - lo) / 5.0;
    if !(raw.is_finite() && raw > 0.0) {
        return vec![lo];
    }
    let power = 10f64.powf(raw.log10().floor());
    let count = |s: f64| ((hi - lo) / s - 5.0).abs();
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * power)
        .min_by(|a, b| count(*a).total_cmp(&count(*b)))
        .unwrap_or(power);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// One chart as SVG: axes with round ticks and labels, then what is drawn on them.
struct Svg {
    x: (f64, f64),
    y: (f64, f64),
    body: String,
    frame: String,
}

const W: f64 = 520.0;
const H: f64 = 340.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 20.0;
const BOTTOM: f64 = 50.0;
/// Width of a legend, right of the plot.
const LEGEND_W: f64 = 190.0;

impl Svg {
    fn new(x_label: &str, y_label: &str, x: (f64, f64), y: (f64, f64)) -> Self {
        let mut frame = String::new();
        let (x0, x1, y0, y1) = (LEFT, W - RIGHT, TOP, H - BOTTOM);
        let _ = write!(
            frame,
            "<rect x=\"{x0}\" y=\"{y0}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#888\"/>",
            x1 - x0,
            y1 - y0
        );
        let s = Self { x, y, body: String::new(), frame: String::new() };
        for t in ticks(x) {
            let px = s.px(t);
            let _ = write!(frame, "<line x1=\"{px:.1}\" y1=\"{y1}\" x2=\"{px:.1}\" y2=\"{:.1}\" stroke=\"#888\"/><text x=\"{px:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"middle\">{}</text>", y1 + 4.0, y1 + 16.0, tick_text(t));
        }
        for t in ticks(y) {
            let py = s.py(t);
            let _ = write!(frame, "<line x1=\"{:.1}\" y1=\"{py:.1}\" x2=\"{x0}\" y2=\"{py:.1}\" stroke=\"#888\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"end\">{}</text>", x0 - 4.0, x0 - 6.0, py + 4.0, tick_text(t));
        }
        let _ = write!(
            frame,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"middle\">{}</text>",
            (x0 + x1) / 2.0,
            H - 12.0,
            esc(x_label)
        );
        let _ = write!(frame, "<text transform=\"translate(14,{:.1}) rotate(-90)\" font-size=\"12\" text-anchor=\"middle\">{}</text>", (y0 + y1) / 2.0, esc(y_label));
        Self { frame, ..s }
    }

    fn px(&self, v: f64) -> f64 {
        LEFT + (v - self.x.0) / (self.x.1 - self.x.0) * (W - LEFT - RIGHT)
    }

    fn py(&self, v: f64) -> f64 {
        H - BOTTOM - (v - self.y.0) / (self.y.1 - self.y.0) * (H - TOP - BOTTOM)
    }

    fn point(&mut self, x: f64, y: f64, colour: &str) {
        let _ = write!(
            self.body,
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"2.5\" fill=\"{colour}\" fill-opacity=\"0.75\"/>",
            self.px(x),
            self.py(y)
        );
    }

    fn polyline(&mut self, pts: &[(f64, f64)], colour: &str) {
        let p: Vec<String> =
            pts.iter().map(|(x, y)| format!("{:.1},{:.1}", self.px(*x), self.py(*y))).collect();
        let _ = write!(
            self.body,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"1.5\"/>",
            p.join(" ")
        );
    }

    fn band(&mut self, x: &[f64], lo: &[f64], hi: &[f64], colour: &str) {
        let mut p: Vec<String> =
            x.iter().zip(hi).map(|(a, b)| format!("{:.1},{:.1}", self.px(*a), self.py(*b))).collect();
        p.extend(x.iter().zip(lo).rev().map(|(a, b)| format!("{:.1},{:.1}", self.px(*a), self.py(*b))));
        let _ = write!(
            self.body,
            "<polygon points=\"{}\" fill=\"{colour}\" fill-opacity=\"0.2\" stroke=\"none\"/>",
            p.join(" ")
        );
    }

    fn rect(&mut self, (x0, x1): (f64, f64), (y0, y1): (f64, f64), colour: &str) {
        let (a, b) = (self.px(x0), self.px(x1));
        let (c, d) = (self.py(y1), self.py(y0));
        let _ = write!(
            self.body,
            "<rect x=\"{a:.1}\" y=\"{c:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{colour}\"/>",
            (b - a).max(0.5),
            (d - c).max(0.5)
        );
    }

    /// The SVG, with a legend (top right) if given.
    fn finish(self, legend: &[(String, &str)]) -> String {
        // The legend right of the plot, never over the data.
        let width = if legend.is_empty() { W } else { W + LEGEND_W };
        let mut s = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{H}\" viewBox=\"0 0 {width} {H}\">{}{}",
            self.body, self.frame
        );
        for (k, (label, colour)) in legend.iter().enumerate() {
            let y = TOP + 14.0 + 15.0 * k as f64;
            let _ = write!(s, "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"4\" fill=\"{colour}\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\">{}</text>", W + 6.0, y - 4.0, W + 14.0, y, esc(label));
        }
        s.push_str("</svg>");
        s
    }
}

fn tick_text(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_owned()
    }
}

fn histogram_svg(v: &[f64], label: &str) -> String {
    let bins = 30usize;
    let r = range(&v.iter().map(|x| Some(*x)).collect::<Vec<_>>());
    let width = (r.1 - r.0) / bins as f64;
    let mut counts = vec![0usize; bins];
    for x in v {
        counts[(((x - r.0) / width) as usize).min(bins - 1)] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64;
    let mut plot = Svg::new(label, "runs", r, (0.0, top * 1.08));
    for (k, c) in counts.iter().enumerate() {
        if *c > 0 {
            let a = r.0 + k as f64 * width;
            plot.rect((a, a + width * 0.95), (0.0, *c as f64), SUCCESS);
        }
    }
    plot.finish(&[])
}

/// The running share of `true` in order, with its Wilson 95 % interval, against the count.
fn running_estimate(hits: &[bool], name: &str) -> String {
    let mut k = 0usize;
    let (mut x, mut p, mut lo, mut hi) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let every = hits.len().div_ceil(MAX_POINTS).max(1);
    for (i, hit) in hits.iter().enumerate() {
        k += usize::from(*hit);
        let n = i + 1;
        if n % every != 0 && n != hits.len() {
            continue;
        }
        let [a, b] = maglaunch::batch::stats::wilson95(k, n);
        x.push(n as f64);
        p.push(k as f64 / n as f64);
        lo.push(a);
        hi.push(b);
    }
    let mut plot = Svg::new("runs", name, (0.0, hits.len() as f64), (0.0, 1.0));
    plot.band(&x, &lo, &hi, SUCCESS);
    let pts: Vec<(f64, f64)> = x.iter().copied().zip(p.iter().copied()).collect();
    plot.polyline(&pts, SUCCESS);
    plot.finish(&[(format!("{name} and its 95 % interval"), SUCCESS)])
}

/// A heat map over a full grid: one cell per run, coloured from the lowest value (blue) to
/// the highest (red), with its scale.
fn heat_map(
    x: &[Option<f64>],
    y: &[Option<f64>],
    z: &[Option<f64>],
    (xs, ys): (&[f64], &[f64]),
    (xl, yl): (&str, &str),
) -> String {
    let half = |v: &[f64], i: usize| {
        let step = if v.len() > 1 { (v[v.len() - 1] - v[0]) / (v.len() - 1) as f64 } else { 1.0 };
        (v[i] - step / 2.0, v[i] + step / 2.0)
    };
    let (xr, yr) = ((half(xs, 0).0, half(xs, xs.len() - 1).1), (half(ys, 0).0, half(ys, ys.len() - 1).1));
    let zr = {
        let (lo, hi) =
            z.iter().flatten().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        if lo.is_finite() {
            (lo, hi)
        } else {
            (0.0, 1.0)
        }
    };
    let mut plot = Svg::new(xl, yl, xr, yr);
    for k in 0..x.len() {
        let (Some(a), Some(b)) = (x[k], y[k]) else { continue };
        let (Some(i), Some(j)) = (xs.iter().position(|v| *v == a), ys.iter().position(|v| *v == b)) else {
            continue;
        };
        let colour = z[k].map_or("#dddddd".to_owned(), |v| {
            ramp(if zr.1 > zr.0 { (v - zr.0) / (zr.1 - zr.0) } else { 0.5 })
        });
        plot.rect(half(xs, i), half(ys, j), &colour);
    }
    let legend = if zr.1 > zr.0 {
        vec![(format!("lowest {}", num(zr.0)), "#3b4cc0"), (format!("highest {}", num(zr.1)), "#b40426")]
    } else {
        vec![(format!("every cell {}", num(zr.0)), "#dddddd")]
    };
    plot.finish(&legend)
}

/// Blue (0) through white to red (1).
fn ramp(t: f64) -> String {
    let t = t.clamp(0.0, 1.0);
    let (lo, mid, hi) = ((59.0, 76.0, 192.0), (221.0, 221.0, 221.0), (180.0, 4.0, 38.0));
    let mix = |a: f64, b: f64, s: f64| a + (b - a) * s;
    let (r, g, b) = if t < 0.5 {
        let s = t * 2.0;
        (mix(lo.0, mid.0, s), mix(lo.1, mid.1, s), mix(lo.2, mid.2, s))
    } else {
        let s = (t - 0.5) * 2.0;
        (mix(mid.0, hi.0, s), mix(mid.1, hi.1, s), mix(mid.2, hi.2, s))
    };
    format!("#{:02x}{:02x}{:02x}", r as u8, g as u8, b as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_auc_of_separated_overlapping_and_tied_samples() {
        assert_eq!(auc(&[3.0, 4.0], &[1.0, 2.0]), Some(1.0));
        assert_eq!(auc(&[1.0, 2.0], &[3.0, 4.0]), Some(0.0));
        assert_eq!(auc(&[1.0, 3.0], &[2.0]), Some(0.5));
        assert_eq!(auc(&[2.0], &[2.0, 2.0]), Some(0.5), "ties count half");
        assert_eq!(auc(&[], &[1.0]), None);
    }

    #[test]
    fn analytic_ticks_are_round_and_inside() {
        let t = ticks((0.0, 1.0));
        assert_eq!(t.len(), 6);
        assert!((t[3] - 0.6).abs() < 1e-12 && t[5] == 1.0, "{t:?}");
        let t = ticks((2.3, 7.9));
        assert!(t.iter().all(|v| (2.3..=7.9).contains(v)) && t.len() >= 4, "{t:?}");
        assert_eq!(tick_text(0.30000000000000004), "0.3");
    }
}
