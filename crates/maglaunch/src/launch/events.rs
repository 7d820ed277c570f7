//! The events a launch run watches for, and how they are recorded.
//!
//! Per support: `rail_contact` (`gap - clearance`, falling) is a failure, terminal unless the
//! scenario asks for the penalty contact model; `lift_off` (`lift-off gap - gap`, falling: the
//! support has risen out of the levitation force's range and left the rails) is a terminal
//! failure; with the field model, `derail` (the support
//! passes the lateral limit `u_b(g)` where the Meissner force stops centring it: the distance
//! to the nearer limit, falling) is a terminal failure, and `field_range` (the distance to the
//! edge of the support table, falling) stops the run with an error: the model has no field
//! there. `thrust_change` marks the motor profile's switch times (integrator restarts).

use crate::models::SUPPORT_COUNT;
use crate::vehicle::cart::SUPPORT_NAMES;
use maglaunch_ode::{Direction, EventSpec};
use serde::Serialize;

/// What an event function of the cart's system stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// Support `support` reached the rail clearance.
    RailContact { support: usize },
    /// Support `support` rose past the lift-off gap: it has left the rails.
    LiftOff { support: usize },
    /// Support `support` passed its lateral limit.
    Derail { support: usize },
    /// Support `support` left the field model's table.
    FieldRange { support: usize },
}

impl EventKind {
    pub fn name(self) -> &'static str {
        match self {
            EventKind::RailContact { .. } => "rail_contact",
            EventKind::LiftOff { .. } => "lift_off",
            EventKind::Derail { .. } => "derail",
            EventKind::FieldRange { .. } => "field_range",
        }
    }

    pub fn support(self) -> usize {
        match self {
            EventKind::RailContact { support }
            | EventKind::LiftOff { support }
            | EventKind::Derail { support }
            | EventKind::FieldRange { support } => support,
        }
    }

    pub fn detail(self) -> Option<String> {
        Some(format!("support {}", SUPPORT_NAMES[self.support()]))
    }

    /// Whether this event, when it stops the run, is a failure of the launch (exit code 1);
    /// `field_range` is a limit of the model instead (an error).
    pub fn is_failure(self) -> bool {
        matches!(self, EventKind::RailContact { .. } | EventKind::LiftOff { .. } | EventKind::Derail { .. })
    }
}

/// One event as `summary.json` lists it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventRecord {
    pub name: String,
    pub t_s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub detail: Option<String>,
}

impl EventRecord {
    pub fn new(name: &str, t_s: f64, detail: Option<String>) -> Self {
        Self { name: name.to_owned(), t_s, detail }
    }
}

/// The event set, four of each in this order: rail contact and lift-off always, derail and
/// field range with the field model.
pub(crate) fn cart_events(contact_terminal: bool, field_model: bool) -> (Vec<EventSpec>, Vec<EventKind>) {
    let falling = |terminal| EventSpec { direction: Direction::Falling, terminal };
    let per_support = |kind: fn(usize) -> EventKind| (0..SUPPORT_COUNT).map(kind).collect::<Vec<_>>();
    let mut specs = vec![falling(contact_terminal); SUPPORT_COUNT];
    let mut kinds = per_support(|support| EventKind::RailContact { support });
    specs.extend(vec![falling(true); SUPPORT_COUNT]);
    kinds.extend(per_support(|support| EventKind::LiftOff { support }));
    if field_model {
        specs.extend(vec![falling(true); 2 * SUPPORT_COUNT]);
        kinds.extend(per_support(|support| EventKind::Derail { support }));
        kinds.extend(per_support(|support| EventKind::FieldRange { support }));
    }
    (specs, kinds)
}
