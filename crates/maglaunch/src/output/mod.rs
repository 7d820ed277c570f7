//! Outputs: the channel table of a run (`channels`), one exporter per file format behind one
//! trait (`csv_table`, `parquet_table`, `summary`), the columnar [`Table`](table::Table) with
//! declared units that runs tables are too (`table`, its Arrow schema in `arrow_schema`),
//! provenance and publication of a directory as one unit (`provenance`), and atomic writing
//! of single files (`atomic`). Every run kind (cart,
//! takeoff, free flight) is written by the same exporters.

pub mod arrow_schema;
mod atomic;
pub mod channels;
mod csv_table;
mod lock;
mod parquet_table;
mod provenance;
mod publish;
mod summary;
pub mod table;
mod utc;

pub use atomic::{abandon_unfinished_writes, create_output_dir, write_atomically, write_json_atomically};
pub use channels::{channel, channels_of, Channel, Source, CART_CHANNELS, TIME, UAV_CHANNELS};
pub use csv_table::{format_number, TimeseriesCsv};
pub use lock::{claim, LockError, OutputLock};
pub use parquet_table::{timeseries_table, TimeseriesParquet};
pub use provenance::{Provenance, COMMIT};
pub use publish::{check_target, default_dir, publish_dir, publish_into, resolve_link, OutputError};
pub use summary::{Summary, SummaryJson};
pub use utc::utc_now;

use crate::launch::RunResult;
use std::io;
use std::path::{Path, PathBuf};

/// One output file format.
pub trait Exporter {
    fn file_name(&self) -> &'static str;
    fn write(&self, run: &RunResult, out: &mut dyn io::Write) -> io::Result<()>;
}

/// The time-series formats of a run directory (`summary.json` is always written).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeriesFormat {
    #[default]
    Csv,
    Parquet,
    Both,
}

impl SeriesFormat {
    fn exporters(self) -> Vec<&'static dyn Exporter> {
        match self {
            SeriesFormat::Csv => vec![&TimeseriesCsv],
            SeriesFormat::Parquet => vec![&TimeseriesParquet],
            SeriesFormat::Both => vec![&TimeseriesCsv, &TimeseriesParquet],
        }
    }
}

/// Writes a run's files into `dir` (no provenance): the time series in `format` and
/// `summary.json`.
pub fn write_run_files_as(dir: &Path, run: &RunResult, format: SeriesFormat) -> io::Result<()> {
    for e in format.exporters().into_iter().chain([&SummaryJson as &dyn Exporter]) {
        write_atomically(&dir.join(e.file_name()), |w| e.write(run, w))?;
    }
    Ok(())
}

/// Writes `provenance.json` (and `scenario.toml` when given) into `dir`.
pub fn write_provenance(dir: &Path, provenance: &Provenance, scenario_toml: Option<&str>) -> io::Result<()> {
    if let Some(text) = scenario_toml {
        write_atomically(&dir.join("scenario.toml"), |w| w.write_all(text.as_bytes()))?;
    }
    write_json_atomically(&dir.join("provenance.json"), provenance)
}

/// Publishes a run directory as one unit: `timeseries.csv`, `summary.json`, the resolved
/// `scenario.toml` and `provenance.json`; returns the paths written.
pub fn write_run(
    dir: &Path,
    run: &RunResult,
    provenance: &Provenance,
    scenario_toml: &str,
    force: bool,
) -> Result<Vec<PathBuf>, OutputError> {
    write_run_as(dir, run, provenance, scenario_toml, force, SeriesFormat::Csv)
}

/// As [`write_run`], the time series in `format`.
pub fn write_run_as(
    dir: &Path,
    run: &RunResult,
    provenance: &Provenance,
    scenario_toml: &str,
    force: bool,
    format: SeriesFormat,
) -> Result<Vec<PathBuf>, OutputError> {
    let provenance = Provenance { wall_s: Some(run.solver.wall_s), ..provenance.clone() };
    publish_dir(dir, force, |d| {
        write_run_files_as(d, run, format)?;
        write_provenance(d, &provenance, Some(scenario_toml))
    })
}
