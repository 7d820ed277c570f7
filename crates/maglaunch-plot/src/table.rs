//! A run's time series as named columns, with its time-axis markers: from a run directory
//! (`timeseries.csv`, `summary.json`, `scenario.toml`) or from a run in memory.

use crate::{timeline, Marker, PlotError};
use maglaunch::launch::{RunResult, Simulation};
use maglaunch::output::channels_of;
use std::path::Path;

/// A run directory's `summary.json` (`Null` if the directory has none) and resolved
/// `scenario.toml` (`None` if it has none): a file that is there but cannot be read, or is
/// not JSON or TOML, is an error naming it, never read as if it were absent.
pub fn read_description(dir: &Path) -> Result<(serde_json::Value, Option<toml::Table>), PlotError> {
    let err = |file: &str, message: String| PlotError::Read {
        dir: dir.display().to_string(),
        message: format!("{file}: {message}"),
    };
    let read = |file: &str| -> Result<Option<String>, PlotError> {
        let path = dir.join(file);
        if !path.exists() {
            return Ok(None);
        }
        maglaunch::input::read_text(&path, maglaunch::input::RUN_DESCRIPTION)
            .map(Some)
            .map_err(|e| err(file, e.reason))
    };
    let summary = match read("summary.json")? {
        Some(text) => {
            serde_json::from_str(&text).map_err(|e| err("summary.json", format!("not JSON ({e})")))?
        }
        None => serde_json::Value::Null,
    };
    let scenario = match read("scenario.toml")? {
        Some(text) => Some(
            text.parse::<toml::Table>()
                .map_err(|e| err("scenario.toml", format!("not TOML ({})", e.message())))?,
        ),
        None => None,
    };
    Ok((summary, scenario))
}

#[derive(Debug, Clone, PartialEq)]
pub struct RunTable {
    /// The run's label in legends and titles: the directory's name (or `--label`), the
    /// scenario's name for a run in memory.
    pub name: String,
    /// Events, thrust switches and gust windows, in time order.
    pub markers: Vec<Marker>,
    pub columns: Vec<String>,
    /// Column-major: `data[c][i]` is column `c` at row `i`.
    pub data: Vec<Vec<f64>>,
}

impl RunTable {
    /// The run's channels (the same table the CSV is written from); NaN where a channel's
    /// body has no row, as an empty CSV cell reads.
    pub fn from_run(run: &RunResult) -> Self {
        let channels = channels_of(run);
        let data = channels
            .iter()
            .map(|c| {
                let mut column = Vec::with_capacity(run.len());
                c.extend_column(run, &mut column);
                column
            })
            .collect();
        Self {
            name: run.name.clone(),
            markers: timeline::of_run(run, None),
            columns: channels.iter().map(|c| c.name.to_owned()).collect(),
            data,
        }
    }

    /// [`RunTable::from_run`] with the markers of `sim`'s wind (its gust windows) too.
    pub fn from_simulation_run(sim: &Simulation, run: &RunResult) -> Self {
        Self { markers: timeline::of_run(run, Some(sim)), ..Self::from_run(run) }
    }

    /// Reads a run directory: `timeseries.csv` (at least one row), the events and thrust
    /// segments of `summary.json` and the gusts of `scenario.toml`. The run is labelled by the
    /// directory's name.
    pub fn read_dir(dir: &Path) -> Result<Self, PlotError> {
        let err = |message: String| PlotError::Read { dir: dir.display().to_string(), message };
        if !dir.exists() {
            return Err(err("does not exist".into()));
        }
        if !dir.is_dir() {
            return Err(err("is not a directory".into()));
        }
        let csv_path = dir.join("timeseries.csv");
        if !csv_path.is_file() {
            return Err(err(
                "is not a run directory: it has no timeseries.csv (`maglaunch run --out DIR` writes one)"
                    .into(),
            ));
        }
        let text = maglaunch::input::read_text(&csv_path, maglaunch::input::TIMESERIES)
            .map_err(|e| err(format!("timeseries.csv: {}", e.reason)))?;
        let mut rdr = csv::Reader::from_reader(text.as_bytes());
        let columns: Vec<String> =
            rdr.headers().map_err(|e| err(e.to_string()))?.iter().map(str::to_owned).collect();
        let mut data = vec![Vec::new(); columns.len()];
        for (n, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| err(e.to_string()))?;
            for (col, v) in data.iter_mut().zip(rec.iter()) {
                // An empty cell: the channel's body has no row there (the cart after its phase).
                let value = if v.is_empty() { Ok(f64::NAN) } else { v.parse::<f64>() };
                col.push(value.map_err(|_| err(format!("row {}: `{v}` is not a number", n + 2)))?);
            }
        }
        if data.first().is_none_or(Vec::is_empty) {
            return Err(err("timeseries.csv has no rows: there is nothing to plot".into()));
        }
        let (summary, scenario) = read_description(dir)?;
        let t_end = data[0].last().copied().unwrap_or(0.0);
        let markers = timeline::of_dir(&summary, scenario.as_ref(), t_end);
        let name = dir
            .canonicalize()
            .ok()
            .and_then(|d| d.file_name().map(|n| n.to_string_lossy().into_owned()))
            .unwrap_or_else(|| "run".into());
        Ok(Self { name, markers, columns, data })
    }

    pub fn column(&self, name: &str) -> Result<&[f64], PlotError> {
        self.columns
            .iter()
            .position(|c| c == name)
            .map(|i| self.data[i].as_slice())
            .ok_or_else(|| PlotError::MissingColumn { run: self.name.clone(), column: name.into() })
    }

    pub fn has(&self, name: &str) -> bool {
        self.columns.iter().any(|c| c == name)
    }

    /// `scale * column`, for unit conversion (m -> mm).
    pub fn scaled(&self, name: &str, scale: f64) -> Result<Vec<f64>, PlotError> {
        Ok(self.column(name)?.iter().map(|v| v * scale).collect())
    }
}
