//! `maglaunch plot RUN_DIR...`: the standard figures of one or several runs (overlaid), or one
//! figure to a chosen file; `--diff` draws the runs after the first as differences from it.
//!
//! Runs are labelled by their directory's name (or `--label`, one per run). One run's figures
//! go into its directory as `NAME.png`; an overlay's as `NAME_vs_OTHER.png` (`NAME_diff_vs_...`
//! for differences), so an overlay never replaces a run's own figures.

use crate::Outcome;
use anyhow::{bail, Context};
use maglaunch_plot::figures::{standard, Options, STANDARD};
use maglaunch_plot::{render, RunTable};
use std::path::{Path, PathBuf};

/// What `plot` was asked for.
/// `maglaunch plot`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// Run directories (each with timeseries.csv and summary.json).
    #[arg(required = true)]
    pub runs: Vec<PathBuf>,
    /// One figure only (the plot crate's standard figures).
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(STANDARD))]
    pub figure: Option<String>,
    /// Output file (.png or .svg) with --figure, else a directory (default: the first run's).
    #[arg(short = 'o', long)]
    pub out: Option<PathBuf>,
    /// Draw the runs after the first as their difference from the first.
    #[arg(long)]
    pub diff: bool,
    /// Label of a run in legends and file names (once per run, in order; default: the
    /// directory's name).
    #[arg(long = "label")]
    pub labels: Vec<String>,
    /// Angles (attitude, angle of attack) in degrees instead of radians.
    #[arg(long)]
    pub degrees: bool,
}

/// The runs, each labelled by `--label` or its directory's name (made unique).
fn read_runs(dirs: &[PathBuf], labels: &[String]) -> anyhow::Result<Vec<RunTable>> {
    if !labels.is_empty() && labels.len() != dirs.len() {
        bail!(
            "--label was given {} times for {} run directories: give one per run, or none",
            labels.len(),
            dirs.len()
        );
    }
    let mut runs = dirs.iter().map(|d| RunTable::read_dir(d)).collect::<Result<Vec<_>, _>>()?;
    for (k, run) in runs.iter_mut().enumerate() {
        if let Some(l) = labels.get(k) {
            run.name.clone_from(l);
        }
    }
    // Two directories of one name (a/x, b/x): number them, so legends tell them apart.
    let names: Vec<String> = runs.iter().map(|r| r.name.clone()).collect();
    for (k, run) in runs.iter_mut().enumerate() {
        if names.iter().filter(|n| **n == names[k]).count() > 1 {
            run.name = format!("{} [{}]", names[k], k + 1);
        }
    }
    Ok(runs)
}

/// The file a figure goes to when no `-o FILE` names it.
fn default_path(dir: &Path, name: &str, runs: &[RunTable], diff: bool) -> PathBuf {
    let others: Vec<String> = runs[1..].iter().map(|r| file_safe(&r.name)).collect();
    let stem = match (others.is_empty(), diff) {
        (true, _) => name.to_owned(),
        (false, false) => format!("{name}_vs_{}", others.join("_")),
        (false, true) => format!("{name}_diff_vs_{}", others.join("_")),
    };
    dir.join(format!("{stem}.png"))
}

fn file_safe(label: &str) -> String {
    label.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '.' { c } else { '_' }).collect()
}

pub fn execute(args: &Args) -> anyhow::Result<Outcome> {
    let (dirs, figure, out) = (&args.runs[..], args.figure.as_deref(), args.out.as_deref());
    let options = Options { diff: args.diff, degrees: args.degrees };
    if options.diff && dirs.len() < 2 {
        bail!("--diff needs at least two run directories");
    }
    let runs = read_runs(dirs, &args.labels)?;
    let names: Vec<&str> = figure.map_or_else(|| STANDARD.to_vec(), |f| vec![f]);
    let mut figures = Vec::new();
    for name in names {
        let Some(fig) = standard(name, &runs, options)? else {
            if figure.is_some() {
                bail!("figure `{name}` does not apply to these runs (no lateral motion, no UAV, or no cart)");
            }
            continue;
        };
        figures.push((name, fig));
    }
    if figures.is_empty() {
        bail!("no standard figure applies to these runs");
    }
    if let (Some(_), Some(file), [(_, fig)]) = (figure, out, &figures[..]) {
        // One figure to a named file: written atomically on its own.
        render(fig, file).with_context(|| format!("cannot write {}", file.display()))?;
        println!("wrote {}", file.display());
        return Ok(Outcome::Ok);
    }
    let dir = out.unwrap_or(&dirs[0]);
    std::fs::create_dir_all(dir).with_context(|| {
        format!(
            "cannot create the figure directory {} (-o names a directory without --figure)",
            dir.display()
        )
    })?;
    // The set as one unit: every figure drawn beside, then all moved in (a full disk leaves
    // none of them, not part of the set).
    let files: Vec<PathBuf> =
        figures.iter().map(|(name, _)| default_path(dir, name, &runs, options.diff)).collect();
    maglaunch::output::publish_into(dir, |staging| {
        for ((_, fig), path) in figures.iter().zip(&files) {
            let name = path.file_name().unwrap_or_default();
            render(fig, &staging.join(name)).map_err(std::io::Error::other)?;
        }
        Ok(())
    })?;
    for path in &files {
        println!("wrote {}", path.display());
    }
    Ok(Outcome::Ok)
}
