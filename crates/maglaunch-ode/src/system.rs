//! What a problem gives the integrator: a right-hand side and, optionally, event functions.

/// Which sign changes of an event function count as an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// From negative to non-negative.
    Rising,
    /// From positive to non-positive.
    Falling,
    /// Either way.
    Either,
}

impl Direction {
    /// Whether going from `before` to `after` is a crossing in this direction.
    pub fn crossed(self, before: f64, after: f64) -> bool {
        let rising = before < 0.0 && after >= 0.0;
        let falling = before > 0.0 && after <= 0.0;
        match self {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Either => rising || falling,
        }
    }

    /// A value of the sign an event function has just after a crossing, used to re-arm the
    /// detector after an event so that the same root is not found twice.
    pub(crate) fn value_after(self, before: f64) -> f64 {
        match self {
            Direction::Rising => f64::MIN_POSITIVE,
            Direction::Falling => -f64::MIN_POSITIVE,
            Direction::Either if before < 0.0 => f64::MIN_POSITIVE,
            Direction::Either => -f64::MIN_POSITIVE,
        }
    }
}

/// One scalar event function `g(t, y)`: an event is a zero crossing in `direction`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EventSpec {
    pub direction: Direction,
    /// A terminal event ends the integration at the root (the caller may restart from there).
    pub terminal: bool,
}

/// An ODE system `dy/dt = f(t, y)` with a state of fixed size `N` (kept on the stack).
pub trait OdeSystem<const N: usize> {
    /// Writes `f(t, y)` into `dydt`.
    fn rhs(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]);

    /// The event functions this system defines; empty by default.
    fn events(&self) -> &[EventSpec] {
        &[]
    }

    /// Writes `g_i(t, y)` for every event `i` into `out` (`out.len() == events().len()`).
    fn event_values(&self, _t: f64, _y: &[f64; N], _out: &mut [f64]) {}

    /// As [`event_values`](Self::event_values), with `dydt = f(t, y)` already known: the
    /// integrator calls this at step ends, where it holds the derivative, so that events that
    /// depend on accelerations (an interface force) need no second RHS evaluation.
    fn event_values_with_derivative(&self, t: f64, y: &[f64; N], _dydt: &[f64; N], out: &mut [f64]) {
        self.event_values(t, y, out);
    }
}
