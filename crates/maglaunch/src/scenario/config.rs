//! Scenario file types. Units are in the key names; angles are the only quantities given in
//! degrees (converted to radians when the simulation is built). Every table denies unknown
//! keys, so a typo is an error, not a silently ignored setting.
//!
//! Points on the cart are given as `{ x_m, y_m, height_m }` from the cart's reference point
//! (the geometric centre at support-bottom level): x forward, y right, height up.

pub use crate::frames::PointConfig;
pub use crate::models::aero::AeroConfig;
pub use crate::models::cart_models::{HeldSections, ModelSections};
pub use crate::models::motor::{MotorConfig, ThrustSegmentConfig};
pub use crate::models::stabiliser::{StabiliserConfig, StabiliserLaw};
pub use crate::models::stator::StatorConfig;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioConfig {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub cart: CartConfig,
    /// A file whose `[levitation]` table is merged under this one's (a fitted support model).
    #[serde(default)]
    pub levitation_file: Option<String>,
    pub levitation: LevitationConfig,
    #[serde(default)]
    pub motor: MotorConfig,
    #[serde(default)]
    pub aero: AeroConfig,
    #[serde(default)]
    pub stator: StatorConfig,
    /// Active lateral stabilisation by the linear motor (absent: none, as in the paper).
    #[serde(default)]
    pub stabiliser: Option<StabiliserConfig>,
    #[serde(default)]
    pub track: TrackConfig,
    #[serde(default)]
    pub initial: InitialConfig,
    pub simulation: SimulationConfig,
    #[serde(default)]
    pub solver: SolverConfig,
    /// A UAV on the cart: the run is a takeoff (or, with `[landing]`, a landing).
    #[serde(default)]
    pub uav: Option<UavConfig>,
    /// The UAV's approach to the cart: the run is a landing (`launch::landing`).
    #[serde(default)]
    pub landing: Option<LandingConfig>,
    #[serde(default)]
    pub wind: WindConfig,
    /// The envelope search's default parameter and bracket for this scenario.
    #[serde(default)]
    pub envelope: Option<EnvelopeConfig>,
    /// Dispersions for `maglaunch mc` (ignored by a single run).
    #[serde(default)]
    pub montecarlo: Option<MonteCarloConfig>,
    /// The default grid of `maglaunch sweep` (ignored by a single run).
    #[serde(default)]
    pub sweep: Option<SweepConfig>,
    /// The sections of the models that carry their own (`[magnetic_drag]`, ...): typed apart
    /// from the rest by [`typing`](super::typing), from the model list
    /// ([`crate::models::cart_models`]).
    #[serde(skip)]
    pub model_sections: ModelSections,
}

impl ScenarioConfig {
    /// The sections the models of the list's `held(key)` entries are configured by (their
    /// types, validation and build live in the models' files).
    pub fn held_sections(&self) -> HeldSections<'_> {
        HeldSections {
            motor: &self.motor,
            aero: &self.aero,
            stator: &self.stator,
            stabiliser: &self.stabiliser,
        }
    }
}

/// `[sweep]`: grid axes `PATH=LO:HI:N`, as `--grid` takes them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepConfig {
    pub grid: Vec<String>,
}

/// `[montecarlo]`: how many runs, the seed of their streams, and what scatters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonteCarloConfig {
    pub runs: u64,
    pub seed: u64,
    #[serde(default, rename = "dispersion")]
    pub dispersions: Vec<DispersionConfig>,
}

/// `[[montecarlo.dispersion]]`: a scenario path and the distribution its value is drawn
/// from, e.g. `{ path = "uav.mass_kg", normal = { sd = 0.038 } }`. Read strictly: unknown
/// keys are refused, on the dispersion and inside its distribution, and exactly one
/// distribution must be given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "DispersionTable")]
pub struct DispersionConfig {
    pub path: String,
    #[serde(flatten)]
    pub distribution: DistributionConfig,
}

/// The distributions a dispersion may use (one key of the dispersion's table, its keys its
/// parameters' only).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DistributionConfig {
    Normal(NormalConfig),
    Uniform(UniformConfig),
    Triangular(TriangularConfig),
    Integer(IntegerConfig),
    Choice(ChoiceConfig),
}

/// Normal with standard deviation `sd` about `mean` (default: the scenario's value),
/// optionally truncated to `[lo, hi]` (by rejection).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NormalConfig {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean: Option<f64>,
    pub sd: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lo: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hi: Option<f64>,
}

/// Uniform over `[lo, hi)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UniformConfig {
    pub lo: f64,
    pub hi: f64,
}

/// Triangular over `[lo, hi]` with its peak at `mode`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TriangularConfig {
    pub lo: f64,
    pub mode: f64,
    pub hi: f64,
}

/// A whole number, uniform over `lo..=hi` (e.g. a turbulence seed per run).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegerConfig {
    pub lo: i64,
    pub hi: i64,
}

/// One of `values` (any scenario values), with equal chances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChoiceConfig {
    pub values: Vec<toml::Value>,
}

/// A dispersion's table as written: the path and one optional key per distribution, checked
/// into a [`DispersionConfig`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DispersionTable {
    path: String,
    #[serde(default)]
    normal: Option<NormalConfig>,
    #[serde(default)]
    uniform: Option<UniformConfig>,
    #[serde(default)]
    triangular: Option<TriangularConfig>,
    #[serde(default)]
    integer: Option<IntegerConfig>,
    #[serde(default)]
    choice: Option<ChoiceConfig>,
}

impl TryFrom<DispersionTable> for DispersionConfig {
    type Error = String;

    fn try_from(t: DispersionTable) -> Result<Self, String> {
        use DistributionConfig as D;
        let given: Vec<(&str, D)> = [
            t.normal.map(|c| ("normal", D::Normal(c))),
            t.uniform.map(|c| ("uniform", D::Uniform(c))),
            t.triangular.map(|c| ("triangular", D::Triangular(c))),
            t.integer.map(|c| ("integer", D::Integer(c))),
            t.choice.map(|c| ("choice", D::Choice(c))),
        ]
        .into_iter()
        .flatten()
        .collect();
        let path = t.path;
        match <[_; 1]>::try_from(given) {
            Ok([(_, distribution)]) => Ok(DispersionConfig { path, distribution }),
            Err(given) if given.is_empty() => Err(format!(
                "the dispersion of `{path}` gives no distribution: it takes exactly one of {DISTRIBUTIONS}"
            )),
            Err(given) => {
                let names: Vec<&str> = given.iter().map(|(name, _)| *name).collect();
                Err(format!(
                    "the dispersion of `{path}` gives {} distributions ({}): it takes exactly one of {DISTRIBUTIONS}",
                    names.len(),
                    names.join(", ")
                ))
            }
        }
    }
}

/// The distribution keys a dispersion may hold, as messages name them.
const DISTRIBUTIONS: &str = "normal, uniform, triangular, integer, choice";

/// Default parameter (a `--set` path) and bracket of `maglaunch envelope` for this scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvelopeConfig {
    pub param: String,
    pub lo: f64,
    pub hi: f64,
    /// The paper's value of this limit, for the printout.
    #[serde(default)]
    pub paper_limit: Option<f64>,
    /// What the paper says of it.
    #[serde(default)]
    pub paper_note: Option<String>,
}

/// Inertia tensor about the CoM, body axes. Products of inertia are the integrals
/// `Ixy = int x y dm` etc.; the tensor is `[[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], ...]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InertiaConfig {
    pub xx: f64,
    pub yy: f64,
    pub zz: f64,
    #[serde(default)]
    pub xy: f64,
    #[serde(default)]
    pub xz: f64,
    #[serde(default)]
    pub yz: f64,
}

impl InertiaConfig {
    /// The inertia tensor (products as integrals, see above).
    pub fn tensor(&self) -> nalgebra::Matrix3<f64> {
        nalgebra::Matrix3::new(
            self.xx, -self.xy, -self.xz, -self.xy, self.yy, -self.yz, -self.xz, -self.yz, self.zz,
        )
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CartConfig {
    pub mass_kg: f64,
    /// Centre of mass.
    pub com: PointConfig,
    pub inertia_kg_m2: InertiaConfig,
    pub half_wheelbase_m: f64,
    pub half_gauge_m: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LevitationModel {
    /// The closed-form vertical law of parameters.md section 2 (fast; no lateral force).
    #[default]
    ClosedForm,
    /// The support model on the track field (lateral forces, pinning, torque).
    Field,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LevitationConfig {
    #[serde(default)]
    pub model: LevitationModel,
    /// Closed form: Meissner force of one support at zero gap.
    #[serde(default)]
    pub f0_n: Option<f64>,
    /// Closed form: decay length of the Meissner force.
    #[serde(default)]
    pub decay_length_m: Option<f64>,
    /// Field-cooling height d_FC; absent for zero-field cooling.
    #[serde(default)]
    pub field_cooling_height_m: Option<f64>,
    /// Frozen-image distance minus d_FC (2.2 mm fits the paper's d_FC = 3 mm curve; 0 is an
    /// ideal hard superconductor).
    #[serde(default = "default_image_offset")]
    pub image_offset_m: f64,
    /// Heave damping ratio; give this or `damping_n_s_m`, not both.
    #[serde(default)]
    pub damping_ratio: Option<f64>,
    /// Vertical damping coefficient per support.
    #[serde(default)]
    pub damping_n_s_m: Option<f64>,
    /// Lateral damping coefficient per support (field model; the paper: undamped).
    #[serde(default)]
    pub lateral_damping_n_s_m: f64,
    /// The field model's settings (used when `model = "field"`).
    #[serde(default)]
    pub field: FieldConfig,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Magnetisation {
    Up,
    Down,
}

/// One permanent-magnet bar of a rail's cross-section (from the rail centre line, tops flush
/// with the rail surface).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BarConfig {
    pub y_min_m: f64,
    pub y_max_m: f64,
    pub height_m: f64,
    pub magnetisation: Magnetisation,
    pub remanence_t: f64,
}

/// Which part of the flux-pinning force `grad(m . B)` the field model applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LateralPinning {
    /// The vertical part only (with the full aligning torque): what reproduces the paper's
    /// 0.45 s lateral period; not conservative.
    #[default]
    Reduced,
    /// Both parts: the frozen dipole's whole potential `-m . B` (~1,200 N/m of lateral
    /// stiffness per support at 2.9 mm, a ~0.11 s lateral period); conservative.
    Full,
}

impl<'de> Deserialize<'de> for LateralPinning {
    /// `"reduced"` or `"full"`; the booleans of earlier scenario files (`false` = reduced,
    /// `true` = full) are read too.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = LateralPinning;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("\"reduced\" or \"full\"")
            }
            fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<LateralPinning, E> {
                Ok(if v { LateralPinning::Full } else { LateralPinning::Reduced })
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<LateralPinning, E> {
                match v {
                    "reduced" => Ok(LateralPinning::Reduced),
                    "full" => Ok(LateralPinning::Full),
                    other => Err(E::invalid_value(serde::de::Unexpected::Str(other), &self)),
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// The field-based support model. The rail is the effective GABRIEL rail of parameters.md
/// section 3 unless `bars` or `map_file` (a CSV grid `y_m, z_m, by_t, bz_t`, path relative to
/// the scenario file) says otherwise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FieldConfig {
    pub bars: Option<Vec<BarConfig>>,
    pub map_file: Option<String>,
    pub plane_height_m: f64,
    pub support_width_m: f64,
    pub meissner_volume_m3: f64,
    /// Frozen moment at the reference cooling height.
    pub frozen_moment_a_m2: f64,
    pub moment_reference_cooling_height_m: f64,
    /// Which part of the pinning force acts: `reduced` (vertical only, the paper's model) or
    /// `full` (the energy-conserving field-cooled bulk).
    pub lateral_pinning: LateralPinning,
    pub table_step_m: f64,
    pub table_u_max_m: f64,
    pub table_g_min_m: f64,
    pub table_g_max_m: f64,
}

impl Default for FieldConfig {
    fn default() -> Self {
        Self {
            bars: None,
            map_file: None,
            plane_height_m: 4.38e-3,
            support_width_m: 10.7e-3,
            meissner_volume_m3: 2.0e-6,
            frozen_moment_a_m2: 0.262,
            moment_reference_cooling_height_m: 3e-3,
            lateral_pinning: LateralPinning::Reduced,
            table_step_m: 0.25e-3,
            table_u_max_m: 20e-3,
            table_g_min_m: -2e-3,
            table_g_max_m: 25e-3,
        }
    }
}

fn default_image_offset() -> f64 {
    0.0022
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum OnContact {
    /// Stop the run at the contact (a failure, exit code 1).
    #[default]
    Stop,
    /// Push back with a penalty spring-damper and go on.
    Penalty,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackConfig {
    /// Rail centre lines at y = +- this (default: the cart's half-gauge, supports centred).
    pub rail_half_spacing_m: Option<f64>,
    /// Gap at which a support counts as touching the rail.
    pub contact_clearance_m: f64,
    /// Gap above which a support has left the rails (default 20 mm: the end of the measured
    /// force curve, where the levitation force is ~0.5 % of its value at contact).
    pub lift_off_gap_m: f64,
    pub on_contact: OnContact,
    pub contact_stiffness_n_m: f64,
    pub contact_damping_n_s_m: f64,
    /// Track x of the end of the track (default 100 m, an assumption: the paper gives no
    /// length; it holds a takeoff's run to separation, about 28 m, and the braking after).
    /// The cart's reference point reaching it is the `track_end` failure.
    pub length_m: f64,
    /// The rails' irregularities (`models::track_profile`); absent: straight and level.
    pub irregularity: Option<IrregularityConfig>,
}

/// `[track.irregularity]`: magnet-joint dips at a pitch and random vertical and lateral
/// profiles of a flat one-sided PSD over a band of wavelengths.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IrregularityConfig {
    /// Distance between magnet joints (0: no joints).
    pub joint_pitch_m: f64,
    /// Depth of the dip at each joint.
    pub joint_depth_m: f64,
    /// Length of the dip along the track.
    pub joint_width_m: f64,
    /// One-sided PSD of the rail top's height, m^2 per cycle/m (0: none).
    pub vertical_psd_m3: f64,
    /// One-sided PSD of the rail centre's lateral position (0: none).
    pub lateral_psd_m3: f64,
    pub wavelength_min_m: f64,
    pub wavelength_max_m: f64,
    pub seed: u64,
}

impl Default for IrregularityConfig {
    fn default() -> Self {
        Self {
            joint_pitch_m: 0.0,
            joint_depth_m: 0.0,
            joint_width_m: 0.02,
            vertical_psd_m3: 0.0,
            lateral_psd_m3: 0.0,
            wavelength_min_m: 0.1,
            wavelength_max_m: 10.0,
            seed: 1,
        }
    }
}

impl Default for TrackConfig {
    fn default() -> Self {
        Self {
            rail_half_spacing_m: None,
            contact_clearance_m: 0.0,
            lift_off_gap_m: 0.02,
            on_contact: OnContact::Stop,
            contact_stiffness_n_m: 1.0e6,
            contact_damping_n_s_m: 300.0,
            length_m: 100.0,
            irregularity: None,
        }
    }
}

/// Initial state: the reference point's position and velocity in the track frame, attitude
/// and body rates. Velocity is `[x, y, up]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialConfig {
    pub x_m: f64,
    pub lateral_offset_m: f64,
    pub height_m: f64,
    pub roll_deg: f64,
    pub pitch_deg: f64,
    pub yaw_deg: f64,
    pub velocity_m_s: [f64; 3],
    pub rates_deg_s: [f64; 3],
}

impl Default for InitialConfig {
    fn default() -> Self {
        Self {
            x_m: 0.0,
            lateral_offset_m: 0.0,
            height_m: 0.0066,
            roll_deg: 0.0,
            pitch_deg: 0.0,
            yaw_deg: 0.0,
            velocity_m_s: [0.0; 3],
            rates_deg_s: [0.0; 3],
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    pub t_end_s: f64,
    #[serde(default = "default_rate")]
    pub output_rate_hz: f64,
    #[serde(default = "default_gravity")]
    pub gravity_m_s2: f64,
    /// Altitude of the launcher above sea level (air density of the standard atmosphere).
    #[serde(default)]
    pub site_altitude_m: f64,
    /// Most output rows a run may write (`t_end_s * output_rate_hz`): a larger output is
    /// refused up front unless this is raised (to at most 1e8).
    #[serde(default = "default_max_rows")]
    pub max_rows: u64,
}

fn default_max_rows() -> u64 {
    1_000_000
}

fn default_rate() -> f64 {
    1000.0
}

fn default_gravity() -> f64 {
    crate::frames::STANDARD_GRAVITY_M_S2
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MethodConfig {
    Dopri5,
    #[default]
    Dop853,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverConfig {
    pub method: MethodConfig,
    pub rtol: f64,
    pub atol: f64,
    /// A cap on the step (none by default: the tolerances set the steps). With a cap, two roots
    /// of one event function that far apart or more are both seen; without one, every step's
    /// event functions are also checked between its ends for a graze.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_step_s: Option<f64>,
    /// Most steps one phase may take: a run that needs more stops with a numerical failure
    /// (its time and state), and a step cap that would need more is refused up front.
    pub max_steps: u64,
}

impl Default for SolverConfig {
    fn default() -> Self {
        Self { method: MethodConfig::Dop853, rtol: 1e-8, atol: 1e-10, max_step_s: None, max_steps: 1_000_000 }
    }
}

/// The UAV riding the cart (a takeoff). Defaults are the Bullit of parameters.md section 4.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UavConfig {
    pub mass_kg: f64,
    /// About the CoM, body axes (products as integrals: the Bullit's Izx is xz = -0.00021).
    pub inertia_kg_m2: InertiaConfig,
    pub aero: crate::models::uav_aero::AeroCoefficients,
    pub elevator_deg: f64,
    pub aileron_deg: f64,
    /// Constant propeller thrust along the body x axis (the paper's takeoffs: 0).
    pub thrust_n: f64,
    pub mount: MountConfig,
    pub separation: SeparationConfig,
    /// A throttled propeller instead of the constant `thrust_n`.
    pub propulsion: Option<PropulsionConfig>,
    /// The servos and throttle as actuator states (with an autopilot; defaults if left out).
    pub actuators: Option<ActuatorsConfig>,
    pub autopilot: Option<AutopilotConfig>,
    /// The rule that decides whether a takeoff succeeded (takeoffs only).
    pub climb_out: ClimbOutConfig,
}

/// `[uav.propulsion]`: a fixed-pitch propeller's static curve (`models::uav_thrust`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PropulsionConfig {
    /// Full-throttle thrust at rest.
    pub static_thrust_n: f64,
    /// Airspeed at which full-throttle thrust falls to zero.
    pub pitch_speed_m_s: f64,
    /// The throttle while mounted, and in flight without an autopilot (0-1).
    pub throttle: f64,
}

impl Default for PropulsionConfig {
    /// A 1 kg-class electric motor on an 8x6 in propeller at about 12,000 rpm [E]: static
    /// thrust 9 N (0.7 of the Bullit's weight), pitch speed 6 in x 200 rev/s = 30 m/s.
    fn default() -> Self {
        Self { static_thrust_n: 9.0, pitch_speed_m_s: 30.0, throttle: 1.0 }
    }
}

/// One control-surface servo: lag, slew rate and range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ServoConfig {
    pub time_constant_s: f64,
    pub rate_deg_s: f64,
    pub min_deg: f64,
    pub max_deg: f64,
}

impl Default for ServoConfig {
    /// A hobby servo [E]: 0.1 s per 60 deg unloaded is 600 deg/s; half of it under load; 30 ms
    /// lag; +-20 deg.
    fn default() -> Self {
        Self { time_constant_s: 0.03, rate_deg_s: 300.0, min_deg: -20.0, max_deg: 20.0 }
    }
}

/// The throttle's response (a fraction 0-1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThrottleActuatorConfig {
    pub time_constant_s: f64,
    pub rate_per_s: f64,
}

impl Default for ThrottleActuatorConfig {
    /// An ESC and motor spinning up [E]: 0.1 s lag, full range in 0.2 s.
    fn default() -> Self {
        Self { time_constant_s: 0.1, rate_per_s: 5.0 }
    }
}

/// `[uav.actuators]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ActuatorsConfig {
    pub elevator: ServoConfig,
    pub aileron: ServoConfig,
    pub rudder: ServoConfig,
    pub throttle: ThrottleActuatorConfig,
}

/// One PID loop's gains (`models::autopilot`): output units per input unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PidConfig {
    pub kp: f64,
    #[serde(default)]
    pub ki: f64,
    #[serde(default)]
    pub kd: f64,
    /// Back-calculation tracking time; default `kp / ki` (or 1 s without `kp`).
    #[serde(default)]
    pub tracking_s: Option<f64>,
}

/// Heading hold: roll command per rad of heading error, and its limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeadingConfig {
    pub heading_deg: f64,
    pub kp: f64,
    pub max_roll_deg: f64,
}

/// `[landing]`: the UAV flies its approach (`[uav.autopilot.approach]`) from `uav_start`
/// down to the cart, whose motor tracks it (`launch::landing`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LandingConfig {
    /// Where and how the UAV starts (as `[free_flight]`).
    pub uav_start: FreeFlightStart,
    /// The cart's tracking law.
    #[serde(default)]
    pub tracking: TrackingConfig,
    /// How far from the mount point (along, across the track) a touchdown still counts.
    #[serde(default = "LandingConfig::default_window_along_m")]
    pub window_along_m: f64,
    #[serde(default = "LandingConfig::default_window_across_m")]
    pub window_across_m: f64,
    /// The mount's pads the UAV touches down on.
    #[serde(default)]
    pub pads: PadsConfig,
    /// When the latch closes on the UAV.
    #[serde(default)]
    pub capture: CaptureConfig,
    /// The largest force the pads or the cradle may put on the UAV (above it: `hard_landing`).
    #[serde(default = "LandingConfig::default_max_interface_load_n")]
    pub max_interface_load_n: f64,
    /// The UAV this far above the pads after the touchdown has bounced (`bounce`).
    #[serde(default = "LandingConfig::default_bounce_clearance_m")]
    pub bounce_clearance_m: f64,
    /// The motor's braking force after the capture, until the cart stands still.
    #[serde(default = "LandingConfig::default_brake_thrust_n")]
    pub brake_thrust_n: f64,
}

impl LandingConfig {
    /// Half the Bullit's root chord: its CoM within 0.15 m of the mount point [E].
    fn default_window_along_m() -> f64 {
        0.15
    }
    /// Within the cart's rail gauge [E].
    fn default_window_across_m() -> f64 {
        0.08
    }
    /// 8 g of the 1.27 kg Bullit, below the 10 g a catapult gives a launched UAV [E].
    fn default_max_interface_load_n() -> f64 {
        100.0
    }
    /// Twice the pads' compression under the UAV's weight at the default stiffness [E].
    fn default_bounce_clearance_m() -> f64 {
        0.002
    }
    /// The paper's motor force, reversed [E].
    fn default_brake_thrust_n() -> f64 {
        50.0
    }
}

/// `[landing.pads]`: the mount's compliant pads (`models::mount_pads`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PadsConfig {
    pub stiffness_n_m: f64,
    pub damping_n_s_m: f64,
    /// Coulomb's coefficient along the cart.
    pub friction: f64,
    /// Below this sliding speed the friction falls linearly to zero.
    pub slip_speed_m_s: f64,
}

impl Default for PadsConfig {
    /// Rubber pads [E]: 20 kN/m carries the 1.27 kg Bullit at 125 rad/s (20 Hz), 0.6 mm under
    /// its weight, 2.4 mm at a 0.3 m/s touchdown (48 N, 3.9 g); 100 N s/m is a damping ratio
    /// of 0.31 with it; rubber on a composite skid, mu = 0.5.
    fn default() -> Self {
        Self { stiffness_n_m: 2.0e4, damping_n_s_m: 100.0, friction: 0.5, slip_speed_m_s: 0.01 }
    }
}

/// `[landing.capture]`: the latch's window. It closes when the UAV is in contact with the
/// pads, within the mount's window along and across, and all of these hold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CaptureConfig {
    /// The UAV's speed over the mount in the mount's plane.
    pub max_speed_m_s: f64,
    /// Its speed toward the pads (the pads have taken the sink).
    pub max_sink_m_s: f64,
    /// Its pitch and roll against the mount's.
    pub max_attitude_deg: f64,
    /// After the touchdown; a window never met by then is a missed capture.
    pub within_s: f64,
}

impl Default for CaptureConfig {
    /// [E] a latch's jaws: 0.5 m/s of slip, 0.05 m/s of sink (a sixth of the calm approach's
    /// 0.3 m/s: the pads have stopped the UAV), 5 deg, 1 s.
    fn default() -> Self {
        Self { max_speed_m_s: 0.5, max_sink_m_s: 0.05, max_attitude_deg: 5.0, within_s: 1.0 }
    }
}

/// `[landing.tracking]`: the motor's PD law on the UAV's position and speed relative to the
/// mount point (`launch::landing::CartTracking`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackingConfig {
    pub natural_frequency_rad_s: f64,
    pub damping_ratio: f64,
    /// The integral's weight against the position error (0: a PD law, which a drag offsets).
    pub integral_rate_per_s: f64,
    /// The motor's largest force either way.
    pub max_thrust_n: f64,
    /// The law starts when the UAV's CoM is this far behind the mount point.
    pub start_behind_m: f64,
}

impl Default for TrackingConfig {
    /// The closed loop's three poles at -1.5 rad/s (`(s + p)^3`: `wn = sqrt(3) p`, `zeta =
    /// sqrt(3) / 2`, `wi = p / 3`; the error settles in a few seconds, well inside the 7 s the
    /// calm approach leaves from the start to the touchdown), the paper's 50 N, started 10 m
    /// behind (`v^2 / (2 a_max)` for 18 m/s at 16 m/s^2, the catch-up at full thrust).
    fn default() -> Self {
        let pole = 1.5;
        Self {
            natural_frequency_rad_s: 3f64.sqrt() * pole,
            damping_ratio: 3f64.sqrt() / 2.0,
            integral_rate_per_s: pole / 3.0,
            max_thrust_n: 50.0,
            start_behind_m: 10.0,
        }
    }
}

/// `[uav.autopilot.approach]`: a glide path to an aim point on the track's centre line, a
/// flare, and the localiser that holds the line (`models::autopilot::Approach`). It replaces
/// the altitude hold's target and the heading hold; the airspeed loop's target is its design
/// speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ApproachConfig {
    /// Along the track, where the glide path meets the aim height.
    pub aim_x_m: f64,
    /// Height above the track (of the UAV's CoM) that the flare ends at.
    pub aim_height_m: f64,
    /// The glide path's angle below the horizontal.
    #[serde(default = "ApproachConfig::default_glide_deg")]
    pub glide_deg: f64,
    /// Height above the aim at which the flare starts (0: none).
    #[serde(default = "ApproachConfig::default_flare_height_m")]
    pub flare_height_m: f64,
    /// Sink rate at the end of the flare, at the design speed.
    #[serde(default = "ApproachConfig::default_touchdown_sink_m_s")]
    pub touchdown_sink_m_s: f64,
    /// The localiser's `k`: how sharply it turns toward the line per metre of offset.
    #[serde(default = "ApproachConfig::default_intercept_per_m")]
    pub intercept_per_m: f64,
    /// The localiser's largest heading toward the line, far from it.
    #[serde(default = "ApproachConfig::default_max_intercept_deg")]
    pub max_intercept_deg: f64,
    /// Roll per rad of course error (the ground track's direction), and its limit.
    #[serde(default = "ApproachConfig::default_course_kp")]
    pub course_kp: f64,
    #[serde(default = "ApproachConfig::default_max_roll_deg")]
    pub max_roll_deg: f64,
}

impl ApproachConfig {
    /// A small UAV's approach (Beard and McLain use a few degrees): 4 deg.
    fn default_glide_deg() -> f64 {
        4.0
    }
    fn default_flare_height_m() -> f64 {
        2.0
    }
    fn default_touchdown_sink_m_s() -> f64 {
        0.3
    }
    fn default_intercept_per_m() -> f64 {
        0.05
    }
    fn default_max_intercept_deg() -> f64 {
        30.0
    }
    fn default_course_kp() -> f64 {
        1.0
    }
    fn default_max_roll_deg() -> f64 {
        20.0
    }
}

/// `[uav.autopilot]`: the loops of `models::autopilot`, engaged after release.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AutopilotConfig {
    /// Delay after release before the loops engage.
    pub inhibit_s: f64,
    /// The pitch held in the climb (the altitude loop's upper limit).
    pub climb_pitch_deg: f64,
    /// The altitude loop's lower limit.
    pub min_pitch_deg: f64,
    /// Hold this height above the track after the climb (none: hold the climb pitch).
    pub altitude_m: Option<f64>,
    /// Hold this airspeed with the throttle (none: the propulsion's throttle).
    pub airspeed_m_s: Option<f64>,
    /// Hold a heading with the roll loop (none: wings level).
    pub heading: Option<HeadingConfig>,
    /// Fly an approach (instead of `altitude_m` and `heading`).
    pub approach: Option<ApproachConfig>,
    /// Back-calculation on every loop (false: the integrals wind up).
    pub anti_windup: bool,
    /// Elevator rad per rad of pitch error (kd: per rad/s of pitch rate).
    pub pitch: PidConfig,
    /// Aileron rad per rad of roll error (kd: per rad/s of roll rate).
    pub roll: PidConfig,
    /// Rudder rad per rad/s of yaw rate.
    pub yaw_damper_s: f64,
    /// Pitch rad per m of altitude error (kd: per m/s of climb rate).
    pub altitude: PidConfig,
    /// Throttle per m/s of airspeed error.
    pub airspeed: PidConfig,
}

impl Default for AutopilotConfig {
    fn default() -> Self {
        Self {
            inhibit_s: 0.0,
            climb_pitch_deg: 12.0,
            min_pitch_deg: -5.0,
            altitude_m: None,
            airspeed_m_s: None,
            heading: None,
            approach: None,
            anti_windup: true,
            pitch: PidConfig { kp: 0.5, ki: 0.5, kd: 0.05, tracking_s: None },
            roll: PidConfig { kp: 0.2, ki: 0.1, kd: 0.0, tracking_s: None },
            yaw_damper_s: 0.0,
            altitude: PidConfig { kp: 0.05, ki: 0.005, kd: 0.05, tracking_s: None },
            airspeed: PidConfig { kp: 0.1, ki: 0.05, kd: 0.0, tracking_s: None },
        }
    }
}

/// `[uav.climb_out]`: the launch's verdict (`launch::free_flight::ClimbOut`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ClimbOutConfig {
    /// Height of the UAV's CoM above the track that counts as safe.
    pub safe_height_m: f64,
    /// Time from release to reach it.
    pub within_s: f64,
    /// Least airspeed over the 1 g stall speed on the way.
    pub min_stall_margin: f64,
    /// Largest normal load factor on the way.
    pub max_load_factor: f64,
}

impl Default for ClimbOutConfig {
    /// 10 m within 5 s [E]; the takeoff safety speed's classic 1.2 Vs (FAR 25.107's V2 before
    /// amendment 25-108); CS-23's normal-category limit load factor 3.8.
    fn default() -> Self {
        Self { safe_height_m: 10.0, within_s: 5.0, min_stall_margin: 1.2, max_load_factor: 3.8 }
    }
}

impl Default for UavConfig {
    fn default() -> Self {
        Self {
            mass_kg: 1.27,
            inertia_kg_m2: InertiaConfig {
                xx: 0.0184,
                yy: 0.0367,
                zz: 0.0550,
                xy: 0.0,
                xz: -0.00021,
                yz: 0.0,
            },
            aero: crate::models::uav_aero::AeroCoefficients::bullit(),
            elevator_deg: 0.0,
            aileron_deg: 0.0,
            thrust_n: 0.0,
            mount: MountConfig::default(),
            separation: SeparationConfig::default(),
            propulsion: None,
            actuators: None,
            autopilot: None,
            climb_out: ClimbOutConfig::default(),
        }
    }
}

/// Where the UAV sits on the cart.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MountConfig {
    /// The UAV's CoM on the cart.
    pub position: PointConfig,
    pub incidence_deg: f64,
    pub latch_force_n: f64,
}

impl Default for MountConfig {
    fn default() -> Self {
        Self {
            position: PointConfig { x_m: 0.0, y_m: 0.0, height_m: 0.10 },
            incidence_deg: 2.2,
            latch_force_n: 0.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum AfterSeparationConfig {
    Continue,
    Cut,
    /// Reverse thrust `brake_thrust_n` until the cart stops (the default; the paper's
    /// section 4.1 brakes its cart with -20 N).
    #[default]
    Brake,
}

/// When the UAV leaves the cart (the first rule that fires) and what the cart does after.
/// The lift rule (`on_lift`: the mount's normal force falls to minus the latch preload
/// `uav.mount.latch_force_n`, lift carrying the weight plus the preload) may be gated by a
/// least airspeed and a least ground speed (all of them must hold) and held for a dwell;
/// `airspeed_m_s` and `track_length_m` release on their own, whatever the lift.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SeparationConfig {
    /// Release when the mount's normal force falls to minus the latch preload.
    pub on_lift: bool,
    /// The lift rule waits for this airspeed.
    pub min_airspeed_m_s: Option<f64>,
    /// The lift rule waits for this ground speed.
    pub min_ground_speed_m_s: Option<f64>,
    /// The lift rule's conditions must hold this long before the release (0: at once).
    pub dwell_s: f64,
    /// Release at this airspeed, whatever the lift.
    pub airspeed_m_s: Option<f64>,
    /// Release when the cart reaches this distance along the track.
    pub track_length_m: Option<f64>,
    pub cart_thrust_after: AfterSeparationConfig,
    pub brake_thrust_n: f64,
    /// Peak acceleration of a conventional catapult, for the summary's comparison (the paper:
    /// "often exceeding 10 g").
    pub catapult_peak_g: f64,
}

impl Default for SeparationConfig {
    fn default() -> Self {
        Self {
            on_lift: true,
            min_airspeed_m_s: None,
            min_ground_speed_m_s: None,
            dwell_s: 0.0,
            airspeed_m_s: None,
            track_length_m: None,
            cart_thrust_after: AfterSeparationConfig::Brake,
            brake_thrust_n: 20.0,
            catapult_peak_g: 10.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GustShapeConfig {
    HalfSine,
    OneMinusCosine,
}

/// One gust: along the track (`x`, positive with the launch: a tailwind), vertical (`h`, up)
/// or lateral (`y`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GustConfig {
    pub shape: GustShapeConfig,
    pub amplitude_m_s: f64,
    pub start_s: f64,
    pub duration_s: f64,
    #[serde(default = "default_gust_axis")]
    pub axis: String,
}

fn default_gust_axis() -> String {
    "x".into()
}

/// The spectrum of continuous turbulence.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TurbulenceModelConfig {
    #[default]
    Dryden,
    VonKarman,
}

/// Continuous turbulence (MIL-F-8785C low altitude), Dryden or von Karman, synthesised as a
/// smooth function of time (`models::turbulence`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceConfig {
    /// `dryden` or `von_karman`.
    #[serde(default)]
    pub model: TurbulenceModelConfig,
    /// Wind speed at 20 ft, m/s.
    pub w20_m_s: f64,
    pub seed: u64,
    /// Height the scales and intensities are taken at (m above ground).
    #[serde(default = "default_turbulence_height")]
    pub height_m: f64,
    /// Airspeed the spatial scales are converted to time at.
    #[serde(default = "default_turbulence_speed")]
    pub airspeed_m_s: f64,
    /// The highest frequency synthesised, Hz (the spectrum above it is left out).
    #[serde(default = "default_turbulence_max_frequency")]
    pub max_frequency_hz: f64,
    /// Cosines per axis.
    #[serde(default = "default_turbulence_components")]
    pub components: u64,
}

fn default_turbulence_height() -> f64 {
    10.0
}

fn default_turbulence_speed() -> f64 {
    20.0
}

fn default_turbulence_max_frequency() -> f64 {
    TURBULENCE_MAX_FREQUENCY_HZ
}

fn default_turbulence_components() -> u64 {
    64
}

/// The default band of turbulence, Hz: the PSD is checked to 20 Hz; above 50 Hz the
/// wavelengths at 20 m/s (0.4 m) are shorter than the UAV's span, which a point model of the
/// air's velocity cannot represent.
pub const TURBULENCE_MAX_FREQUENCY_HZ: f64 = 20.0;

/// The wind, in the track frame: `[x, y, h]` (x with the launch: positive is a tailwind).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct WindConfig {
    pub constant_m_s: [f64; 3],
    pub gusts: Vec<GustConfig>,
    pub turbulence: Option<TurbulenceConfig>,
}

/// A free flight: the UAV alone in the air, no cart. A file with a `[free_flight]` table (the
/// initial state) is one; its `[uav]`, `[wind]`, `[simulation]` and `[solver]` tables are
/// those of a takeoff (the mount and separation settings are not used).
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
    /// Dispersions for `maglaunch mc` (ignored by a single run).
    #[serde(default)]
    pub montecarlo: Option<MonteCarloConfig>,
}
