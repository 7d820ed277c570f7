//! `timeseries.csv`: a header of the run's channel names, one row per output sample, each
//! value in its shortest round-trip representation (`zmij`, the shortest-round-trip formatter
//! serde_json uses: reading the file back gives the bits in memory), `-0.0` written as `0` (a
//! sign on zero is noise in a data file), and an empty cell where a channel's body has no row
//! (the cart after its phase ended).
//!
//! Rows are built into one reused byte buffer, written by index: no allocation per value or
//! per row, no capacity test per byte, and no `memcpy` call per number. A default takeoff
//! writes ~340,000 cells, so what a cell costs beside its number's digits is a sixth of the
//! whole run's instructions. A number equal to the last one formatted (since the buffer was
//! last written out) reuses that text: the formatter is ~170 instructions a number, the
//! copy ~10.

use super::channels::{channels_of, Channel, Source};
use super::Exporter;
use crate::launch::{Observation, RunResult, UavRow};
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
        let groups = ChannelGroups::of(&channels);
        let mut lines = Lines::for_cells(channels.len(), BLOCK_BYTES);
        for i in 0..run.len() {
            lines.number(run.t_s(i));
            lines.cells(run.cart.get(i), &groups.cart);
            lines.cells(run.uav.get(i), &groups.uav);
            lines.end_line(out)?;
        }
        lines.finish(out)
    }
}

/// The extractors of a run's channels after `t_s`, by body (the order of `channels_of`).
struct ChannelGroups {
    cart: Vec<fn(&Observation) -> f64>,
    uav: Vec<fn(&UavRow) -> f64>,
}

impl ChannelGroups {
    fn of(channels: &[&Channel]) -> Self {
        let mut groups = Self { cart: Vec::new(), uav: Vec::new() };
        for c in channels {
            match c.source {
                Source::Time => {}
                Source::Cart(f) => groups.cart.push(f),
                Source::Uav(f) => groups.uav.push(f),
            }
        }
        groups
    }
}

/// The longest text `zmij` writes for an `f64` (`-2.2250738585072014e-308`), with its comma.
const CELL_BYTES: usize = 25;

/// How many bytes of lines [`Lines`] gathers before it writes them: one write per ~100 lines
/// of a takeoff instead of one per line (each cost ~90 instructions and a copy into the
/// writer's buffer, and the writer a system call per 8 KiB).
const BLOCK_BYTES: usize = 64 * 1024;

/// CSV lines under construction in one buffer, written out in blocks of `block_bytes` or
/// more: the buffer holds a block and one more line with every cell at its widest.
struct Lines {
    bytes: Vec<u8>,
    len: usize,
    block_bytes: usize,
    num: zmij::Buffer,
    /// The last number formatted since the last write: its bits (0, which no formatted
    /// number has, when none yet: zeros are written without the formatter), and where its
    /// text is.
    last: (u64, usize, usize),
}

impl Lines {
    fn for_cells(cells: usize, block_bytes: usize) -> Self {
        Self {
            bytes: vec![0; block_bytes + cells * CELL_BYTES + 1],
            len: 0,
            block_bytes,
            num: zmij::Buffer::new(),
            last: (0, 0, 0),
        }
    }

    /// The cells of one body's channels: its values, or empty cells where it has no row.
    #[inline]
    fn cells<R>(&mut self, row: Option<&R>, extractors: &[fn(&R) -> f64]) {
        match row {
            Some(r) => {
                for f in extractors {
                    self.comma_number(f(r));
                }
            }
            None => extractors.iter().for_each(|_| self.push(b',')),
        }
    }

    #[inline]
    fn push(&mut self, byte: u8) {
        self.bytes[self.len] = byte;
        self.len += 1;
    }

    /// A number's text.
    #[inline(always)]
    fn number(&mut self, v: f64) {
        self.cell::<false>(v);
    }

    /// A comma and a number's text.
    #[inline(always)]
    fn comma_number(&mut self, v: f64) {
        self.cell::<true>(v);
    }

    /// A cell, written into a fixed-size window of the buffer: one bounds test for the cell
    /// instead of one for each of its parts. A value equal to the last one formatted takes
    /// that one's text again: a symmetric cart's left and right supports have equal gaps and
    /// forces, an eighth of a default takeoff's numbers. Zeros are tested first, so the
    /// `last` of nothing formatted yet (bits 0) never matches.
    #[inline(always)]
    fn cell<const COMMA: bool>(&mut self, v: f64) {
        let at = self.len;
        let (done, rest) = self.bytes.split_at_mut(at);
        let cell: &mut [u8; CELL_BYTES] = (&mut rest[..CELL_BYTES]).try_into().expect("a cell's room");
        if COMMA {
            cell[0] = b',';
        }
        let text_at = usize::from(COMMA);
        let text = &mut cell[text_at..];
        let n = if v == 0.0 {
            text[0] = b'0';
            1
        } else if v.to_bits() == self.last.0 {
            let (_, from, n) = self.last;
            copy_short(text, &done[from..from + n]);
            n
        } else {
            let n = write_number(text, &mut self.num, v);
            self.last = (v.to_bits(), at + text_at, n);
            n
        };
        self.len = at + text_at + n;
    }

    /// Ends a line; writes the lines gathered once they fill a block.
    fn end_line(&mut self, out: &mut dyn io::Write) -> io::Result<()> {
        self.push(b'\n');
        if self.len >= self.block_bytes {
            self.write_gathered(out)?;
        }
        Ok(())
    }

    /// Writes the lines gathered; what is written is not repeated from.
    fn write_gathered(&mut self, out: &mut dyn io::Write) -> io::Result<()> {
        out.write_all(&self.bytes[..self.len])?;
        self.len = 0;
        self.last = (0, 0, 0);
        Ok(())
    }

    /// Writes the last lines.
    fn finish(mut self, out: &mut dyn io::Write) -> io::Result<()> {
        self.write_gathered(out)
    }
}

/// Writes the text of [`format_number`] at the start of `out` (at least [`CELL_BYTES`] long)
/// and returns its length. Exact zeros (a symmetric run's lateral channels) skip the
/// formatter. (A shortcut for small integers, a constant thrust or the `attached` flag, cost
/// the other 190,000 numbers of a default takeoff as much as it saved: measured, dropped.)
#[inline(always)]
fn write_number(out: &mut [u8], num: &mut zmij::Buffer, v: f64) -> usize {
    if v == 0.0 {
        out[0] = b'0';
        return 1;
    }
    let text = format_number(num, v).as_bytes();
    copy_short(out, text);
    text.len()
}

/// Copies `src` (at most 32 bytes, as every number's text is) to the start of `dst` in two
/// overlapping fixed-size moves: a `memcpy` call per number cost more than the copy itself.
/// Both halves are read before either is written: copied slice to slice, the compiler may
/// see the two moves as one copy of `n` bytes and call `memcpy` after all (it did, in one
/// build: +1.8 M instructions a default takeoff).
#[inline(always)]
fn copy_short(dst: &mut [u8], src: &[u8]) {
    let n = src.len();
    if n >= 16 {
        let (head, tail) = (u128_at(src, 0), u128_at(src, n - 16));
        dst[..16].copy_from_slice(&head.to_ne_bytes());
        dst[n - 16..n].copy_from_slice(&tail.to_ne_bytes());
    } else if n >= 8 {
        let (head, tail) = (u64_at(src, 0), u64_at(src, n - 8));
        dst[..8].copy_from_slice(&head.to_ne_bytes());
        dst[n - 8..n].copy_from_slice(&tail.to_ne_bytes());
    } else {
        dst.iter_mut().zip(src).for_each(|(d, s)| *d = *s);
    }
}

/// The 16 bytes of `bytes` at `at`, as one value.
#[inline(always)]
fn u128_at(bytes: &[u8], at: usize) -> u128 {
    u128::from_ne_bytes(*bytes[at..].first_chunk().expect("16 bytes"))
}

/// The 8 bytes of `bytes` at `at`, as one value.
#[inline(always)]
fn u64_at(bytes: &[u8], at: usize) -> u64 {
    u64::from_ne_bytes(*bytes[at..].first_chunk().expect("8 bytes"))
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

    /// Lines are their numbers' texts joined by commas, whether a number is formatted or
    /// repeats the last one formatted: repeats next to each other and across zeros, zeros at
    /// the start (where nothing was formatted yet), and a line's first number equal to the
    /// last line's last. Written in one block, and in a block per line, where a repeat must
    /// not be copied from text already written (and overwritten by the zero before it).
    #[test]
    fn analytic_lines_are_their_numbers_text() {
        let third = 1.0 / 3.0;
        let lines: [&[f64]; 5] = [
            &[0.0, 0.0, -0.0, 2.5, 2.5, 0.0, 2.5, -2.5, -2.5, third, third, f64::NAN, f64::NAN, 1e300],
            &[1e300, 1e300, 0.0, f64::MIN_POSITIVE / 3.0, f64::MIN_POSITIVE / 3.0, 7.0, 7.0],
            &[7.0, 0.0, 0.0, 0.125, 20.0, 20.0, 20.0],
            &[1.5],
            &[0.0, 1.5, 1.5],
        ];
        let mut num = zmij::Buffer::new();
        let text = |v: &[f64], num: &mut zmij::Buffer| -> String {
            let cells: Vec<String> = v.iter().map(|&x| format_number(num, x).to_owned()).collect();
            cells.join(",") + "\n"
        };
        let expected: String = lines.iter().map(|l| text(l, &mut num)).collect();
        for block_bytes in [BLOCK_BYTES, 1] {
            let mut out = Vec::new();
            let mut w = Lines::for_cells(lines.iter().map(|l| l.len()).max().unwrap(), block_bytes);
            for values in lines {
                w.number(values[0]);
                values[1..].iter().for_each(|&v| w.comma_number(v));
                w.end_line(&mut out).unwrap();
            }
            w.finish(&mut out).unwrap();
            assert_eq!(String::from_utf8(out).unwrap(), expected, "blocks of {block_bytes} bytes");
        }
    }

    /// A cell holds what the formatter writes, `0` for either zero, and room for the widest.
    #[test]
    fn analytic_cell_text_is_the_formatters_text() {
        let mut num = zmij::Buffer::new();
        let mut cell = [0u8; CELL_BYTES];
        let widest = [-2.2250738585072014e-308, -1.7976931348623157e308, f64::MIN_POSITIVE / 3.0];
        let others = [0.5, -0.5, 1.0 + f64::EPSILON, 50.0, -20.0, 1.0, 1e15, 2.5e9, -4e-9, f64::NAN];
        for v in widest.into_iter().chain(others) {
            let n = write_number(&mut cell, &mut num, v);
            let expected = format_number(&mut num, v).to_owned();
            assert_eq!(std::str::from_utf8(&cell[..n]).unwrap(), expected, "{v:e}");
        }
        for zero in [0.0, -0.0] {
            let n = write_number(&mut cell, &mut num, zero);
            assert_eq!(&cell[..n], b"0");
        }
        assert_eq!(format_number(&mut num, widest[0]).len(), CELL_BYTES - 1);
    }
}
