//! A run's time series as named columns: from a run directory (`timeseries.csv`, and the
//! scenario name from `summary.json`) or from a run in memory.

use crate::PlotError;
use maglaunch::launch::RunResult;
use maglaunch::output::channels_of;
use std::path::Path;

#[derive(Debug, Clone, PartialEq)]
pub struct RunTable {
    pub name: String,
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
            .map(|c| (0..run.len()).map(|i| c.value(run, i).unwrap_or(f64::NAN)).collect())
            .collect();
        Self { name: run.name.clone(), columns: channels.iter().map(|c| c.name.to_owned()).collect(), data }
    }

    /// Reads `dir/timeseries.csv`; the run is named by `dir/summary.json`'s scenario (or the
    /// directory name).
    pub fn read_dir(dir: &Path) -> Result<Self, PlotError> {
        let err = |message: String| PlotError::Read { dir: dir.display().to_string(), message };
        let text = std::fs::read_to_string(dir.join("timeseries.csv"))
            .map_err(|e| err(format!("timeseries.csv: {e}")))?;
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
        let name = std::fs::read_to_string(dir.join("summary.json"))
            .ok()
            .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
            .and_then(|v| v["scenario"].as_str().map(str::to_owned))
            .unwrap_or_else(|| dir.file_name().map_or("run".into(), |n| n.to_string_lossy().into_owned()));
        Ok(Self { name, columns, data })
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
