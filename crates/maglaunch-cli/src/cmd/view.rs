//! `maglaunch view RUN_DIR [--out FILE]`: a self-contained HTML replay of a run in 3-D with
//! linked time plots (default `RUN_DIR/replay.html`), written atomically.

use crate::Outcome;
use anyhow::{bail, Context};
use maglaunch::output::write_atomically;
use maglaunch_plot::viewer::{html, Geometry, Replay};
use maglaunch_plot::RunTable;
use std::path::{Path, PathBuf};

/// Accepted exaggerations of the cart's millimetre motion.
const EXAGGERATION: std::ops::RangeInclusive<f64> = 1.0..=1000.0;

/// `maglaunch view`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// A run directory (timeseries.csv, summary.json, scenario.toml).
    pub run: PathBuf,
    /// Output file (default: RUN/replay.html).
    #[arg(short = 'o', long)]
    pub out: Option<PathBuf>,
    /// Factor the cart's heights, lateral offsets and angles are drawn at (they are
    /// millimetres; changeable in the page).
    #[arg(long, default_value_t = 50.0)]
    pub exaggeration: f64,
    /// Replace an existing output file that is not a replay page (one is replaced anyway).
    #[arg(long)]
    pub force: bool,
}

pub fn execute(a: &Args) -> anyhow::Result<Outcome> {
    let (dir, out, exaggeration) = (a.run.as_path(), a.out.as_deref(), a.exaggeration);
    if !EXAGGERATION.contains(&exaggeration) {
        bail!(
            "--exaggeration {exaggeration} is out of range: it must be in [{}, {}]",
            EXAGGERATION.start(),
            EXAGGERATION.end()
        );
    }
    let run = RunTable::read_dir(dir)?;
    let (summary, scenario) = maglaunch_plot::read_description(dir)?;
    let replay = Replay {
        run: &run,
        geometry: Geometry::of_scenario(scenario.as_ref()),
        separation_t_s: summary["separation"]["t_s"].as_f64(),
        touchdown_t_s: summary["touchdown"]["t_s"].as_f64().filter(|_| summary["landing"].is_object()),
        exaggeration,
    };
    let page = html(&replay)?;
    let path =
        maglaunch::output::resolve_link(&out.map_or_else(|| dir.join("replay.html"), Path::to_path_buf))?;
    let _claim = maglaunch::output::claim(&path)?;
    if path.is_dir() {
        bail!("--out {} is a directory: give the replay page's file name", path.display());
    }
    if path.exists() && !a.force && !is_replay_page(&path) {
        bail!("{} exists and is not a replay page: pass --force to replace it", path.display());
    }
    write_atomically(&path, |w| w.write_all(page.as_bytes()))
        .with_context(|| format!("cannot write {}", path.display()))?;
    println!(
        "wrote {} ({:.1} MB; open it in a browser, no network needed)",
        path.display(),
        page.len() as f64 / 1e6
    );
    Ok(Outcome::Ok)
}

/// Whether the file at `path` is a replay page this command wrote (its first bytes say so).
fn is_replay_page(path: &Path) -> bool {
    use std::io::Read;
    let mut head = [0u8; 256];
    let n = std::fs::File::open(path).and_then(|mut f| f.read(&mut head)).unwrap_or(0);
    String::from_utf8_lossy(&head[..n]).contains("<title>maglaunch replay: ")
}
