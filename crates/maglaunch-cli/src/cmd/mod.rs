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
