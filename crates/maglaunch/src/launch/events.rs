//! The events a run watches for: one typed enum from the integrator to the summary.
//!
//! Cart (per support): `rail_contact` (`gap - clearance`, falling) is a failure, terminal
//! unless the scenario asks for the penalty contact model; `lift_off` (`lift-off gap - gap`,
//! falling: the support has risen out of the levitation force's range and left the rails) is
//! a terminal failure; with the field model, `derail` (the support passes the lateral limit
//! `u_b(g)` where the Meissner force stops centring it: the distance to the nearer limit,
//! falling) is a terminal failure, and `field_range` (the distance to the edge of the support
//! table, falling) stops the run with an error: the model has no field there. `track_end`
//! (the cart's reference point reaches the end of the track, rising) is a terminal failure.
//! `thrust_change` marks the motor profile's switch times (integrator restarts).
//!
//! UAV: `separation` (attached phase only; its reason says which rule released the UAV)
//! hands the run over to the separated phase; with a dwell (`uav.separation.dwell_s`) the
//! lift rule's condition first arms the release (`release_armed`) and the release follows
//! if the condition still holds after the dwell; `release_disarmed` marks a condition that
//! was lost first (both hand over to the attached phase watching for the other); `ground_contact` (the CoM reaches the track
//! plane, falling) is a terminal failure; `stall` (the angle of attack rises through the
//! critical angle) is recorded only. Flight control: `autopilot_engaged` (release plus the
//! inhibit delay) and `autopilot_mode` (its detail the mode entered) are recorded only. The
//! climb-out verdict of a takeoff: `climb_out_complete` (recorded) or `climb_out_failed` (its
//! detail the reason: `stall_margin`, `load_factor`, `time_limit`, `ground_contact`), a
//! failure of the launch that does not stop the flight; a run keeps the first of them only.
//!
//! Landing (`launch::landing`): `cart_tracking` (the UAV within the start distance behind
//! the mount point, rising) hands over to the approach phase whose motor tracks the UAV;
//! `touchdown` (the UAV's CoM down at the mount point's height, falling) ends the approach;
//! one outside the mount's window is recorded as `missed_capture`, a failure. On the pads:
//! `captured` (the latch's window met, falling) hands over to the captured braking phase,
//! which records `stopped` once (the cart's speed down to [`STOPPED_SPEED_M_S`], falling)
//! and goes on, the brake holding the assembly, to the run's end. Failures on the pads: `bounce` (the UAV risen the bounce clearance above
//! them), `missed_capture` (it slid out of the mount's window, or the latch's window was not
//! met within its time), both terminal, and `hard_landing` (the pads' or the cradle's force on
//! the UAV above its limit), recorded once and failing the run without stopping it (the
//! summary's peak loads then say by how much). `pad_load_peak` and `least_gap` are rows
//! only, at the local maxima of the pads' force and the minima of each support's gap, so that
//! the peaks a report reads from the rows are the integrator's, not the output grid's.
//!
//! [`Event::meaning`] is the one place that says what an event means; the run loop and the
//! status use it for every run kind, so the same event has the same consequence whether the
//! cart runs alone, carries a UAV, or the UAV flies alone. Names appear only at the output
//! edge ([`Event::name`], [`EventRecord`]'s serialisation).

use crate::models::SUPPORT_COUNT;
use crate::vehicle::cart::SUPPORT_NAMES;
use maglaunch_ode::{Direction, EventSpec};
use serde::ser::SerializeStruct;
use serde::Serialize;

/// Which rule released the UAV.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SeparationReason {
    /// The mount's normal force fell to minus the latch force: lift carries the weight.
    Lift,
    /// The commanded airspeed was reached.
    Airspeed,
    /// The cart reached the release point (`uav.separation.track_length_m`).
    ReleasePoint,
}

impl SeparationReason {
    pub fn name(self) -> &'static str {
        match self {
            SeparationReason::Lift => "lift",
            SeparationReason::Airspeed => "airspeed",
            SeparationReason::ReleasePoint => "release_point",
        }
    }
}

/// The autopilot's modes that an event can enter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AutopilotMode {
    /// The altitude loop saturated at the climb pitch: climbing at it.
    Climb,
    /// The altitude loop out of saturation: capturing and holding the altitude.
    AltitudeHold,
    /// An approach's flare begins (its path leaves the glide path).
    Flare,
}

impl AutopilotMode {
    pub fn name(self) -> &'static str {
        match self {
            AutopilotMode::Climb => "climb",
            AutopilotMode::AltitudeHold => "altitude_hold",
            AutopilotMode::Flare => "flare",
        }
    }
}

/// Why a climb-out failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClimbOutFailure {
    /// The airspeed fell below the least multiple of the stall speed.
    StallMargin,
    /// The load factor rose above its limit.
    LoadFactor,
    /// The safe height was not reached within the time limit.
    TimeLimit,
    /// The UAV reached the ground first.
    GroundContact,
}

impl ClimbOutFailure {
    pub fn name(self) -> &'static str {
        match self {
            ClimbOutFailure::StallMargin => "stall_margin",
            ClimbOutFailure::LoadFactor => "load_factor",
            ClimbOutFailure::TimeLimit => "time_limit",
            ClimbOutFailure::GroundContact => "ground_contact",
        }
    }
}

/// Something that happened during a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Event {
    /// Support `support` reached the rail clearance.
    RailContact { support: usize },
    /// Support `support` rose past the lift-off gap: it has left the rails.
    LiftOff { support: usize },
    /// Support `support` passed its lateral limit.
    Derail { support: usize },
    /// Support `support` left the field model's table.
    FieldRange { support: usize },
    /// The cart reached the end of the track.
    TrackEnd,
    /// The motor's thrust jumped (a profile switch time).
    ThrustChange,
    /// The UAV left the cart.
    Separation { reason: SeparationReason },
    /// The lift rule's condition began to hold: the release follows after the dwell.
    ReleaseArmed,
    /// The lift rule's condition stopped holding before the dwell was over.
    ReleaseDisarmed,
    /// The UAV's CoM reached the ground plane.
    GroundContact,
    /// The UAV's angle of attack rose through the stall angle.
    Stall,
    /// The autopilot took over (release plus its inhibit delay).
    AutopilotEngaged,
    /// The autopilot changed mode.
    AutopilotMode { mode: AutopilotMode },
    /// The UAV reached the safe height within the climb-out rule.
    ClimbOutComplete,
    /// The climb-out rule was broken first.
    ClimbOutFailed { reason: ClimbOutFailure },
    /// A landing's cart began to track the UAV.
    CartTracking,
    /// A landing's UAV came down to the mount point's height, within the mount's window.
    Touchdown,
    /// A landing's UAV came down to the mount's height outside its window: it missed the cart.
    MissedCapture,
    /// The latch closed on the UAV: cart and UAV are one assembly.
    Captured,
    /// The captured assembly stands still.
    Stopped,
    /// The UAV rose off the pads after the touchdown.
    Bounce,
    /// The pads or the cradle pressed the UAV harder than its limit.
    HardLanding,
    /// A local maximum of the pads' force (a row only).
    PadLoadPeak,
    /// A local minimum of support `support`'s gap (a row only).
    LeastGap { support: usize },
}

/// The cart's speed (m/s) at which a captured assembly counts as stopped (1 cm/s: the
/// brake's force has fallen to a fiftieth of its full size or less).
pub const STOPPED_SPEED_M_S: f64 = 0.01;

/// What an event means for the run, when it stops a phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Meaning {
    /// A failure of the launch: the run's status is failed (exit code 1).
    Failure,
    /// The model has no answer there: the run stops with an error (exit code 2).
    ModelLimit,
    /// The run goes on in its next phase.
    Handover,
    /// Recorded only.
    Info,
    /// A row at an extremum a report reads; not recorded as an event.
    Extremum,
}

impl Event {
    pub fn name(self) -> &'static str {
        match self {
            Event::RailContact { .. } => "rail_contact",
            Event::LiftOff { .. } => "lift_off",
            Event::Derail { .. } => "derail",
            Event::FieldRange { .. } => "field_range",
            Event::TrackEnd => "track_end",
            Event::ThrustChange => "thrust_change",
            Event::Separation { .. } => "separation",
            Event::ReleaseArmed => "release_armed",
            Event::ReleaseDisarmed => "release_disarmed",
            Event::GroundContact => "ground_contact",
            Event::Stall => "stall",
            Event::AutopilotEngaged => "autopilot_engaged",
            Event::AutopilotMode { .. } => "autopilot_mode",
            Event::ClimbOutComplete => "climb_out_complete",
            Event::ClimbOutFailed { .. } => "climb_out_failed",
            Event::CartTracking => "cart_tracking",
            Event::Touchdown => "touchdown",
            Event::MissedCapture => "missed_capture",
            Event::Captured => "captured",
            Event::Stopped => "stopped",
            Event::Bounce => "bounce",
            Event::HardLanding => "hard_landing",
            Event::PadLoadPeak => "pad_load_peak",
            Event::LeastGap { .. } => "least_gap",
        }
    }

    /// The kind a batch counts a failure under: the name, with a climb-out's reason
    /// (`climb_out_failed/stall_margin`).
    pub fn failure_kind(self) -> &'static str {
        match self {
            Event::ClimbOutFailed { reason } => match reason {
                ClimbOutFailure::StallMargin => "climb_out_failed/stall_margin",
                ClimbOutFailure::LoadFactor => "climb_out_failed/load_factor",
                ClimbOutFailure::TimeLimit => "climb_out_failed/time_limit",
                ClimbOutFailure::GroundContact => "climb_out_failed/ground_contact",
            },
            _ => self.name(),
        }
    }

    /// The support an event belongs to, if any.
    pub fn support(self) -> Option<usize> {
        match self {
            Event::RailContact { support }
            | Event::LiftOff { support }
            | Event::Derail { support }
            | Event::FieldRange { support }
            | Event::LeastGap { support } => Some(support),
            _ => None,
        }
    }

    /// Detail for the summary: the support, or the separation's reason.
    pub fn detail(self) -> Option<String> {
        match self {
            Event::Separation { reason } => Some(reason.name().to_owned()),
            Event::AutopilotMode { mode } => Some(mode.name().to_owned()),
            Event::ClimbOutFailed { reason } => Some(reason.name().to_owned()),
            _ => self.support().map(|s| format!("support {}", SUPPORT_NAMES[s])),
        }
    }

    pub fn meaning(self) -> Meaning {
        match self {
            Event::RailContact { .. }
            | Event::LiftOff { .. }
            | Event::Derail { .. }
            | Event::TrackEnd
            | Event::GroundContact
            | Event::ClimbOutFailed { .. }
            | Event::MissedCapture
            | Event::Bounce
            | Event::HardLanding => Meaning::Failure,
            Event::FieldRange { .. } => Meaning::ModelLimit,
            Event::Separation { .. }
            | Event::ReleaseArmed
            | Event::ReleaseDisarmed
            | Event::CartTracking
            | Event::Touchdown
            | Event::Captured => Meaning::Handover,
            Event::ThrustChange
            | Event::Stall
            | Event::AutopilotEngaged
            | Event::AutopilotMode { .. }
            | Event::ClimbOutComplete
            | Event::Stopped => Meaning::Info,
            Event::PadLoadPeak | Event::LeastGap { .. } => Meaning::Extremum,
        }
    }

    /// A failure that fails the run when it is recorded, though it stops no phase (a
    /// climb-out's verdict, a hard landing).
    pub fn fails_when_recorded(self) -> bool {
        matches!(self, Event::ClimbOutFailed { .. } | Event::HardLanding)
    }

    /// One event of each kind (support 0, the lift rule): every name the summary can hold.
    pub const KINDS: [Event; 24] = [
        Event::RailContact { support: 0 },
        Event::LiftOff { support: 0 },
        Event::Derail { support: 0 },
        Event::FieldRange { support: 0 },
        Event::TrackEnd,
        Event::ThrustChange,
        Event::Separation { reason: SeparationReason::Lift },
        Event::ReleaseArmed,
        Event::ReleaseDisarmed,
        Event::GroundContact,
        Event::Stall,
        Event::AutopilotEngaged,
        Event::AutopilotMode { mode: AutopilotMode::Climb },
        Event::ClimbOutComplete,
        Event::ClimbOutFailed { reason: ClimbOutFailure::TimeLimit },
        Event::CartTracking,
        Event::Touchdown,
        Event::MissedCapture,
        Event::Captured,
        Event::Stopped,
        Event::Bounce,
        Event::HardLanding,
        Event::PadLoadPeak,
        Event::LeastGap { support: 0 },
    ];

    /// What the event named `name` (as `summary.json` writes it) means; `None` for a name no
    /// event has.
    pub fn meaning_of_name(name: &str) -> Option<Meaning> {
        Self::KINDS.iter().find(|e| e.name() == name).map(|e| e.meaning())
    }

    /// Whether the event belongs to the cart (it ends the cart's phase after separation).
    pub fn is_cart_event(self) -> bool {
        !matches!(
            self,
            Event::Separation { .. }
                | Event::ReleaseArmed
                | Event::ReleaseDisarmed
                | Event::GroundContact
                | Event::Stall
                | Event::AutopilotEngaged
                | Event::AutopilotMode { .. }
                | Event::ClimbOutComplete
                | Event::ClimbOutFailed { .. }
                | Event::CartTracking
                | Event::Touchdown
                | Event::MissedCapture
                | Event::Captured
                | Event::Bounce
                | Event::HardLanding
                | Event::PadLoadPeak
        )
    }
}

/// One event of a run, at its time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventRecord {
    pub event: Event,
    pub t_s: f64,
}

impl EventRecord {
    pub fn name(&self) -> &'static str {
        self.event.name()
    }
}

impl Serialize for EventRecord {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let detail = self.event.detail();
        let mut st = s.serialize_struct("EventRecord", 2 + usize::from(detail.is_some()))?;
        st.serialize_field("name", self.event.name())?;
        st.serialize_field("t_s", &self.t_s)?;
        if let Some(d) = detail {
            st.serialize_field("detail", &d)?;
        }
        st.end()
    }
}

/// The cart's event set, four of each in this order: rail contact and lift-off always, derail
/// and field range with the field model; then the track end.
pub(crate) fn cart_events(contact_terminal: bool, field_model: bool) -> (Vec<EventSpec>, Vec<Event>) {
    let falling = |terminal| EventSpec { direction: Direction::Falling, terminal };
    let per_support = |kind: fn(usize) -> Event| (0..SUPPORT_COUNT).map(kind).collect::<Vec<_>>();
    let mut specs = vec![falling(contact_terminal); SUPPORT_COUNT];
    let mut kinds = per_support(|support| Event::RailContact { support });
    specs.extend(vec![falling(true); SUPPORT_COUNT]);
    kinds.extend(per_support(|support| Event::LiftOff { support }));
    if field_model {
        specs.extend(vec![falling(true); 2 * SUPPORT_COUNT]);
        kinds.extend(per_support(|support| Event::Derail { support }));
        kinds.extend(per_support(|support| Event::FieldRange { support }));
    }
    specs.push(EventSpec { direction: Direction::Rising, terminal: true });
    kinds.push(Event::TrackEnd);
    (specs, kinds)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regress_event_records_serialise_with_name_and_detail() {
        let r = EventRecord { event: Event::Derail { support: 2 }, t_s: 1.5 };
        let json = serde_json::to_string(&r).unwrap();
        assert_eq!(json, r#"{"name":"derail","t_s":1.5,"detail":"support rl"}"#);
        let s = EventRecord { event: Event::Separation { reason: SeparationReason::Lift }, t_s: 2.0 };
        assert_eq!(serde_json::to_string(&s).unwrap(), r#"{"name":"separation","t_s":2.0,"detail":"lift"}"#);
        let t = EventRecord { event: Event::ThrustChange, t_s: 1.0 };
        assert_eq!(serde_json::to_string(&t).unwrap(), r#"{"name":"thrust_change","t_s":1.0}"#);
    }

    #[test]
    fn regress_failures_are_the_same_events_for_every_body() {
        for e in [Event::RailContact { support: 0 }, Event::LiftOff { support: 1 }, Event::TrackEnd] {
            assert_eq!(e.meaning(), Meaning::Failure, "{e:?}");
            assert!(e.is_cart_event());
        }
        assert_eq!(Event::GroundContact.meaning(), Meaning::Failure);
        assert!(!Event::GroundContact.is_cart_event());
        assert_eq!(Event::FieldRange { support: 3 }.meaning(), Meaning::ModelLimit);
        assert_eq!(Event::Stall.meaning(), Meaning::Info);
    }
}
