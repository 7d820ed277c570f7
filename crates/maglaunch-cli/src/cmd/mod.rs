//! One module per subcommand.

pub mod batch;
pub mod design;
pub mod envelope;
pub mod fit;
pub mod modes;
pub mod paper;
pub mod plot;
pub mod presets;
pub mod progress;
pub mod run;
pub mod validate;
pub mod view;

/// `x` to `digits` decimals, or `missing` for a value the report does not have.
pub(crate) fn fixed_or(x: Option<f64>, digits: usize, missing: &str) -> String {
    x.map_or_else(|| missing.to_owned(), |v| format!("{v:.digits$}"))
}
