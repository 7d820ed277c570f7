//! `timeseries.csv`: a header of the run's channel names, one row per output sample, each
//! value in its shortest round-trip representation (`zmij`, the shortest-round-trip formatter serde_json uses: reading the file back gives the
//! bits in memory), `-0.0` written as `0` (a sign on zero is noise in a data file), and an
//! empty cell where a channel's body has no row (the cart after its phase ended).
//!
//! Rows are built into one reused byte buffer: no allocation per value or per row.

use super::channels::{channels_of, Channel, Source};
use super::Exporter;
use crate::launch::RunResult;
use std::io;

pub struct TimeseriesCsv;

impl Exporter for TimeseriesCsv {
    fn file_name(&self) -> &'static str {
        "timeseries.csv"
    }

    fn write(&self, run: &RunResult, out: &mut dyn io::Write) -> io::Result<()> {
        let channels = channels_of(run);
        let header: Vec<&str> = channels.iter().map(|c| c.name).collect();
        out.write_all(header.join(",").as_bytes())?;
        out.write_all(b"\n")?;
        let mut line = Vec::with_capacity(24 * channels.len());
        let mut num = zmij::Buffer::new();
        for i in 0..run.len() {
            line.clear();
            write_row(&mut line, &mut num, &channels, run, i);
            out.write_all(&line)?;
        }
        Ok(())
    }
}

fn write_row(line: &mut Vec<u8>, num: &mut zmij::Buffer, channels: &[&Channel], run: &RunResult, i: usize) {
    // The row's bodies looked up once, not per value.
    let (t, cart, uav) = (run.t_s(i), run.cart.get(i), run.uav.get(i));
    for (k, c) in channels.iter().enumerate() {
        if k > 0 {
            line.push(b',');
        }
        let value = match c.source {
            Source::Time => Some(t),
            Source::Cart(f) => cart.map(f),
            Source::Uav(f) => uav.map(f),
        };
        match value {
            // Exact zeros (either sign) are common: a symmetric run's lateral channels.
            Some(0.0) => line.push(b'0'),
            Some(v) => line.extend_from_slice(format_number(num, v).as_bytes()),
            None => {}
        }
    }
    line.push(b'\n');
}

/// Shortest round-trip text of `v`, with `-0.0` as `0` and integers without a fraction.
pub fn format_number(num: &mut zmij::Buffer, v: f64) -> &str {
    let text = num.format(v + 0.0);
    text.strip_suffix(".0").unwrap_or(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_values_read_back_bit_identical() {
        let mut num = zmij::Buffer::new();
        for v in [0.1, -2.5e-300, 1e22, 123456789.125, f64::MIN_POSITIVE, 1.0 / 3.0, 7.0, -0.0] {
            let text = format_number(&mut num, v).to_owned();
            let back: f64 = text.parse().unwrap();
            assert_eq!(back.to_bits(), (v + 0.0).to_bits(), "{v} -> {text}");
        }
        assert_eq!(format_number(&mut num, -0.0), "0");
        assert_eq!(format_number(&mut num, 20.0), "20");
    }
}
