//! Free flight of the UAV alone: 6-DOF with aerodynamics in the wind, gravity and optional
//! thrust, from a given position, velocity, attitude and rates (no cart).
//!
//! State: the 13-number rigid-body state of `body` with the reference point at the CoM.
//! Air-relative velocity `V_a = v - R^T w(t)` (body axes), density from the standard
//! atmosphere at the site altitude plus the height above the track. Events:
//! `ground_contact` (the CoM reaches the ground plane z = 0 of the track frame, terminal) and
//! `stall` (the angle of attack rises through the critical angle; non-terminal).

use crate::body::{state_derivative, BodyState, BODY_STATE_LEN};
use crate::frames::EulerAngles;
use crate::models::atmosphere::isa_density_kg_m3;
use crate::models::uav_aero::AeroLoads;
use crate::models::wind::WindField;
use crate::vehicle::uav::Uav;
use crate::wrench::Wrench;
use maglaunch_ode::{Direction, EventSpec, OdeError, OdeSystem, Options};
use nalgebra::Vector3;

/// The free-flying UAV in its environment.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeFlight {
    pub uav: Uav,
    pub wind: WindField,
    pub gravity_m_s2: f64,
    pub site_altitude_m: f64,
    events: [EventSpec; 2],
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
    /// Normal load factor: minus the body-z specific force over g.
    pub load_factor: f64,
    /// Flight-path angle (climb positive).
    pub gamma_rad: f64,
}

/// A free-flight run's output.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeFlightRun {
    pub samples: Vec<UavObservation>,
    /// `(name, t_s)` of every event.
    pub events: Vec<(&'static str, f64)>,
    pub stats: maglaunch_ode::Stats,
    /// Time spent integrating.
    pub integrating: std::time::Duration,
}

const EVENT_NAMES: [&str; 2] = ["ground_contact", "stall"];

impl FreeFlight {
    pub fn new(uav: Uav, wind: WindField, gravity_m_s2: f64, site_altitude_m: f64) -> Self {
        let events = [
            EventSpec { direction: Direction::Falling, terminal: true },
            EventSpec { direction: Direction::Rising, terminal: false },
        ];
        Self { uav, wind, gravity_m_s2, site_altitude_m, events }
    }

    fn aero(&self, t_s: f64, s: &BodyState) -> (AeroLoads, Vector3<f64>) {
        let wind_t = self.wind.velocity_t_m_s(t_s);
        let v_air_b = s.velocity_b_m_s - s.attitude.inverse() * wind_t;
        let rho = isa_density_kg_m3(self.site_altitude_m - s.position_t_m.z);
        (self.uav.aero.loads(&v_air_b, &s.omega_b_rad_s, rho, self.uav.controls), wind_t)
    }

    /// Total wrench about the CoM (aero, thrust, gravity) and the aerodynamic state.
    fn loads(&self, t_s: f64, s: &BodyState) -> (Wrench, AeroLoads, Vector3<f64>) {
        let (aero, wind) = self.aero(t_s, s);
        let weight_b =
            s.attitude.inverse() * Vector3::new(0.0, 0.0, self.uav.mass.mass_kg * self.gravity_m_s2);
        let thrust_b = Vector3::new(self.uav.thrust_n, 0.0, 0.0);
        let w = Wrench { force_n: aero.force_b_n + thrust_b + weight_b, moment_n_m: aero.moment_b_n_m };
        (w, aero, wind)
    }

    pub fn observe(&self, t_s: f64, y: &[f64; BODY_STATE_LEN]) -> UavObservation {
        let s = BodyState::from_slice(y);
        let (_, aero, wind) = self.loads(t_s, &s);
        let v_t = s.velocity_t_m_s();
        let specific_z = (aero.force_b_n.z) / self.uav.mass.mass_kg;
        UavObservation {
            t_s,
            state: s,
            velocity_t_m_s: v_t,
            euler: EulerAngles::from_rotation(s.attitude.to_rotation_matrix().matrix()),
            aero,
            wind_t_m_s: wind,
            load_factor: -specific_z / self.gravity_m_s2,
            gamma_rad: (-v_t.z).atan2(v_t.x.hypot(v_t.y)),
        }
    }

    /// Integrates from `y0` to `t_end_s` (or ground contact), sampling at `rate_hz`.
    pub fn run(
        &self,
        y0: [f64; BODY_STATE_LEN],
        t_end_s: f64,
        opts: Options<BODY_STATE_LEN>,
        rate_hz: f64,
    ) -> Result<FreeFlightRun, OdeError> {
        let mut stepper = super::sampler::SampledStepper::new(self, opts, y0, t_end_s, rate_hz)?;
        let mut samples = vec![self.observe(0.0, &y0)];
        let mut events = Vec::new();
        loop {
            let outcome = stepper.step()?;
            samples.extend(stepper.states().iter().map(|(t, y)| self.observe(*t, y)));
            events.extend(stepper.hits().iter().map(|h| (EVENT_NAMES[h.index], h.t_s)));
            if matches!(
                outcome,
                maglaunch_ode::StepOutcome::Finished | maglaunch_ode::StepOutcome::Terminal(_)
            ) {
                break;
            }
        }
        Ok(FreeFlightRun { samples, events, stats: stepper.stats(), integrating: stepper.integrating() })
    }
}

impl OdeSystem<BODY_STATE_LEN> for FreeFlight {
    fn rhs(&self, t_s: f64, y: &[f64; BODY_STATE_LEN], dydt: &mut [f64; BODY_STATE_LEN]) {
        let s = BodyState::from_slice(y);
        let (w, _, _) = self.loads(t_s, &s);
        let acc = self.uav.mass.accelerations(&s.velocity_b_m_s, &s.omega_b_rad_s, &w);
        state_derivative(y, &s, acc, dydt);
    }

    fn events(&self) -> &[EventSpec] {
        &self.events
    }

    fn event_values(&self, t_s: f64, y: &[f64; BODY_STATE_LEN], out: &mut [f64]) {
        let s = BodyState::from_slice(y);
        out[0] = -s.position_t_m.z;
        out[1] = self.aero(t_s, &s).0.alpha_rad - self.uav.aero.stall_alpha_rad;
    }
}
