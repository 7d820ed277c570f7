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

/// A launch scenario (a file without a `[free_flight]` table): the cart on its rails, alone,
/// with a UAV taking off from it, or with a UAV landing on it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ScenarioConfig {
    /// The scenario's name: it labels the outputs, reports and cluster jobs, and names the
    /// default output directory (`out/NAME`).
    pub name: String,
    /// A one-line description of the scenario for its reader; free text, not used by the run.
    #[serde(default)]
    pub description: String,
    /// The launch cart: its mass, centre of mass, inertia and support layout.
    pub cart: CartConfig,
    /// A file whose `[levitation]` table is merged under this one's (a fitted support model),
    /// e.g. the one `maglaunch fit levitation` writes. Its path is relative to the scenario
    /// file; a key both files give is refused.
    #[serde(default)]
    pub levitation_file: Option<String>,
    /// The superconducting supports' levitation: the closed-form law or the field model (Paper
    /// Sec. 3; docs/parameters.md sections 2 and 3).
    pub levitation: LevitationConfig,
    /// The linear motor driving the cart: its thrust profile, lag, point of application and
    /// side effects.
    #[serde(default)]
    pub motor: MotorConfig,
    /// The cart's own aerodynamic drag and lift.
    #[serde(default)]
    pub aero: AeroConfig,
    /// The motor stator's lateral guidance of the cart (Paper Sec. 4: coupled in Sec. 4.1,
    /// detached in Sec. 4.2).
    #[serde(default)]
    pub stator: StatorConfig,
    /// Active lateral stabilisation by the linear motor (absent: none, as in the paper).
    #[serde(default)]
    pub stabiliser: Option<StabiliserConfig>,
    /// The rails: their spacing, the supports' contact with them, the track's length and its
    /// irregularities.
    #[serde(default)]
    pub track: TrackConfig,
    /// The cart's state at t = 0: position, attitude, velocity and body rates.
    #[serde(default)]
    pub initial: InitialConfig,
    /// The run's length, output rate, gravity and site altitude.
    pub simulation: SimulationConfig,
    /// The ODE integrator: method, tolerances and step limits.
    #[serde(default)]
    pub solver: SolverConfig,
    /// A UAV on the cart: the run is a takeoff (or, with `[landing]`, a landing).
    #[serde(default)]
    pub uav: Option<UavConfig>,
    /// The UAV's approach to the cart: the run is a landing (`launch::landing`).
    #[serde(default)]
    pub landing: Option<LandingConfig>,
    /// The wind over the track, the same at the cart and the UAV: a constant part, gusts and
    /// turbulence (absent: calm).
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepConfig {
    /// The grid's axes, each `PATH=LO:HI:N`: N equally spaced values of a `--set` path from LO
    /// to HI inclusive. The runs are the full-factorial grid, the last axis varying fastest;
    /// `--grid` on the command line replaces this list.
    pub grid: Vec<String>,
}

/// `[montecarlo]`: how many runs, the seed of their streams, and what scatters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MonteCarloConfig {
    /// How many runs the Monte Carlo makes.
    pub runs: u64,
    /// Seed of the runs' random streams: run i draws from a ChaCha8 stream keyed by this seed
    /// on stream i, so its inputs depend only on the seed and i (not on threads or shards).
    pub seed: u64,
    /// The scattered inputs, one `[[montecarlo.dispersion]]` table each, drawn in the order
    /// listed.
    #[serde(default, rename = "dispersion")]
    pub dispersions: Vec<DispersionConfig>,
}

/// `[[montecarlo.dispersion]]`: a scenario path and the distribution its value is drawn
/// from, e.g. `{ path = "uav.mass_kg", normal = { sd = 0.038 } }`. Read strictly: unknown
/// keys are refused, on the dispersion and inside its distribution, and exactly one
/// distribution must be given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(try_from = "DispersionTable")]
pub struct DispersionConfig {
    /// The scenario field whose value is drawn, as a `--set` path (e.g. `uav.mass_kg`,
    /// `motor.thrust_profile.0.thrust_n`); no two dispersions may name the same path.
    pub path: String,
    /// The distribution the value is drawn from: exactly one of `normal`, `uniform`,
    /// `triangular`, `integer` or `choice`.
    #[serde(flatten)]
    pub distribution: DistributionConfig,
}

/// The distributions a dispersion may use (one key of the dispersion's table, its keys its
/// parameters' only).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DistributionConfig {
    /// A normal distribution, optionally truncated (`normal = { sd, mean, lo, hi }`).
    Normal(NormalConfig),
    /// A uniform distribution over `[lo, hi)` (`uniform = { lo, hi }`).
    Uniform(UniformConfig),
    /// A triangular distribution over `[lo, hi]` with its peak at `mode`
    /// (`triangular = { lo, mode, hi }`).
    Triangular(TriangularConfig),
    /// A whole number, uniform over `lo..=hi` (`integer = { lo, hi }`), e.g. a turbulence seed.
    Integer(IntegerConfig),
    /// One of a list of values, with equal chances (`choice = { values }`).
    Choice(ChoiceConfig),
}

/// Normal with standard deviation `sd` about `mean` (default: the scenario's value),
/// optionally truncated to `[lo, hi]` (by rejection).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NormalConfig {
    /// Mean of the normal (absent: the scenario's own value of the field, any `--set` applied).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean: Option<f64>,
    /// Standard deviation of the normal.
    pub sd: f64,
    /// Lower truncation bound: a draw below it is rejected and drawn again (absent: no bound).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lo: Option<f64>,
    /// Upper truncation bound: a draw above it is rejected and drawn again (absent: no bound).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hi: Option<f64>,
}

/// Uniform over `[lo, hi)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct UniformConfig {
    /// Lower end of the interval (included).
    pub lo: f64,
    /// Upper end of the interval (excluded).
    pub hi: f64,
}

/// Triangular over `[lo, hi]` with its peak at `mode`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TriangularConfig {
    /// Lower end of the distribution.
    pub lo: f64,
    /// The most likely value: the triangle's peak.
    pub mode: f64,
    /// Upper end of the distribution.
    pub hi: f64,
}

/// A whole number, uniform over `lo..=hi` (e.g. a turbulence seed per run).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct IntegerConfig {
    /// Smallest whole number drawn (included).
    pub lo: i64,
    /// Largest whole number drawn (included).
    pub hi: i64,
}

/// One of `values` (any scenario values), with equal chances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ChoiceConfig {
    /// The values to choose from, each one the field accepts (numbers, strings, arrays or
    /// tables).
    #[schemars(with = "Vec<serde_json::Value>")]
    pub values: Vec<toml::Value>,
}

/// A dispersion's table as written: the path and one optional key per distribution, checked
/// into a [`DispersionConfig`].
#[derive(Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
struct DispersionTable {
    /// The scenario field whose value is drawn, as a `--set` path (e.g. `uav.mass_kg`,
    /// `motor.thrust_profile.0.thrust_n`); no two dispersions may name the same path.
    path: String,
    /// A normal distribution, optionally truncated (`{ sd, mean, lo, hi }`); give exactly one
    /// distribution.
    #[serde(default)]
    normal: Option<NormalConfig>,
    /// A uniform distribution over `[lo, hi)`; give exactly one distribution.
    #[serde(default)]
    uniform: Option<UniformConfig>,
    /// A triangular distribution over `[lo, hi]` with its peak at `mode`; give exactly one
    /// distribution.
    #[serde(default)]
    triangular: Option<TriangularConfig>,
    /// A whole number, uniform over `lo..=hi` (e.g. a turbulence seed); give exactly one
    /// distribution.
    #[serde(default)]
    integer: Option<IntegerConfig>,
    /// One of `values`, with equal chances; give exactly one distribution.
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EnvelopeConfig {
    /// The parameter the envelope search varies, as a `--set` path (e.g. `cart.com.x_m`);
    /// `--param` replaces it.
    pub param: String,
    /// Lower end of the search bracket, where the runs should pass; `--lo` replaces it.
    pub lo: f64,
    /// Upper end of the search bracket, where the runs should fail; `--hi` replaces it.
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InertiaConfig {
    /// Moment of inertia Ixx about the body x axis (roll).
    pub xx: f64,
    /// Moment of inertia Iyy about the body y axis (pitch).
    pub yy: f64,
    /// Moment of inertia Izz about the body z axis (yaw, z down).
    pub zz: f64,
    /// Product of inertia `Ixy = int x y dm` (0 for a body symmetric about its x-z plane).
    #[serde(default)]
    pub xy: f64,
    /// Product of inertia `Ixz = int x z dm` (the Bullit's Izx of Paper Table 1, -0.00021).
    #[serde(default)]
    pub xz: f64,
    /// Product of inertia `Iyz = int y z dm` (0 for a body symmetric about its x-z plane).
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

/// `[cart]`: the launch cart, a rigid frame on four superconducting supports
/// (docs/parameters.md section 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CartConfig {
    /// Mass of the cart alone, without the UAV. docs/parameters.md: 1.408 kg for the paper's
    /// Sec. 4 cart (section 1: 20 N giving 14.2 m/s^2), 2.80 kg for its Sec. 5 takeoff cart
    /// (section 5, fitted).
    pub mass_kg: f64,
    /// Centre of mass, from the cart's reference point (the centre of the four support
    /// bottoms): x forward, y right, height up. Paper Sec. 4.1 puts it 0.1 m ahead of the
    /// geometric centre; its height is an estimate (docs/parameters.md section 1).
    pub com: PointConfig,
    /// Inertia tensor of the cart about its centre of mass, body axes (an estimate from a mass
    /// model, docs/parameters.md section 1).
    pub inertia_kg_m2: InertiaConfig,
    /// Half the distance between the front and rear supports, which sit at x = +- this from the
    /// reference point. Fitted to the paper's settled pitch of -0.005 rad (Paper Sec. 4.1,
    /// Fig. 9a; docs/parameters.md section 1).
    pub half_wheelbase_m: f64,
    /// Half the distance between the left and right supports, which sit at y = +- this from the
    /// reference point. An estimate (docs/parameters.md section 1); the rails lie under the
    /// supports unless `track.rail_half_spacing_m` is given.
    pub half_gauge_m: f64,
}

/// Which support model gives the levitation forces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum LevitationModel {
    /// The closed-form vertical law of docs/parameters.md section 2 (fast; no lateral force).
    #[default]
    ClosedForm,
    /// The support model on the track field (lateral forces, pinning, torque).
    Field,
}

/// `[levitation]`: the force of the four superconducting supports on the cart (Paper Sec. 3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LevitationConfig {
    /// Which support model computes the forces: `closed_form` (a vertical law only) or `field`
    /// (from the rail's field, with lateral forces and torque).
    #[serde(default)]
    pub model: LevitationModel,
    /// Closed form: Meissner force of one support at zero gap. It is `F0` in
    /// `F0 exp(-g / lambda)`, required by `model = "closed_form"` and unused by the field
    /// model. The paper's supports give 28.42 N, derived from 5.4 N at 5.2 mm (Paper Sec. 3,
    /// Fig. 5a) and a quarter of the weight at the 6.6 mm equilibrium (Paper Sec. 4.1;
    /// docs/parameters.md section 2).
    #[serde(default)]
    pub f0_n: Option<f64>,
    /// Closed form: decay length of the Meissner force. It is `lambda` in
    /// `F0 exp(-g / lambda)`, required by the closed form and unused by the field model;
    /// derived with `f0_n` from the same two paper points (docs/parameters.md section 2).
    #[serde(default)]
    pub decay_length_m: Option<f64>,
    /// Field-cooling height d_FC; absent for zero-field cooling. It is the gap at which the
    /// supports' bulks were cooled in the rails' field (Paper Sec. 3 and 4.2: d_FC = 3 mm) and
    /// sets the flux pinning in both models: the closed form's frozen-image distance and the
    /// field model's frozen moment (docs/parameters.md section 2).
    #[serde(default)]
    pub field_cooling_height_m: Option<f64>,
    /// Frozen-image distance minus d_FC (2.2 mm fits the paper's d_FC = 3 mm curve; 0 is an
    /// ideal hard superconductor). The closed form's image distance is
    /// `field_cooling_height_m + image_offset_m`; the field model scales its frozen moment by
    /// the field at that distance (docs/parameters.md section 2).
    #[serde(default = "default_image_offset")]
    pub image_offset_m: f64,
    /// Heave damping ratio; give this or `damping_n_s_m`, not both. Either model turns it into
    /// a per-support coefficient `zeta sqrt(k m)`: k one support's stiffness where it carries a
    /// quarter of the weight, m the supported mass (the cart's, plus the UAV's when one is
    /// given). The paper scenarios' 0.061 is fitted to the 7.16 mm maximum height (Paper
    /// Sec. 4.1; docs/parameters.md section 1).
    #[serde(default)]
    pub damping_ratio: Option<f64>,
    /// Vertical damping coefficient per support. Each support feels `-c dg/dt` on its gap rate;
    /// with neither this nor `damping_ratio` the supports are undamped.
    #[serde(default)]
    pub damping_n_s_m: Option<f64>,
    /// Lateral damping coefficient per support (field model; the paper: undamped). Each support
    /// feels `-c du/dt` on its lateral rate (Paper Sec. 4.2: "The cart vibrations are not
    /// damped").
    #[serde(default)]
    pub lateral_damping_n_s_m: f64,
    /// The field model's settings (used when `model = "field"`).
    #[serde(default)]
    pub field: FieldConfig,
}

/// The direction of a rail bar's vertical magnetisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Magnetisation {
    /// Magnetised upward, toward the rail surface (the effective GABRIEL rail's two side bars,
    /// docs/parameters.md section 3).
    Up,
    /// Magnetised downward, away from the rail surface (the effective GABRIEL rail's centre
    /// bar).
    Down,
}

/// One permanent-magnet bar of a rail's cross-section (from the rail centre line, tops flush
/// with the rail surface).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BarConfig {
    /// Lateral position of the bar's left edge (the smaller y), from the rail centre line,
    /// positive right.
    pub y_min_m: f64,
    /// Lateral position of the bar's right edge (the larger y), from the rail centre line,
    /// positive right.
    pub y_max_m: f64,
    /// Vertical thickness of the bar, whose top is flush with the rail surface.
    pub height_m: f64,
    /// Whether the bar is magnetised up or down.
    pub magnetisation: Magnetisation,
    /// Remanent flux density B_r of the bar's magnet (the effective rail's 1.2 T is an NdFeB
    /// estimate, docs/parameters.md section 3).
    pub remanence_t: f64,
}

/// Which part of the flux-pinning force `grad(m . B)` the field model applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default, schemars::JsonSchema)]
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

/// The field-based support model. The rail is the effective GABRIEL rail of docs/parameters.md
/// section 3 unless `bars` or `map_file` (a CSV grid `y_m, z_m, by_t, bz_t`, path relative to
/// the scenario file) says otherwise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct FieldConfig {
    /// The rail's cross-section as permanent-magnet bars (absent: the effective GABRIEL rail of
    /// docs/parameters.md section 3); not together with `map_file`.
    pub bars: Option<Vec<BarConfig>>,
    /// A field map of the rail from a finite-element program: a CSV grid `y_m, z_m, by_t, bz_t`
    /// (lateral position from the rail centre, height above the magnet tops, `bz_t` positive
    /// up), its path relative to the scenario file; not together with `bars`.
    pub map_file: Option<String>,
    /// Height of the superconductor's effective plane above the support bottom, where the
    /// support samples the rail's field (docs/parameters.md section 3).
    pub plane_height_m: f64,
    /// Lateral width over which a support averages the rail's field (docs/parameters.md
    /// section 3).
    pub support_width_m: f64,
    /// Effective diamagnetic volume V_eff of one support's bulks: the Meissner energy is
    /// `V_eff <|B|^2> / (2 mu0)` (docs/parameters.md section 3).
    pub meissner_volume_m3: f64,
    /// Frozen moment at the reference cooling height (`moment_reference_cooling_height_m`); the
    /// field model scales it to `levitation.field_cooling_height_m` by the frozen-image law.
    /// The paper's 5.4 N over 20.6 T/m gives 0.262 A m^2 (Paper Sec. 3, Eq. 8, Fig. 5;
    /// docs/parameters.md section 2).
    pub frozen_moment_a_m2: f64,
    /// The cooling height at which `frozen_moment_a_m2` holds: the paper's measured
    /// field-cooled case, d_FC = 3 mm (Paper Sec. 3).
    pub moment_reference_cooling_height_m: f64,
    /// Which part of the pinning force acts: `reduced` (vertical only, the paper's model) or
    /// `full` (the energy-conserving field-cooled bulk).
    pub lateral_pinning: LateralPinning,
    /// Grid spacing, in lateral offset and gap, of the support table the field model
    /// interpolates (the rail's field averaged over a support, built once per geometry).
    pub table_step_m: f64,
    /// Extent of the support table in lateral offset from the rail centre, +- this; a support
    /// that leaves the table stops the run with an error (`field_range`).
    pub table_u_max_m: f64,
    /// Smallest gap in the support table; a support that leaves the table stops the run with an
    /// error (`field_range`).
    pub table_g_min_m: f64,
    /// Largest gap in the support table; it must also cover `levitation.field_cooling_height_m`
    /// plus `levitation.image_offset_m`.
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

/// What a support reaching the rails' contact clearance does to the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum OnContact {
    /// Stop the run at the contact (a failure, exit code 1).
    #[default]
    Stop,
    /// Push back with a penalty spring-damper and go on.
    Penalty,
}

/// `[track]`: the rails (level, and straight unless `irregularity` is given), the supports'
/// contact with them and the track's length.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct TrackConfig {
    /// Rail centre lines at y = +- this (default: the cart's half-gauge, supports centred).
    pub rail_half_spacing_m: Option<f64>,
    /// Gap at which a support counts as touching the rail (the `rail_contact` event). About
    /// 4 mm reproduces the paper's 16 cm longitudinal limit (Paper Sec. 6; docs/parameters.md
    /// section 6).
    pub contact_clearance_m: f64,
    /// Gap above which a support has left the rails (default 20 mm: the end of the measured
    /// force curve, where the levitation force is ~0.5 % of its value at contact).
    pub lift_off_gap_m: f64,
    /// What a support reaching the contact clearance does: `stop` ends the run (a failure),
    /// `penalty` pushes back with a spring-damper and goes on.
    pub on_contact: OnContact,
    /// Stiffness of the penalty contact per support, on its penetration below the clearance
    /// (used only with `on_contact = "penalty"`).
    pub contact_stiffness_n_m: f64,
    /// Damping of the penalty contact per support, on its penetration rate (used only with
    /// `on_contact = "penalty"`; the contact force never pulls).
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
    /// Shortest wavelength of the random profiles' band: their flat PSD spans spatial
    /// frequencies from 1 / `wavelength_max_m` to 1 / this.
    pub wavelength_min_m: f64,
    /// Longest wavelength of the random profiles' band.
    pub wavelength_max_m: f64,
    /// Seed of the random profiles' frequencies and phases: the same seed gives the same rails.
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct InitialConfig {
    /// Position of the cart's reference point along the track, from the start of the track
    /// (track frame x).
    pub x_m: f64,
    /// Lateral position of the cart's reference point, positive right of the track's centre
    /// line (Paper Sec. 4.2 starts 2 mm to the side).
    pub lateral_offset_m: f64,
    /// Height of the cart's reference point (the support bottoms' level) above the magnet tops:
    /// a level cart's gap. Paper Sec. 4.1 starts at the 6.6 mm equilibrium.
    pub height_m: f64,
    /// Initial roll angle of the cart, positive right side down (Z-Y-X Euler angles of the body
    /// against the track frame).
    pub roll_deg: f64,
    /// Initial pitch angle of the cart, positive nose up.
    pub pitch_deg: f64,
    /// Initial yaw angle of the cart, positive nose right.
    pub yaw_deg: f64,
    /// Initial velocity of the cart's reference point, track frame `[x, y, up]`.
    pub velocity_m_s: [f64; 3],
    /// Initial body rates `[p, q, r]` of the cart about its body x, y and z axes (x forward, y
    /// right, z down).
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

/// `[simulation]`: the run's length and output rate, gravity and the site's altitude.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    /// End time of the run, which starts at t = 0; a terminal event may end it sooner.
    pub t_end_s: f64,
    /// Rate of the output rows: the time series is sampled on this grid, plus a row at every
    /// event (the batches, `sweep` and `mc`, sample at their `--sample-rate-hz` instead).
    #[serde(default = "default_rate")]
    pub output_rate_hz: f64,
    /// Gravitational acceleration, down the track frame's vertical (the rails are level, as in
    /// Paper Sec. 4).
    #[serde(default = "default_gravity")]
    pub gravity_m_s2: f64,
    /// Altitude of the launcher above sea level (air density of the standard atmosphere). The
    /// UAV's aerodynamics take their density from it; the cart's drag and lift use
    /// `aero.air_density_kg_m3`.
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

/// The explicit Runge-Kutta pair of the integrator (`maglaunch-ode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MethodConfig {
    /// Dormand-Prince 5(4), with 4th-order dense output.
    Dopri5,
    /// Hairer's DOP853: 8th order, with 7th-order dense output.
    #[default]
    Dop853,
}

/// `[solver]`: the adaptive integrator of the equations of motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SolverConfig {
    /// The Runge-Kutta pair that integrates the equations of motion.
    pub method: MethodConfig,
    /// Relative error tolerance: each step's error estimate, every state component scaled by
    /// `atol + rtol max(|y0|, |y1|)`, is held to at most 1 in the RMS over the components.
    pub rtol: f64,
    /// Absolute error tolerance per state component (see `rtol`).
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

/// The UAV riding the cart (a takeoff). Defaults are the Bullit of docs/parameters.md section 4.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct UavConfig {
    /// Mass of the UAV (the Bullit's 1.27 kg: Paper Table 1).
    pub mass_kg: f64,
    /// The UAV's inertia tensor about its CoM, body axes (products as integrals: the Bullit's
    /// Izx is xz = -0.00021; Paper Table 1).
    pub inertia_kg_m2: InertiaConfig,
    /// The UAV's aerodynamic coefficients and reference geometry (`[uav.aero]`; a key left out
    /// keeps the Bullit's estimate of docs/parameters.md section 4).
    pub aero: crate::models::uav_aero::AeroCoefficients,
    /// Elevator deflection held on the cart and, without an autopilot, in flight; positive
    /// trailing edge down. With an autopilot it is the pitch loop's trim.
    pub elevator_deg: f64,
    /// Aileron deflection held on the cart and, without an autopilot, in flight; positive gives
    /// a positive rolling moment through `uav.aero.cl_da`. With an autopilot it is the roll
    /// loop's trim.
    pub aileron_deg: f64,
    /// Constant propeller thrust along the body x axis (the paper's takeoffs: 0).
    pub thrust_n: f64,
    /// Where and at what incidence the UAV sits on the cart, and the latch's preload.
    pub mount: MountConfig,
    /// When the UAV leaves the cart, and what the cart's motor does after (takeoffs only).
    pub separation: SeparationConfig,
    /// A throttled propeller instead of the constant `thrust_n`.
    pub propulsion: Option<PropulsionConfig>,
    /// The servos and throttle as actuator states (with an autopilot; defaults if left out).
    pub actuators: Option<ActuatorsConfig>,
    /// The flight controller engaged after release (absent: the surfaces and throttle hold
    /// their set values); a landing needs one with an approach.
    pub autopilot: Option<AutopilotConfig>,
    /// The rule that decides whether a takeoff succeeded (takeoffs only).
    pub climb_out: ClimbOutConfig,
}

/// `[uav.propulsion]`: a fixed-pitch propeller's static curve (`models::uav_thrust`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ServoConfig {
    /// Time constant of the servo's first-order lag behind its command.
    pub time_constant_s: f64,
    /// Largest slew rate of the surface, either way.
    pub rate_deg_s: f64,
    /// Lower deflection limit of the surface.
    pub min_deg: f64,
    /// Upper deflection limit of the surface.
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ThrottleActuatorConfig {
    /// Time constant of the throttle's first-order lag behind its command (the ESC and motor
    /// spinning up).
    pub time_constant_s: f64,
    /// Largest rate of change of the throttle fraction, per second.
    pub rate_per_s: f64,
}

impl Default for ThrottleActuatorConfig {
    /// An ESC and motor spinning up [E]: 0.1 s lag, full range in 0.2 s.
    fn default() -> Self {
        Self { time_constant_s: 0.1, rate_per_s: 5.0 }
    }
}

/// `[uav.actuators]`: the servos and the throttle, each a first-order lag with a rate limit and
/// a range (`models::actuators`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ActuatorsConfig {
    /// The elevator servo.
    pub elevator: ServoConfig,
    /// The aileron servo.
    pub aileron: ServoConfig,
    /// The rudder servo (driven by the autopilot's yaw damper only).
    pub rudder: ServoConfig,
    /// The throttle's response.
    pub throttle: ThrottleActuatorConfig,
}

/// One PID loop's gains (`models::autopilot`): output units per input unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PidConfig {
    /// Proportional gain: output per unit of error.
    pub kp: f64,
    /// Integral gain: the integral's rate per unit of error (0: no integral).
    #[serde(default)]
    pub ki: f64,
    /// Derivative gain, on the measured rate rather than the error (no kick on a command step).
    #[serde(default)]
    pub kd: f64,
    /// Back-calculation tracking time; default `kp / ki` (or 1 s unless both `kp` and `ki` are
    /// positive). Used only with `anti_windup`.
    #[serde(default)]
    pub tracking_s: Option<f64>,
}

/// Heading hold: roll command per rad of heading error, and its limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HeadingConfig {
    /// Heading to hold: the yaw angle from the track's x axis, positive nose right.
    pub heading_deg: f64,
    /// Roll command per unit of heading error (rad per rad).
    pub kp: f64,
    /// Largest roll command, either way.
    pub max_roll_deg: f64,
}

/// `[landing]`: the UAV flies its approach (`[uav.autopilot.approach]`) from `uav_start`
/// down to the cart, whose motor tracks it (`launch::landing`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LandingConfig {
    /// Where and how the UAV starts (as `[free_flight]`).
    pub uav_start: FreeFlightStart,
    /// The cart's tracking law.
    #[serde(default)]
    pub tracking: TrackingConfig,
    /// How far from the mount point along the track a touchdown still counts (the UAV's CoM,
    /// either way; `window_across_m` is the same across the track).
    #[serde(default = "LandingConfig::default_window_along_m")]
    pub window_along_m: f64,
    /// How far from the mount point across the track a touchdown still counts (the UAV's CoM,
    /// either way).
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PadsConfig {
    /// Stiffness of the pads: normal force per metre of the UAV's compression into them.
    pub stiffness_n_m: f64,
    /// Damping of the pads: normal force per m/s of the compression rate (the pads never pull).
    pub damping_n_s_m: f64,
    /// Coulomb's coefficient along the cart (the friction acts in the whole mount plane, along
    /// and across).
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct CaptureConfig {
    /// The latch's limit on the UAV's speed over the mount in the mount's plane.
    pub max_speed_m_s: f64,
    /// The latch's limit on the UAV's speed toward the pads (the pads have taken the sink).
    pub max_sink_m_s: f64,
    /// The latch's limit on the UAV's pitch and roll against the mount's.
    pub max_attitude_deg: f64,
    /// Time after the touchdown within which the latch's window must be met; a window never met
    /// by then is a missed capture.
    pub within_s: f64,
}

impl Default for CaptureConfig {
    /// [E] a latch's jaws: 0.5 m/s of slip, 0.05 m/s of sink (a sixth of the calm approach's
    /// 0.3 m/s: the pads have stopped the UAV), 5 deg, 1 s.
    fn default() -> Self {
        Self { max_speed_m_s: 0.5, max_sink_m_s: 0.05, max_attitude_deg: 5.0, within_s: 1.0 }
    }
}

/// `[landing.tracking]`: the motor's PID law on the UAV's position and speed relative to the
/// mount point (`launch::landing::CartTracking`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct TrackingConfig {
    /// Natural frequency `wn` of the tracking law: the thrust is
    /// `m_c (wn^2 (e + wi I) + 2 zeta wn e')` on the UAV's offset e from the mount point.
    pub natural_frequency_rad_s: f64,
    /// Damping ratio `zeta` of the tracking law.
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
    /// The localiser's largest roll command, either way (see `course_kp`).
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct AutopilotConfig {
    /// Delay after release before the loops engage.
    pub inhibit_s: f64,
    /// The pitch held in the climb (the altitude loop's upper limit).
    pub climb_pitch_deg: f64,
    /// The altitude loop's lower limit on its pitch command.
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct MountConfig {
    /// The UAV's CoM on the cart, from the cart's reference point (x forward, y right, height
    /// up); in a landing, the point the UAV lands on.
    pub position: PointConfig,
    /// Nose-up pitch of the UAV's body axes against the cart's: its angle of attack while a
    /// level cart runs in still air. 2.2 deg gives CL 0.12, lift equal to weight at 24 m/s
    /// (docs/parameters.md section 5).
    pub incidence_deg: f64,
    /// Preload of the latch holding the UAV down: the lift rule releases when lift carries the
    /// weight plus this (0: no preload).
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

/// What the cart's motor does after the UAV's release.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum AfterSeparationConfig {
    /// The motor keeps to its thrust profile after the release.
    Continue,
    /// The motor's thrust stops at the release; the cart coasts.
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
    /// What the cart's motor does after the release: `continue` its profile, `cut` it, or
    /// `brake` the cart to a stop.
    pub cart_thrust_after: AfterSeparationConfig,
    /// Size of the braking force of `cart_thrust_after = "brake"`, against the cart's motion
    /// until it stops, then holding it (Paper Sec. 4 brakes its cart with 20 N).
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

/// The time profile of a discrete gust.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum GustShapeConfig {
    /// `A sin(pi (t - t_s) / d)` over the gust's duration: the paper's gust (Paper Sec. 5.2,
    /// Eq. 9).
    HalfSine,
    /// `A/2 (1 - cos(2 pi (t - t_s) / d))`: the discrete 1-cosine gust of MIL-F-8785C and
    /// CS-25.341.
    OneMinusCosine,
}

/// One gust: along the track (`x`, positive with the launch: a tailwind), vertical (`h`, up)
/// or lateral (`y`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GustConfig {
    /// The gust's time profile: `half_sine` (the paper's Eq. 9) or `one_minus_cosine`.
    pub shape: GustShapeConfig,
    /// Peak gust speed A along `axis`, signed: along x a positive gust is a tailwind, a
    /// negative one a headwind (Paper Sec. 5.2: 5 m/s).
    pub amplitude_m_s: f64,
    /// Time t_s at which the gust begins (Paper Sec. 5.2: 2.3 s).
    pub start_s: f64,
    /// Duration d of the gust (Paper Sec. 5.2: 1 s).
    pub duration_s: f64,
    /// Direction of the gust: `"x"` along the track, `"y"` lateral (positive right) or `"h"`
    /// vertical (positive up).
    #[serde(default = "default_gust_axis")]
    pub axis: String,
}

fn default_gust_axis() -> String {
    "x".into()
}

/// The spectrum of continuous turbulence.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum TurbulenceModelConfig {
    /// The Dryden spectra of MIL-F-8785C.
    #[default]
    Dryden,
    /// The von Karman spectra of MIL-F-8785C.
    VonKarman,
}

/// Continuous turbulence (MIL-F-8785C low altitude), Dryden or von Karman, synthesised as a
/// smooth function of time (`models::turbulence`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceConfig {
    /// The spectral form: `dryden` or `von_karman`.
    #[serde(default)]
    pub model: TurbulenceModelConfig,
    /// Wind speed at 20 ft, m/s. It sets the intensities (MIL-F-8785C low altitude:
    /// `sigma_w = 0.1 W20`).
    pub w20_m_s: f64,
    /// Seed of the turbulence's random components: the same seed gives the same turbulence,
    /// whatever the run's length, output rate or phases.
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
    /// Cosines per axis: how many the turbulence of each axis is synthesised from.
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct WindConfig {
    /// Constant wind `[x, y, h]`: the air's velocity over the ground, track frame (x positive
    /// with the launch: a tailwind; y right; h up). Paper Sec. 5.1: a 5 m/s head- or tailwind.
    pub constant_m_s: [f64; 3],
    /// Discrete gusts, added to the constant wind.
    pub gusts: Vec<GustConfig>,
    /// Continuous turbulence, added to the rest (absent: none).
    pub turbulence: Option<TurbulenceConfig>,
}

/// A free flight: the UAV alone in the air, no cart. A file with a `[free_flight]` table (the
/// initial state) is one; its `[uav]`, `[wind]`, `[simulation]` and `[solver]` tables are
/// those of a takeoff (the mount and separation settings are not used).
/// Where and how the UAV starts: track frame (h up), Euler angles in degrees, body rates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FreeFlightStart {
    /// Position of the UAV's CoM along the track (track frame x).
    #[serde(default)]
    pub x_m: f64,
    /// Lateral position of the UAV's CoM, positive right of the track's centre line.
    #[serde(default)]
    pub y_m: f64,
    /// Height of the UAV's CoM above the track plane (reaching it is `ground_contact`).
    pub height_m: f64,
    /// Initial velocity of the UAV's CoM over the ground: `[x, y, up]`, track frame.
    pub velocity_m_s: [f64; 3],
    /// Initial roll angle of the UAV, positive right wing down.
    #[serde(default)]
    pub roll_deg: f64,
    /// Initial pitch angle of the UAV, positive nose up.
    #[serde(default)]
    pub pitch_deg: f64,
    /// Initial yaw angle of the UAV from the track's x axis, positive nose right.
    #[serde(default)]
    pub yaw_deg: f64,
    /// Initial body rates `[p, q, r]` about the UAV's body x, y and z axes (z down).
    #[serde(default)]
    pub rates_deg_s: [f64; 3],
}

/// A free-flight scenario (a file with a `[free_flight]` table): the UAV alone in the air, no
/// cart.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FreeFlightConfig {
    /// The scenario's name: it labels the outputs, reports and cluster jobs, and names the
    /// default output directory (`out/NAME`).
    pub name: String,
    /// A one-line description of the scenario for its reader; free text, not used by the run.
    #[serde(default)]
    pub description: String,
    /// The UAV's initial state; this table makes the file a free flight.
    pub free_flight: FreeFlightStart,
    /// The UAV (default: the Bullit of docs/parameters.md section 4); its mount and separation
    /// settings are unused and `climb_out` must be left out.
    #[serde(default)]
    pub uav: UavConfig,
    /// The wind the UAV flies in, track frame (absent: calm).
    #[serde(default)]
    pub wind: WindConfig,
    /// The run's length, output rate, gravity and site altitude.
    pub simulation: SimulationConfig,
    /// The ODE integrator: method, tolerances and step limits.
    #[serde(default)]
    pub solver: SolverConfig,
    /// Dispersions for `maglaunch mc` (ignored by a single run).
    #[serde(default)]
    pub montecarlo: Option<MonteCarloConfig>,
}
