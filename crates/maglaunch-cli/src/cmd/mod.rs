//! One module per subcommand.

pub mod envelope;
pub mod fit;
pub mod paper;
pub mod presets;
pub mod run;
pub mod validate;
