//! Studies over runs: the paper's claims set beside ours (`paper`), envelopes of a parameter
//! (`envelope`), the launcher design search (`design`) and the cart's modes (`modes`). The
//! metrics of one run are [`crate::launch::metrics`].

pub mod design;
pub mod envelope;
pub mod modes;
pub mod paper;
pub mod pitch_design;
