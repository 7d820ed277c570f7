//! `maglaunch plot RUN_DIR...`: the standard figures of one or several runs (overlaid), or one
//! figure to a chosen file; `--diff` draws the runs after the first as differences from it.

use crate::Outcome;
use anyhow::{bail, Context};
use maglaunch_plot::figures::{standard, STANDARD};
use maglaunch_plot::{render, RunTable};
use std::path::{Path, PathBuf};

pub fn execute(
    dirs: &[PathBuf],
    figure: Option<&str>,
    out: Option<&Path>,
    diff: bool,
) -> anyhow::Result<Outcome> {
    if diff && dirs.len() < 2 {
        bail!("--diff needs at least two run directories");
    }
    let runs = dirs.iter().map(|d| RunTable::read_dir(d)).collect::<Result<Vec<_>, _>>()?;
    let names: Vec<&str> = match figure {
        Some(f) => vec![f],
        None => STANDARD.to_vec(),
    };
    for name in names {
        let Some(fig) = standard(name, &runs, diff)? else {
            if figure.is_some() {
                bail!("figure `{name}` does not apply to these runs (no lateral motion, or no UAV)");
            }
            continue;
        };
        let path = match (figure, out) {
            (Some(_), Some(file)) => file.to_path_buf(),
            (None, Some(dir)) => {
                std::fs::create_dir_all(dir).with_context(|| {
                    format!(
                        "cannot create the figure directory {} (-o names a directory without --figure)",
                        dir.display()
                    )
                })?;
                dir.join(format!("{name}.png"))
            }
            (_, None) => dirs[0].join(format!("{name}{}.png", if diff { "_diff" } else { "" })),
        };
        render(&fig, &path).with_context(|| format!("cannot write {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(Outcome::Ok)
}
