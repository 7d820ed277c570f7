//! `timeseries.csv`: a header of [`CART_COLUMNS`], one row per output sample, full precision
//! (shortest round-trip representation of each f64).

use super::channels::{columns_of, row_of, CART_COLUMNS};
use super::Exporter;
use crate::launch::RunResult;
use std::io;

pub struct TimeseriesCsv;

impl Exporter for TimeseriesCsv {
    fn file_name(&self) -> &'static str {
        "timeseries.csv"
    }

    fn write(&self, run: &RunResult, out: &mut dyn io::Write) -> io::Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(columns_of(run))?;
        let mut buf = Vec::with_capacity(CART_COLUMNS.len());
        for i in 0..run.samples.len() {
            buf.clear();
            // `+ 0.0` turns -0.0 into 0.0: a sign on zero is noise in a data file.
            buf.extend(row_of(run, i).iter().map(|v| (v + 0.0).to_string()));
            w.write_record(&buf)?;
        }
        w.flush()
    }
}
