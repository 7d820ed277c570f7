//! `maglaunch-plot`: figures of runs and of the paper, and the paper's report.
//!
//! Plotting is kept apart from the physics: figures are drawn from [`RunTable`]s (the columns
//! of `timeseries.csv`, read from a run directory or taken from a run in memory). PNG and SVG
//! via plotters with its pure-Rust text rendering (ab_glyph) and a bundled DejaVu Sans
//! (`assets/`, Bitstream Vera licence): no C font stack, nothing fetched.

pub mod batch_figures;
pub mod batch_report;
mod chart;
pub mod figures;
mod font;
pub mod paper_figures;
pub mod report;
mod table;
pub mod timeline;
pub mod viewer;

pub use chart::{
    render, Figure, LegendPlace, Marker, MarkerKind, Panel, PanelReport, Rect, Secondary, Series,
};
pub use table::{read_description, RunTable};

/// Why a figure or report could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("cannot read run directory {dir}: {message}")]
    Read { dir: String, message: String },
    #[error("run {run} has no column `{column}`")]
    MissingColumn { run: String, column: String },
    #[error("cannot draw {path}: {message}")]
    Draw { path: String, message: String },
    #[error("unknown output format of {0}: use .png or .svg")]
    Format(String),
    #[error("unknown figure `{name}`; the figures are: {known}")]
    UnknownFigure { name: String, known: String },
    #[error("{0}")]
    Io(#[from] std::io::Error),
}
