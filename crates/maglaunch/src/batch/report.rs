//! What a batch publishes: the runs table (`runs.parquet`, `runs.csv`), the statistics
//! (`sweep.json` or `mc.json`) and a readable `report.md`, from the table alone, so that a
//! merged sharded batch writes the same files as an unsharded one.
//!
//! The table's key-value metadata describes the batch (`maglaunch.kind`, `.scenario`,
//! `.inputs` as a JSON list, `.runs`, `.seed`): the merge needs nothing else.

use super::stats::{batch_stats, BatchStats};
use crate::output::table::{Table, TableError};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// The kinds of batch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BatchKind {
    Sweep,
    Montecarlo,
}

impl BatchKind {
    pub fn name(self) -> &'static str {
        match self {
            BatchKind::Sweep => "sweep",
            BatchKind::Montecarlo => "montecarlo",
        }
    }

    fn stats_file(self) -> &'static str {
        match self {
            BatchKind::Sweep => "sweep.json",
            BatchKind::Montecarlo => "mc.json",
        }
    }
}

/// The batch's description, kept in the table's metadata.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatchInfo {
    pub kind: BatchKind,
    pub scenario: String,
    pub inputs: Vec<String>,
    pub runs: u64,
    /// A Monte Carlo's seed (a sweep has none: not written).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

impl BatchInfo {
    pub fn metadata(&self) -> Vec<(String, String)> {
        let mut m = vec![
            ("maglaunch.kind".to_owned(), self.kind.name().to_owned()),
            ("maglaunch.scenario".to_owned(), self.scenario.clone()),
            ("maglaunch.inputs".to_owned(), serde_json::to_string(&self.inputs).unwrap_or_default()),
            ("maglaunch.runs".to_owned(), self.runs.to_string()),
        ];
        if let Some(seed) = self.seed {
            m.push(("maglaunch.seed".to_owned(), seed.to_string()));
        }
        m
    }

    /// The description a table's metadata holds (`None` if it is not a batch's).
    pub fn of(table: &Table) -> Option<Self> {
        let kind = match table.meta("maglaunch.kind")? {
            "sweep" => BatchKind::Sweep,
            "montecarlo" => BatchKind::Montecarlo,
            _ => return None,
        };
        Some(Self {
            kind,
            scenario: table.meta("maglaunch.scenario")?.to_owned(),
            inputs: serde_json::from_str(table.meta("maglaunch.inputs")?).ok()?,
            runs: table.meta("maglaunch.runs")?.parse().ok()?,
            seed: table.meta("maglaunch.seed").and_then(|s| s.parse().ok()),
        })
    }
}

/// The statistics file's content.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatchSummary {
    #[serde(flatten)]
    pub info: BatchInfo,
    #[serde(flatten)]
    pub stats: BatchStats,
}

impl BatchSummary {
    pub fn of(info: BatchInfo, table: &Table) -> Self {
        let stats = batch_stats(table, &info.inputs);
        Self { info, stats }
    }
}

/// Writes the runs table, the statistics and the report into `dir` (a staging directory
/// that the caller publishes); `figures` are (caption, path relative to `dir`) of figures
/// already drawn there, linked from the report.
pub fn write_batch(
    dir: &Path,
    table: &Table,
    summary: &BatchSummary,
    figures: &[(String, String)],
) -> Result<(), TableError> {
    let parquet = table.to_parquet()?;
    crate::output::write_atomically(&dir.join("runs.parquet"), |w| w.write_all(&parquet))?;
    let mut csv = Vec::new();
    table.write_csv(&mut csv)?;
    crate::output::write_atomically(&dir.join("runs.csv"), |w| w.write_all(&csv))?;
    crate::output::write_json_atomically(&dir.join(summary.info.kind.stats_file()), summary)?;
    let md = report_md(summary, figures);
    crate::output::write_atomically(&dir.join("report.md"), |w| w.write_all(md.as_bytes()))?;
    Ok(())
}

/// A landing batch's P(capture) with its Wilson interval and the inputs it depends on
/// (Spearman's rho with the `captured` column, strongest first); nothing for other batches.
fn capture_md(md: &mut String, st: &super::stats::BatchStats) {
    let Some((captured, runs, p, [lo, hi])) = st.capture_rate() else { return };
    let _ = writeln!(md, "P(capture) = {captured} / {runs} = {p:.4} (95 % Wilson [{lo:.4}, {hi:.4}]).\n");
    let mut rho: Vec<(&String, f64)> = st
        .sensitivity
        .get("captured")
        .map(|by| by.iter().filter_map(|(input, r)| Some((input, (*r)?))).collect())
        .unwrap_or_default();
    rho.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    if !rho.is_empty() {
        let _ = writeln!(md, "| input | Spearman rho with `captured` |\n|---|---|");
        for (input, r) in rho {
            let _ = writeln!(md, "| {input} | {r:+.3} |");
        }
        md.push('\n');
    }
}

fn num(x: Option<f64>) -> String {
    x.map_or_else(|| "-".into(), |v| format!("{v:.6}"))
}

/// A readable report: the runs, the failures with their intervals, every metric's spread,
/// and the strongest input-metric rank correlations.
pub fn report_md(s: &BatchSummary, figures: &[(String, String)]) -> String {
    let mut md = String::new();
    let (info, st) = (&s.info, &s.stats);
    let _ = writeln!(
        md,
        "# {} of `{}`\n",
        if info.kind == BatchKind::Sweep { "Sweep" } else { "Monte Carlo" },
        info.scenario
    );
    let seed = info.seed.map(|s| format!(", seed {s}")).unwrap_or_default();
    let (p, [lo, hi]) = st.completed_rate();
    let _ = writeln!(
        md,
        "{} runs{seed}; {} completed (for a takeoff: launched and climbed out; for a landing: captured, without a failure), p = {p:.4} (95 % Wilson [{lo:.4}, {hi:.4}]). Inputs: {}.\n",
        st.runs,
        st.completed,
        info.inputs.join(", ")
    );
    capture_md(&mut md, st);
    let _ = writeln!(
        md,
        "## Failures\n\n| kind | runs | probability | Wilson 95 % interval |\n|---|---|---|---|"
    );
    for f in &st.failures {
        let _ = writeln!(
            md,
            "| {} | {} | {:.4} | [{:.4}, {:.4}] |",
            f.kind, f.count, f.probability, f.wilson95[0], f.wilson95[1]
        );
    }
    if st.failures.is_empty() {
        let upper = super::stats::wilson95(0, st.runs.max(1))[1];
        let _ = writeln!(md, "| none | 0 | 0 | [0, {upper:.4}] |");
    }
    let _ = writeln!(md, "\n## Metrics\n\n| metric | runs | mean | sd | p1 | p5 | p50 | p95 | p99 |\n|---|---|---|---|---|---|---|---|---|");
    for (name, m) in &st.metrics {
        if m.count == 0 {
            continue;
        }
        let p = |k: &str| num(m.percentiles.get(k).copied());
        let _ = writeln!(
            md,
            "| {name} | {} | {} | {} | {} | {} | {} | {} | {} |",
            m.count,
            num(m.mean),
            num(m.sd),
            p("p1"),
            p("p5"),
            p("p50"),
            p("p95"),
            p("p99")
        );
    }
    let mut strongest: Vec<(&str, &str, f64)> = st
        .sensitivity
        .iter()
        .flat_map(|(metric, by_input)| {
            by_input.iter().filter_map(move |(input, rho)| Some((metric.as_str(), input.as_str(), (*rho)?)))
        })
        .collect();
    strongest.sort_by(|a, b| b.2.abs().total_cmp(&a.2.abs()).then(a.0.cmp(b.0)).then(a.1.cmp(b.1)));
    let _ = writeln!(md, "\n## Sensitivity (Spearman rank correlation, strongest first)\n\n| metric | input | rho |\n|---|---|---|");
    for (metric, input, rho) in strongest.iter().take(20) {
        let _ = writeln!(md, "| {metric} | {input} | {rho:+.3} |");
    }
    if !figures.is_empty() {
        let _ = writeln!(md, "\n## Figures\n");
        for (caption, path) in figures {
            let _ = writeln!(md, "![{caption}]({path})\n");
        }
    }
    md
}
