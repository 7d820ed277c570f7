//! Outputs of a run: the channel table (`channels`), one exporter per file format behind one
//! trait (`csv`, `summary`), and atomic writing (`atomic`) so an interrupted run never leaves
//! a half-written file.

mod atomic;
pub mod channels;
mod csv_table;
mod free_flight;
mod summary;

pub use atomic::write_atomically;
pub use channels::{cart_row, columns_of, row_of, uav_row, CART_COLUMNS, UAV_COLUMNS};
pub use csv_table::TimeseriesCsv;
pub use free_flight::write_free_flight;
pub use summary::{Summary, SummaryJson};

use crate::launch::RunResult;
use std::io;
use std::path::{Path, PathBuf};

/// One output file format.
pub trait Exporter {
    fn file_name(&self) -> &'static str;
    fn write(&self, run: &RunResult, out: &mut dyn io::Write) -> io::Result<()>;
}

/// Writes `timeseries.csv` and `summary.json` of `run` into `dir` (created if needed);
/// returns the paths written.
pub fn write_run(dir: &Path, run: &RunResult) -> io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let exporters: [&dyn Exporter; 2] = [&TimeseriesCsv, &SummaryJson];
    exporters
        .iter()
        .map(|e| {
            let path = dir.join(e.file_name());
            write_atomically(&path, |w| e.write(run, w))?;
            Ok(path)
        })
        .collect()
}
