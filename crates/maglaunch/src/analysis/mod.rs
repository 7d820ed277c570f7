//! Studies over runs: the paper's claims set beside ours (`paper`), envelopes of a parameter
//! (`envelope`), the launcher design search (`design`), the modes of the cart, the UAV and the
//! UAV under its autopilot with its loops' margins (`modes`) and the pitch loop's pole
//! placement (`pitch_design`). The
//! metrics of one run are [`crate::launch::metrics`].

pub mod design;
pub mod envelope;
pub mod modes;
pub mod paper;
pub mod pitch_design;
