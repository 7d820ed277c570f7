//! The events a launch run watches for, and how they are recorded.
//!
//! `rail_contact` (one event function per support: `gap - clearance`, falling) is a failure:
//! terminal unless the scenario asks for the penalty contact model. `thrust_change` marks the
//! motor profile's switch times (integrator restarts, not root finds).

use crate::models::SUPPORT_COUNT;
use crate::vehicle::cart::SUPPORT_NAMES;
use maglaunch_ode::{Direction, EventSpec};
use serde::Serialize;

/// What an event function of the cart's system stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// Support `i` reached the rail clearance.
    RailContact { support: usize },
}

impl EventKind {
    pub fn name(self) -> &'static str {
        match self {
            EventKind::RailContact { .. } => "rail_contact",
        }
    }

    pub fn detail(self) -> Option<String> {
        match self {
            EventKind::RailContact { support } => Some(format!("support {}", SUPPORT_NAMES[support])),
        }
    }

    /// Whether this event, when it stops the run, is a failure (exit code 1).
    pub fn is_failure(self) -> bool {
        matches!(self, EventKind::RailContact { .. })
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
        Self {
            name: name.to_owned(),
            t_s,
            detail,
        }
    }
}

/// One falling `gap - clearance` event per support.
pub(crate) fn rail_contact_events(terminal: bool) -> (Vec<EventSpec>, Vec<EventKind>) {
    let specs = vec![
        EventSpec {
            direction: Direction::Falling,
            terminal
        };
        SUPPORT_COUNT
    ];
    let kinds = (0..SUPPORT_COUNT)
        .map(|support| EventKind::RailContact { support })
        .collect();
    (specs, kinds)
}
