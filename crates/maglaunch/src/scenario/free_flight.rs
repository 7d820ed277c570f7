//! Free-flight scenarios: the UAV alone in the air, no cart. A file with a `[free_flight]`
//! table (the initial state) is one; its `[uav]`, `[wind]`, `[simulation]` and `[solver]`
//! tables are those of a takeoff (the mount and separation settings are not used).

use super::config::{SimulationConfig, SolverConfig, UavConfig, WindConfig};
use super::validate::{check_free_flight, ValidationError};
use super::ScenarioError;
use crate::body::{BodyState, BODY_STATE_LEN};
use crate::frames::EulerAngles;
use crate::launch::free_flight::{FreeFlight, FreeFlightRun};
use crate::launch::SolverSettings;
use maglaunch_ode::{OdeError, Options};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Where and how the UAV starts: track frame (h up), Euler angles in degrees, body rates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreeFlightStart {
    #[serde(default)]
    pub x_m: f64,
    #[serde(default)]
    pub y_m: f64,
    pub height_m: f64,
    /// `[x, y, up]`, track frame.
    pub velocity_m_s: [f64; 3],
    #[serde(default)]
    pub roll_deg: f64,
    #[serde(default)]
    pub pitch_deg: f64,
    #[serde(default)]
    pub yaw_deg: f64,
    #[serde(default)]
    pub rates_deg_s: [f64; 3],
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreeFlightConfig {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub free_flight: FreeFlightStart,
    #[serde(default)]
    pub uav: UavConfig,
    #[serde(default)]
    pub wind: WindConfig,
    pub simulation: SimulationConfig,
    #[serde(default)]
    pub solver: SolverConfig,
}

/// A built free-flight run.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeFlightSimulation {
    pub name: String,
    pub system: FreeFlight,
    pub initial_state: [f64; BODY_STATE_LEN],
    pub t_end_s: f64,
    pub output_rate_hz: f64,
    pub solver: SolverSettings,
}

impl FreeFlightConfig {
    pub fn validate(&self) -> Result<(), ValidationError> {
        check_free_flight(self)
    }

    pub fn build(&self) -> Result<FreeFlightSimulation, ScenarioError> {
        self.validate()
            .map_err(|problems| ScenarioError::Invalid { origin: format!("`{}`", self.name), problems })?;
        let s = &self.free_flight;
        let attitude = EulerAngles {
            roll_rad: s.roll_deg.to_radians(),
            pitch_rad: s.pitch_deg.to_radians(),
            yaw_rad: s.yaw_deg.to_radians(),
        }
        .to_quaternion();
        let [vx, vy, vh] = s.velocity_m_s;
        let state = BodyState {
            position_t_m: Vector3::new(s.x_m, s.y_m, -s.height_m),
            attitude,
            velocity_b_m_s: attitude.inverse() * Vector3::new(vx, vy, -vh),
            omega_b_rad_s: Vector3::from(s.rates_deg_s.map(f64::to_radians)),
        };
        let mut y0 = [0.0; BODY_STATE_LEN];
        state.write(&mut y0);
        let sim = &self.simulation;
        let wind = super::build::wind_field(&self.wind, sim.t_end_s);
        Ok(FreeFlightSimulation {
            name: self.name.clone(),
            system: FreeFlight::new(
                super::build::uav(&self.uav),
                wind,
                sim.gravity_m_s2,
                sim.site_altitude_m,
            ),
            initial_state: y0,
            t_end_s: sim.t_end_s,
            output_rate_hz: sim.output_rate_hz,
            solver: super::build::solver_settings(&self.solver),
        })
    }
}

impl FreeFlightSimulation {
    pub fn run(&self) -> Result<FreeFlightRun, OdeError> {
        let s = &self.solver;
        let opts = Options::new(s.method, s.rtol, s.atol).max_step(s.max_step_s);
        self.system.run(self.initial_state, self.t_end_s, opts, self.output_rate_hz)
    }
}
