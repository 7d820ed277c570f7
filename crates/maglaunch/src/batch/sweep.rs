//! Sweeps: a full-factorial grid over scenario paths (`PATH=LO:HI:N`, `N` equally spaced
//! values from `LO` to `HI` inclusive; the last grid varies fastest), a list of runs (a CSV
//! file whose header names the paths and whose rows are the runs' values), or a list crossed
//! with a grid.

use super::params::{Base, ParamPath, ParamValue, MAX_EXACT_WHOLE};
use super::RunInputs;
use crate::scenario::ScenarioError;

/// One grid axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub path: ParamPath,
    pub lo: f64,
    pub hi: f64,
    pub n: usize,
    /// The field takes whole numbers only (a seed, a count): every value of the axis is one,
    /// and is given as an integer.
    pub whole: bool,
}

impl Grid {
    /// Parses `PATH=LO:HI:N` against the base scenario.
    pub fn parse(base: &Base, spec: &str) -> Result<Self, ScenarioError> {
        let bad =
            |reason: &str| ScenarioError::Batch { what: format!("--grid {spec}"), reason: reason.to_owned() };
        let (path, range) = spec.split_once('=').ok_or_else(|| bad("expected PATH=LO:HI:N"))?;
        if path.trim().is_empty() {
            return Err(bad("expected PATH=LO:HI:N: the PATH before `=` is empty"));
        }
        let parts: Vec<&str> = range.split(':').map(str::trim).collect();
        let [lo, hi, n] = parts[..] else { return Err(bad("expected PATH=LO:HI:N")) };
        let number = |s: &str| s.parse::<f64>().ok().filter(|x| x.is_finite());
        let (Some(lo), Some(hi)) = (number(lo), number(hi)) else {
            return Err(bad("LO and HI must be finite numbers"));
        };
        let n: usize = n.parse().map_err(|_| bad("N must be a whole number"))?;
        if !(1..=1_000_000).contains(&n) {
            return Err(bad("N must be 1 to 1000000"));
        }
        if n > 1 && hi == lo {
            return Err(bad("LO and HI are equal: use N = 1 for one value"));
        }
        if n == 1 && hi != lo {
            return Err(bad("a grid of N = 1 is the one value LO: give HI = LO (HI would not run)"));
        }
        if !(hi - lo).is_finite() {
            return Err(bad("HI - LO must be a finite number (the spacing of the values)"));
        }
        let path = base.path(path)?;
        let whole = whole_number_field(base, &path, spec)?;
        let grid = Self { path, lo, hi, n, whole };
        // Beyond 2^53 - 1 a float no longer tells neighbouring whole numbers apart: LO or HI
        // read as 2^53 may have been written 2^53 + 1.
        let exact = MAX_EXACT_WHOLE as f64;
        if whole && (lo.abs() > exact || hi.abs() > exact) {
            return Err(bad("the field takes whole numbers: LO and HI must lie within +-(2^53 - 1)"));
        }
        if whole && (0..n).any(|i| grid.value(i).fract() != 0.0) {
            return Err(bad(
                "the field takes whole numbers: LO, HI and the spacing (HI - LO) / (N - 1) must be whole",
            ));
        }
        Ok(grid)
    }

    /// The `i`-th value as a run's input.
    pub fn input(&self, i: usize) -> ParamValue {
        let x = self.value(i);
        if self.whole {
            ParamValue::Other(toml::Value::Integer(x as i64))
        } else {
            ParamValue::Number(x)
        }
    }

    /// The `i`-th value (`LO` for a grid of one).
    pub fn value(&self, i: usize) -> f64 {
        if self.n == 1 {
            self.lo
        } else if i + 1 == self.n {
            self.hi
        } else {
            self.lo + (self.hi - self.lo) * i as f64 / (self.n - 1) as f64
        }
    }
}

/// Which numbers the field at `path` takes: `Some(false)` any, `Some(true)` whole ones only (a
/// seed, a count), `None` none (a word, a flag).
fn numbers_taken(base: &Base, path: &ParamPath) -> Option<bool> {
    if base.accepts(path, &ParamValue::Number(1.5)) {
        Some(false)
    } else {
        base.accepts(path, &ParamValue::Other(toml::Value::Integer(1))).then_some(true)
    }
}

/// Whether the field at `path` takes whole numbers only (`false`: any number); an error if it
/// takes no number at all (a grid varies numbers: a word or a flag goes into a `--list`).
fn whole_number_field(base: &Base, path: &ParamPath, spec: &str) -> Result<bool, ScenarioError> {
    if let Some(whole) = numbers_taken(base, path) {
        return Ok(whole);
    }
    let kind = base.value_at(path).map_or("not a number".to_owned(), |v| kind_of(&v));
    Err(ScenarioError::Batch {
        what: format!("--grid {spec}"),
        reason: format!(
            "`{path}` is {kind}, not a number: a grid varies numbers (give other values in a --list)"
        ),
    })
}

/// A scenario value's kind as messages name it.
fn kind_of(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(_) => "a number".into(),
        toml::Value::Integer(_) => "a whole number".into(),
        other => format!("a {}", other.type_str()),
    }
}

/// A list of runs: the paths (the header) and each run's values.
#[derive(Debug, Clone, PartialEq)]
pub struct RunList {
    pub paths: Vec<ParamPath>,
    pub rows: Vec<Vec<ParamValue>>,
}

impl RunList {
    /// Parses CSV text: a header of paths, then one line of values per run (numbers, or
    /// any TOML value such as `"brake"` or `true`; a bare word is a string).
    pub fn parse(base: &Base, origin: &str, text: &str) -> Result<Self, ScenarioError> {
        let bad = |reason: String| ScenarioError::Batch { what: format!("--list {origin}"), reason };
        let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(text.as_bytes());
        let header = reader.headers().map_err(|e| bad(e.to_string()))?.clone();
        if let Some(empty) = header.iter().position(|h| h.trim().is_empty()) {
            return Err(bad(format!(
                "the header's column {} is empty: each column names a scenario path",
                empty + 1
            )));
        }
        let paths = header.iter().map(|h| base.path(h)).collect::<Result<Vec<_>, _>>()?;
        if paths.is_empty() {
            return Err(bad("the list has no columns".into()));
        }
        if let Some(message) = repeated_column(&paths) {
            return Err(bad(message));
        }
        // A whole-number column's cells are read as integers, exactly (a seed beyond 2^53
        // included); a fraction there stays a number, which the field then refuses.
        let whole: Vec<bool> = paths.iter().map(|p| numbers_taken(base, p) == Some(true)).collect();
        let cell = |text: &str, whole: bool| match text.trim().parse::<i64>() {
            Ok(i) if whole => ParamValue::Other(toml::Value::Integer(i)),
            _ => ParamValue::parse(text),
        };
        let mut rows = Vec::new();
        for (line, record) in reader.records().enumerate() {
            let record = record.map_err(|e| bad(format!("row {}: {e}", line + 1)))?;
            if rows.len() == MAX_RUNS {
                return Err(bad(format!("the list has more than {MAX_RUNS} runs (the limit)")));
            }
            rows.push(record.iter().zip(&whole).map(|(text, whole)| cell(text, *whole)).collect());
        }
        if rows.is_empty() {
            return Err(bad("the list has no runs".into()));
        }
        let list = Self { paths, rows };
        list.check_values(base).map_err(bad)?;
        Ok(list)
    }

    /// Every cell a value its column's field takes (each column's numbers checked once, each
    /// of its other values once): a word in a number's column is refused before any run,
    /// naming its row and column.
    fn check_values(&self, base: &Base) -> Result<(), String> {
        for (c, path) in self.paths.iter().enumerate() {
            let mut checked: Vec<&ParamValue> = Vec::new();
            let mut number_ok = None;
            for (r, row) in self.rows.iter().enumerate() {
                let value = &row[c];
                if let ParamValue::Other(toml::Value::Integer(i)) = value {
                    if i.unsigned_abs() > MAX_EXACT_WHOLE.unsigned_abs() {
                        return Err(format!(
                            "row {}, column `{path}`: `{i}` is beyond +-{MAX_EXACT_WHOLE} (2^53 - 1, the largest whole number the runs table keeps exactly)",
                            r + 1
                        ));
                    }
                }
                if let ParamValue::Number(x) = value {
                    if !x.is_finite() {
                        return Err(format!(
                            "row {}, column `{path}`: `{}` is not a finite number",
                            r + 1,
                            value.to_text()
                        ));
                    }
                }
                let ok = match value {
                    ParamValue::Number(_) => *number_ok.get_or_insert_with(|| base.accepts(path, value)),
                    other if checked.contains(&other) => true,
                    other => {
                        checked.push(other);
                        base.accepts(path, other)
                    }
                };
                if !ok {
                    let expected = base.value_at(path).map_or("a value of the field".to_owned(), |v| {
                        format!("{} like the scenario's {v}", kind_of(&v))
                    });
                    return Err(format!(
                        "row {}, column `{path}`: `{}` is not a value of the field (expected {expected})",
                        r + 1,
                        value.to_text()
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The message for a path that heads two columns, if one does.
fn repeated_column(paths: &[ParamPath]) -> Option<String> {
    paths.iter().enumerate().find_map(|(i, p)| {
        let j = paths[..i].iter().position(|q| q == p)?;
        Some(format!(
            "the header names `{p}` twice (columns {} and {}): each path is one column",
            j + 1,
            i + 1
        ))
    })
}

/// A sweep: an optional list crossed with grids.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sweep {
    pub list: Option<RunList>,
    pub grids: Vec<Grid>,
}

/// More runs than a sweep may have (a typo such as `:1e9` should not fill memory).
pub const MAX_RUNS: usize = 10_000_000;

impl Sweep {
    /// The list crossed with the grids, checked as a whole: every path one input (a repeated
    /// axis, or an axis over a list column, would give the table two columns of one name and
    /// keep only the last value), none also fixed by `--set` (the sweep would replace it),
    /// at least one input, at most [`MAX_RUNS`] runs.
    pub fn new(base: &Base, list: Option<RunList>, grids: Vec<Grid>) -> Result<Self, ScenarioError> {
        let bad = |what: &str, reason: String| ScenarioError::Batch { what: what.to_owned(), reason };
        let sweep = Self { list, grids };
        if sweep.list.is_none() && sweep.grids.is_empty() {
            return Err(bad("sweep", "give at least one grid PATH=LO:HI:N or a list of runs".into()));
        }
        let (paths, set) = (sweep.paths(), base.set_paths());
        for (i, p) in paths.iter().enumerate() {
            if paths[..i].contains(p) {
                return Err(bad(
                    p.as_str(),
                    "varied twice (a grid axis repeated, or over a list column): each path may be one input"
                        .into(),
                ));
            }
            if set.contains(&p.as_str()) {
                return Err(bad(p.as_str(), "fixed by --set and varied by the sweep: the sweep's values would replace the --set one (drop one of them)".into()));
            }
        }
        if sweep.len().is_none() {
            let sizes: Vec<String> = sweep
                .list
                .iter()
                .map(|l| format!("{} list rows", l.rows.len()))
                .chain(sweep.grids.iter().map(|g| format!("{} ({})", g.n, g.path)))
                .collect();
            return Err(bad(
                "sweep",
                format!("{} runs, more than the limit of {MAX_RUNS}", sizes.join(" x ")),
            ));
        }
        Ok(sweep)
    }

    /// The inputs' paths: the list's, then the grids'.
    pub fn paths(&self) -> Vec<ParamPath> {
        let list = self.list.iter().flat_map(|l| l.paths.iter().cloned());
        list.chain(self.grids.iter().map(|g| g.path.clone())).collect()
    }

    /// The number of runs, if within [`MAX_RUNS`].
    pub fn len(&self) -> Option<usize> {
        let list = self.list.as_ref().map_or(1, |l| l.rows.len());
        self.grids.iter().try_fold(list, |n, g| n.checked_mul(g.n)).filter(|&n| n <= MAX_RUNS)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == Some(0)
    }

    /// Every run's inputs, in order (the last grid fastest).
    pub fn runs(&self) -> Result<Vec<RunInputs>, ScenarioError> {
        let total = self.len().ok_or_else(|| ScenarioError::Override {
            assignment: "--grid".into(),
            reason: format!("the sweep has more than {MAX_RUNS} runs"),
        })?;
        let paths = self.paths();
        let per_list_row: usize = self.grids.iter().map(|g| g.n).product();
        Ok((0..total)
            .map(|index| {
                let mut values = Vec::with_capacity(paths.len());
                if let Some(list) = &self.list {
                    values.extend(
                        list.paths.iter().cloned().zip(list.rows[index / per_list_row].iter().cloned()),
                    );
                }
                let mut rest = index % per_list_row;
                let mut grid_values = Vec::with_capacity(self.grids.len());
                for g in self.grids.iter().rev() {
                    grid_values.push((g.path.clone(), g.input(rest % g.n)));
                    rest /= g.n;
                }
                values.extend(grid_values.into_iter().rev());
                RunInputs { index: index as u64, values }
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    fn base() -> Base {
        Base::new(Scenario::load("paper-longitudinal", &[]).unwrap()).unwrap()
    }

    #[test]
    fn analytic_grid_is_full_factorial_with_the_last_axis_fastest() {
        let b = base();
        let sweep = Sweep {
            list: None,
            grids: vec![
                Grid::parse(&b, "cart.com.x_m=0:0.01:3").unwrap(),
                Grid::parse(&b, "cart.mass_kg=1:2:2").unwrap(),
            ],
        };
        let runs = sweep.runs().unwrap();
        let pairs: Vec<(f64, f64)> =
            runs.iter().map(|r| (r.values[0].1.as_f64().unwrap(), r.values[1].1.as_f64().unwrap())).collect();
        assert_eq!(pairs, [(0.0, 1.0), (0.0, 2.0), (0.005, 1.0), (0.005, 2.0), (0.01, 1.0), (0.01, 2.0)]);
        assert_eq!(runs.iter().map(|r| r.index).collect::<Vec<_>>(), [0, 1, 2, 3, 4, 5]);
    }

    #[test]
    fn analytic_list_rows_cross_the_grid_and_bad_specs_name_themselves() {
        let b = base();
        let list =
            RunList::parse(&b, "list.csv", "cart.mass_kg, track.on_contact\n1.4, penalty\n1.5, stop\n")
                .unwrap();
        let sweep =
            Sweep { list: Some(list), grids: vec![Grid::parse(&b, "cart.com.x_m=0:0.002:2").unwrap()] };
        let runs = sweep.runs().unwrap();
        assert_eq!(runs.len(), 4);
        assert_eq!(runs[3].values[1].1, ParamValue::Other(toml::Value::String("stop".into())));
        assert_eq!(runs[3].values[2].1, ParamValue::Number(0.002));
        for bad in [
            "cart.com.x_m=0:1",
            "cart.com.x_m=0:1:0",
            "cart.com.x_m=a:1:2",
            "cart.nope=0:1:2",
            "cart.com.x_m=1:1:3",
        ] {
            let e = Grid::parse(&b, bad).unwrap_err().to_string();
            assert!(e.contains("cart."), "{bad}: {e}");
        }
        let huge = Sweep { list: None, grids: vec![Grid::parse(&b, "cart.mass_kg=1:2:1000000").unwrap(); 2] };
        assert!(huge.runs().is_err());
    }
}
