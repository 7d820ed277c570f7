//! Analysis of run results: metrics of one run (`metrics`) and the paper's claims set beside
//! ours (`paper`).

pub mod design;
pub mod envelope;
pub mod metrics;
pub mod modes;
pub mod paper;
