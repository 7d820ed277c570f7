//! Progress of a run as it integrates, for a front end's progress line: an observer the
//! caller passes in ([`Simulation::run_observed`](super::Simulation::run_observed)), not a
//! process-wide global, so that runs in one process (a batch's threads, a Python session)
//! never see each other's time.

use std::sync::atomic::{AtomicU64, Ordering};

/// The simulated time the latest integration step of a run reached (of the phase being
/// integrated: a takeoff integrates the UAV's flight, then the separated cart's). Shared
/// between the running thread, which writes it once a step, and a reader (a ticker).
#[derive(Debug, Default)]
pub struct StepProgress {
    latest_t_s_bits: AtomicU64,
}

impl StepProgress {
    /// Records a step's time.
    #[inline]
    pub fn note(&self, t_s: f64) {
        self.latest_t_s_bits.store(t_s.to_bits(), Ordering::Relaxed);
    }

    /// The simulated time (s) of the latest step noted (0 before the first).
    pub fn latest_step_t_s(&self) -> f64 {
        f64::from_bits(self.latest_t_s_bits.load(Ordering::Relaxed))
    }
}
