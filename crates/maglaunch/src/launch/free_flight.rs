//! The UAV alone: 6-DOF with aerodynamics in the wind, gravity and optional thrust, from a
//! given position, velocity, attitude and rates (a free flight), or flying on after its
//! cart's phase of a takeoff ended. The [`PhaseKind::UavAlone`] phase.
//!
//! State: the 13-number rigid-body state of `body` with the reference point at the CoM.
//! Forces through the force-model context, in this order: gravity, aerodynamics
//! (`V_a = v - R^T w(t)`, body axes, density of the standard atmosphere at the site altitude
//! plus the height above the track), thrust. Events: `ground_contact` (the CoM reaches the
//! ground plane z = 0 of the track frame, terminal failure) and `stall` (the angle of attack
//! rises through the critical angle; recorded only).

use super::events::Event;
use super::phase::{Phase, PhaseKind, Recorder};
use super::rows::{UavObservation, UavRow};
use crate::body::{state_derivative, BodyState, BODY_STATE_LEN};
use crate::frames::EulerAngles;
use crate::models::gravity::Gravity;
use crate::models::uav_aero::{AeroLoads, UavAerodynamics};
use crate::models::uav_thrust::UavThrust;
use crate::models::wind::WindField;
use crate::models::{ForceContext, ForceModel};
use crate::numerics;
use crate::vehicle::uav::Uav;
use crate::wrench::Wrench;
use maglaunch_ode::{Direction, EventSpec, OdeSystem};

/// The free-flying UAV in its environment.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeFlight {
    pub uav: Uav,
    pub wind: WindField,
    pub gravity: Gravity,
    pub aero: UavAerodynamics,
    pub thrust: UavThrust,
    events: [EventSpec; 2],
}

const EVENTS: [Event; 2] = [Event::GroundContact, Event::Stall];

impl FreeFlight {
    /// The UAV's 1 g stall speed at the site: `sqrt(2 m g / (rho S CL_max))`, with the
    /// density of the standard atmosphere at the site altitude and `CL_max` at its elevator.
    pub fn stall_speed_m_s(&self) -> f64 {
        let a = &self.aero.coefficients;
        let rho = crate::models::atmosphere::isa_density_kg_m3(self.aero.site_altitude_m);
        let weight_n = self.uav.mass.mass_kg * self.gravity.g_m_s2;
        (2.0 * weight_n / (rho * a.wing_area_m2 * a.max_lift_coefficient(self.aero.controls.elevator_rad)))
            .sqrt()
    }

    pub fn new(uav: Uav, wind: WindField, gravity_m_s2: f64, site_altitude_m: f64) -> Self {
        let events = [
            EventSpec { direction: Direction::Falling, terminal: true },
            EventSpec { direction: Direction::Rising, terminal: false },
        ];
        let aero = UavAerodynamics { coefficients: uav.aero, controls: uav.controls, site_altitude_m };
        let thrust = UavThrust { thrust_n: uav.thrust_n };
        Self { uav, wind, gravity: Gravity { g_m_s2: gravity_m_s2 }, aero, thrust, events }
    }

    /// The context at `(t, y)`: one per RHS call, wind included.
    fn context(&self, t_s: f64, y: &[f64; BODY_STATE_LEN]) -> ForceContext {
        let s = BodyState::from_slice(y);
        ForceContext::free_body(t_s, s, &self.uav.mass, self.wind.velocity_t_m_s(t_s))
    }

    /// The total wrench about the CoM, in the documented order, and the aerodynamic state
    /// it was made with.
    fn wrench_sum(&self, ctx: &ForceContext) -> (Wrench, AeroLoads) {
        let aero = self.aero.loads(ctx);
        (self.gravity.wrench(ctx) + aero.wrench() + self.thrust.wrench(ctx), aero)
    }

    pub fn observe(&self, t_s: f64, y: &[f64; BODY_STATE_LEN]) -> UavObservation {
        let ctx = self.context(t_s, y);
        self.observe_in(&ctx, self.aero.loads(&ctx))
    }

    /// The observation at `(t, y)` with the aerodynamic state `aero` known (a mounted UAV's,
    /// evaluated in the assembly's motion).
    pub(crate) fn observe_with_aero(
        &self,
        t_s: f64,
        y: &[f64; BODY_STATE_LEN],
        aero: AeroLoads,
    ) -> UavObservation {
        self.observe_in(&self.context(t_s, y), aero)
    }

    /// The observation in the context `ctx` with the aerodynamic state `aero` there.
    fn observe_in(&self, ctx: &ForceContext, aero: AeroLoads) -> UavObservation {
        let (t_s, s) = (ctx.t_s, ctx.state);
        let v_t = ctx.velocity_t_m_s;
        UavObservation {
            t_s,
            state: s,
            velocity_t_m_s: v_t,
            euler: EulerAngles::from_rotation(&ctx.rot_b_to_t),
            aero,
            wind_t_m_s: ctx.wind_t_m_s,
            load_factor: -aero.force_b_n.z / self.uav.mass.mass_kg / self.gravity.g_m_s2,
            gamma_rad: (-v_t.z).atan2(numerics::hypot(v_t.x, v_t.y)),
        }
    }

    /// The output row of the free UAV: its observation and its longitudinal acceleration
    /// (one context, one aerodynamic evaluation).
    pub fn row(&self, t_s: f64, y: &[f64; BODY_STATE_LEN]) -> UavRow {
        let ctx = self.context(t_s, y);
        let (w, aero) = self.wrench_sum(&ctx);
        let s = &ctx.state;
        let (v_dot, _) = self.uav.mass.accelerations(&s.velocity_b_m_s, &s.omega_b_rad_s, &w);
        let a_b = v_dot + s.omega_b_rad_s.cross(&s.velocity_b_m_s);
        UavRow {
            obs: self.observe_in(&ctx, aero),
            attached: false,
            mount_normal_force_n: 0.0,
            ax_m_s2: (ctx.rot_b_to_t * a_b).x,
        }
    }
}

impl OdeSystem<BODY_STATE_LEN> for FreeFlight {
    fn rhs(&self, t_s: f64, y: &[f64; BODY_STATE_LEN], dydt: &mut [f64; BODY_STATE_LEN]) {
        let ctx = self.context(t_s, y);
        let (w, _) = self.wrench_sum(&ctx);
        let s = &ctx.state;
        let acc = self.uav.mass.accelerations(&s.velocity_b_m_s, &s.omega_b_rad_s, &w);
        state_derivative(y, s, &ctx.velocity_t_m_s, acc, dydt);
    }

    fn events(&self) -> &[EventSpec] {
        &self.events
    }

    fn event_values(&self, t_s: f64, y: &[f64; BODY_STATE_LEN], out: &mut [f64]) {
        let ctx = self.context(t_s, y);
        out[0] = -ctx.state.position_t_m.z;
        out[1] = self.aero.loads(&ctx).alpha_rad - self.uav.aero.stall_alpha_rad;
    }
}

impl Phase<BODY_STATE_LEN> for FreeFlight {
    fn kind(&self) -> PhaseKind {
        PhaseKind::UavAlone
    }

    fn event(&self, index: usize) -> Event {
        EVENTS[index]
    }

    fn record(&self, t_s: f64, y: &[f64; BODY_STATE_LEN], rec: &mut Recorder<'_>) {
        rec.uav.push(self.row(t_s, y));
    }

    fn model_forces_n(&self, t_s: f64, y: &[f64; BODY_STATE_LEN]) -> Vec<(&'static str, f64)> {
        let ctx = self.context(t_s, y);
        vec![
            (Gravity::NAME, self.gravity.wrench(&ctx).force_norm_if_finite()),
            (UavAerodynamics::NAME, self.aero.loads(&ctx).wrench().force_norm_if_finite()),
            (UavThrust::NAME, self.thrust.wrench(&ctx).force_norm_if_finite()),
        ]
    }

    fn tstops_s(&self) -> Vec<f64> {
        Vec::new()
    }

    fn input_switch_times_s(&self) -> Vec<f64> {
        self.wind.switch_times_s()
    }
}
