//! The rows a run records: the cart's [`Observation`] and the UAV's [`UavRow`] at each output
//! instant, and the vectors they are recorded into ([`RowBuffers`]). Below the phases: every
//! phase writes these, and the run and the outputs read them.

use crate::body::BodyState;
use crate::frames::EulerAngles;
use crate::models::uav_aero::AeroLoads;
use crate::models::SUPPORT_COUNT;
use nalgebra::Vector3;

/// Everything the outputs report at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    pub t_s: f64,
    pub state: BodyState,
    pub velocity_t_m_s: Vector3<f64>,
    /// Acceleration of O relative to T, track axes.
    pub acceleration_t_m_s2: Vector3<f64>,
    pub euler: EulerAngles,
    pub gaps_m: [f64; SUPPORT_COUNT],
    /// Lateral offset of each support from its rail's centre line (track y).
    pub offsets_m: [f64; SUPPORT_COUNT],
    /// Upward force of each support: levitation (with damping) plus any contact force.
    pub support_forces_n: [f64; SUPPORT_COUNT],
    /// Lateral force of each support (track y).
    pub lateral_forces_n: [f64; SUPPORT_COUNT],
    pub thrust_n: f64,
    /// The stabiliser's front and rear lateral forces (track y), if the cart has one.
    pub stabiliser_n: Option<[f64; 2]>,
}

impl Observation {
    /// Total upward levitation force, N.
    pub fn levitation_force_n(&self) -> f64 {
        self.support_forces_n.iter().sum()
    }
}

/// Everything the outputs report of the UAV at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct UavObservation {
    pub t_s: f64,
    pub state: BodyState,
    pub velocity_t_m_s: Vector3<f64>,
    pub euler: EulerAngles,
    pub aero: AeroLoads,
    pub wind_t_m_s: Vector3<f64>,
    /// Normal load factor: minus the body-z aerodynamic specific force over g.
    pub load_factor: f64,
    /// Flight-path angle (climb positive).
    pub gamma_rad: f64,
    /// The surfaces, throttle and thrust of a UAV with flight control or a propeller (boxed:
    /// the rows of the many UAVs without stay as small as they were).
    pub controls: Option<Box<ControlRow>>,
}

/// A controlled or powered UAV's actuators and thrust at one row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlRow {
    pub channels: crate::models::actuators::Channels,
    pub thrust_n: f64,
}

/// The UAV's outputs at one row.
#[derive(Debug, Clone, PartialEq)]
pub struct UavRow {
    pub obs: UavObservation,
    pub attached: bool,
    pub mount_normal_force_n: f64,
    /// Longitudinal acceleration of the UAV's CoM (track x).
    pub ax_m_s2: f64,
    /// A landing's UAV against the mount point (boxed: the takeoffs' rows stay as small).
    pub relative: Option<Box<MountRelative>>,
}

/// A landing's UAV against the cart's mount point, track frame (z down).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MountRelative {
    /// UAV CoM minus mount point.
    pub offset_t_m: Vector3<f64>,
    /// UAV CoM velocity minus the mount point's.
    pub velocity_t_m_s: Vector3<f64>,
    /// The pads' friction on the UAV (N; zero off the pads and after the capture).
    pub pad_friction_n: f64,
    /// The mount's whole force on the UAV (track frame, N): the pads' before the capture,
    /// the cradle's, the pusher's and any side load after it.
    pub force_t_n: Vector3<f64>,
}

/// Row vectors a run records into: a batch hands each run those of the run before (see
/// [`RunResult::into_row_buffers`](super::RunResult::into_row_buffers)), so that its runs
/// reuse memory already paged in (a fresh 0.5 MB of rows costs a run of a calm takeoff about
/// 130 page faults, about a sixth of its wall time on one thread).
#[derive(Debug, Default)]
pub struct RowBuffers {
    pub(crate) cart: Vec<Observation>,
    pub(crate) uav: Vec<UavRow>,
}

thread_local! {
    /// The row vectors handed back on this thread ([`RowBuffers::give_back`]).
    static POOL: std::cell::Cell<RowBuffers> = std::cell::Cell::new(RowBuffers::default());
}

impl RowBuffers {
    /// The vectors `cart` and `uav`, emptied (their capacity kept).
    pub fn new(mut cart: Vec<Observation>, mut uav: Vec<UavRow>) -> Self {
        cart.clear();
        uav.clear();
        Self { cart, uav }
    }

    /// The vectors last handed back on this thread (empty ones if none): a batch's runs, or
    /// a Python session's, each record into the memory of the run before.
    pub fn take_pooled() -> Self {
        POOL.try_with(std::cell::Cell::take).unwrap_or_default()
    }

    /// Hands the vectors to this thread's next [`take_pooled`](Self::take_pooled) (dropped
    /// instead while the thread exits).
    pub fn give_back(self) {
        let _ = POOL.try_with(|pool| pool.set(self));
    }
}
