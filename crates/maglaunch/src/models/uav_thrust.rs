//! The UAV's propulsion: a constant thrust along the body x axis through the CoM,
//! `F_B = (T, 0, 0)`, no moment.
//!
//! Units: N. The paper's takeoffs are unpowered (`T = 0`), so this model only serves free
//! flights and powered-takeoff studies.
//!
//! WARNING: no dependence on airspeed, throttle or propeller slipstream; a fixed-pitch
//! propeller's thrust falls with airspeed.

use super::{ForceContext, ForceModel, LoadSum};
use crate::wrench::Wrench;
use nalgebra::Vector3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UavThrust {
    pub thrust_n: f64,
}

impl ForceModel for UavThrust {
    const NAME: &'static str = "UAV thrust";

    #[inline]
    fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum) {
        sum.body += self.wrench(ctx);
    }

    fn wrench(&self, _ctx: &ForceContext) -> Wrench {
        Wrench { force_n: Vector3::new(self.thrust_n, 0.0, 0.0), moment_n_m: Vector3::zeros() }
    }
}
