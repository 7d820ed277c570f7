//! `timeseries.parquet`: the same channels as `timeseries.csv` (the one channel table), as
//! 64-bit float columns, a missing body row a null. The units are in the column names, as in
//! the CSV, and once more as a JSON map `{"cart_x_m": "m", ...}` under the file's key-value
//! metadata key `maglaunch.units`, and as each field's `unit` in the file's Arrow schema
//! (pandas, polars and MATLAB read it as field metadata). Snappy-compressed, one row group
//! ([`super::table`]).

use super::channels::channels_of;
use super::table::{units_entry, Column, Table, Values};
use super::Exporter;
use crate::launch::RunResult;
use std::io;

pub struct TimeseriesParquet;

/// The run's channels as a table.
pub fn timeseries_table(run: &RunResult) -> Table {
    let channels = channels_of(run);
    let columns = channels
        .iter()
        .map(|c| {
            let values = (0..run.len()).map(|i| c.value(run, i)).collect();
            Column { name: c.name.to_owned(), values: Values::Float(values) }
        })
        .collect();
    let metadata = vec![
        ("maglaunch.scenario".to_owned(), run.name.clone()),
        units_entry(channels.iter().map(|c| (c.name.to_owned(), c.unit))),
    ];
    Table { columns, metadata }
}

impl Exporter for TimeseriesParquet {
    fn file_name(&self) -> &'static str {
        "timeseries.parquet"
    }

    fn write(&self, run: &RunResult, out: &mut dyn io::Write) -> io::Result<()> {
        out.write_all(&timeseries_table(run).to_parquet().map_err(io::Error::other)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::load_simulation;

    #[test]
    fn regress_parquet_series_read_back_bit_identical_with_units() {
        let run = load_simulation("paper-takeoff-calm", &["simulation.output_rate_hz=50".into()])
            .unwrap()
            .run()
            .unwrap();
        let bytes = timeseries_table(&run).to_parquet().unwrap();
        let back = Table::read_parquet(bytes).unwrap();
        assert_eq!(back.rows(), run.len());
        for c in channels_of(&run) {
            let Some(Values::Float(col)) = back.column(c.name) else { panic!("no column {}", c.name) };
            for (i, v) in col.iter().enumerate() {
                assert_eq!(v.map(f64::to_bits), c.value(&run, i).map(f64::to_bits), "{} row {i}", c.name);
            }
        }
        let units: serde_json::Value = serde_json::from_str(back.meta("maglaunch.units").unwrap()).unwrap();
        assert_eq!(units["cart_x_m"], "m");
        assert_eq!(units["uav_airspeed_m_s"], "m/s");
    }
}
