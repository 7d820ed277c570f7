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
pub mod reference;
pub mod run;
pub mod validate;
pub mod view;

/// `--out` or the command's default directory ([`maglaunch::output::default_dir`]: the
/// name, and a digest of the changed inputs; each command prints where it wrote).
pub(crate) fn out_dir(out: Option<&std::path::Path>, stem: &str, inputs: &[String]) -> std::path::PathBuf {
    out.map_or_else(|| maglaunch::output::default_dir(stem, inputs), std::path::Path::to_path_buf)
}

/// `x` to `digits` decimals, or `missing` for a value the report does not have.
pub(crate) fn fixed_or(x: Option<f64>, digits: usize, missing: &str) -> String {
    x.map_or_else(|| missing.to_owned(), |v| format!("{v:.digits$}"))
}
