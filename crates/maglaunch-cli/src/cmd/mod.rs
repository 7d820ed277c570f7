//! One module per subcommand.

pub mod paper;
pub mod presets;
pub mod run;
pub mod validate;
