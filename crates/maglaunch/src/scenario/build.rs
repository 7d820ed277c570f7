//! Builds a validated scenario (its configuration and loaded resources) into the runtime
//! [`Simulation`] and its phase plan: degrees become radians, points become body vectors
//! (z down), damping ratios become coefficients. No I/O; fails on a validated configuration
//! only where the field model's table cannot be made from the given rail.
//!
//! Layers: `config` (serde types) <- `validate` <- `build`; this file imports downward only.

use super::config::*;
use super::resources::Resources;
use crate::body::{BodyState, MassProperties, BODY_STATE_LEN};
use crate::control::lqr;
use crate::frames::EulerAngles;
use crate::launch::free_flight::{ClimbOut, FlightControl, FreeFlight};
use crate::launch::landing::{CaptureWindow, CartTracking, Landing, LandingMount};
use crate::launch::takeoff::{AfterSeparation, Mount, SeparationRule, Takeoff};
use crate::launch::Assembly;
use crate::launch::{
    BuiltCartModels, CartDynamics, CartModels, Plan, RowInterpolation, Simulation, SolverSettings,
    CART_STATE_LEN,
};
use crate::magnetics::bars::{Bar, BarLayout};
use crate::magnetics::support_table::{self, SupportFieldTable, SupportGeometry, TableError, TableRange};
use crate::magnetics::FieldSource;
use crate::models::actuators::{Actuator, Actuators, Channels};
use crate::models::autopilot::{Approach, Autopilot, HeadingHold, Pid};
use crate::models::contact::{ContactResponse, RailContact};
use crate::models::field_levitation::FieldLevitation;
use crate::models::gravity::Gravity;
use crate::models::levitation::{Levitation, LevitationLaw};
use crate::models::mount_pads::MountPads;
use crate::models::registry::BuildContext;
use crate::models::stabiliser::ControlLaw;
use crate::models::suspension::Suspension;
use crate::models::track_profile::{Joints, TrackProfile};
use crate::models::turbulence::{SpectrumForm, Turbulence, TurbulenceSpec};
use crate::models::uav_aero::Controls;
use crate::models::uav_thrust::Propeller;
use crate::models::wind::{gust_direction_t, Gust, GustShape, WindField};
use crate::models::SUPPORT_COUNT;
use crate::vehicle::cart::Cart;
use crate::vehicle::uav::Uav;
use maglaunch_ode::Method;
use nalgebra::Vector3;
use std::sync::Arc;

/// Why a validated scenario could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    #[error("the field model (levitation.field, levitation.field_cooling_height_m) cannot be built: {0}")]
    FieldModel(#[from] TableError),
    /// The LQR design of the lateral stabiliser failed (its PD start does not stabilise).
    #[error("the stabiliser's LQR design failed: {0}")]
    Lqr(String),
    /// Validation checks each body's inertia; a combination (the assembly) can still fail.
    #[error("the {body} mass properties are not those of a rigid body: {reason}")]
    MassProperties { body: &'static str, reason: String },
    /// The supports cannot carry the weight anywhere above the rails (a static check: the
    /// run would strike the rails at once).
    #[error(
        "{mass} = {mass_kg} kg: the four supports, centred, lift at most {lift_n:.4} N together at gaps above the contact clearance ({clearance_m} m), less than the weight of {weight_n:.4} N (at most {most_kg:.4} kg in all can levitate with this levitation)"
    )]
    Overweight {
        mass: &'static str,
        mass_kg: f64,
        lift_n: f64,
        weight_n: f64,
        clearance_m: f64,
        most_kg: f64,
    },
    /// A section model refused its (validated) section.
    #[error("[{section}] cannot be built: {message}")]
    Section { section: &'static str, message: String },
}

pub(super) fn simulation(cfg: &ScenarioConfig, res: &Resources) -> Result<Simulation, BuildError> {
    let cart = cart(&cfg.cart)?;
    // The mass the supports carry: the cart's, with the UAV's for a takeoff (the scenario's
    // damping ratio is that of the configuration it describes, the loaded assembly).
    let supported_kg = cfg.cart.mass_kg + cfg.uav.as_ref().map_or(0.0, |u| u.mass_kg);
    let weight_n = supported_kg * cfg.simulation.gravity_m_s2;
    let suspension = match cfg.levitation.model {
        LevitationModel::ClosedForm => {
            let law = levitation_law(&cfg.levitation);
            let c = damping_coefficient(
                &cfg.levitation,
                supported_kg,
                stiffness_at_quarter_weight(&law, weight_n),
            );
            Suspension::ClosedForm(Levitation { law, damping_n_s_m: c })
        }
        LevitationModel::Field => Suspension::Field(field_levitation(cfg, res, supported_kg, weight_n)?),
    };
    check_lift(cfg, &suspension, supported_kg)?;
    let rail = cfg.track.rail_half_spacing_m.unwrap_or(cfg.cart.half_gauge_m);
    let rail_y_m = Cart::support_layout(0.0, rail).map(|p| p.y);
    let built = BuiltCartModels {
        gravity: Gravity { g_m_s2: cfg.simulation.gravity_m_s2 },
        levitation: suspension,
        contact: contact(&cfg.track),
        wind: wind_field(&cfg.wind),
        payload: None,
    };
    let section_ctx = BuildContext {
        supported_mass_kg: supported_kg,
        gravity_m_s2: cfg.simulation.gravity_m_s2,
        support_points_b_m: *cart.supports_b_m(),
        t_end_s: cfg.simulation.t_end_s,
    };
    let models = CartModels::assemble(built, cfg.held_sections(), &cfg.model_sections, &section_ctx)
        .map_err(|(section, message)| BuildError::Section { section, message })?;
    let mut dynamics = CartDynamics::new(cart, models, rail_y_m, cfg.track.length_m);
    if let Some(irr) = &cfg.track.irregularity {
        // Tabulated over the track and a margin either side (where the cart may roll back).
        let span = (-10.0 - cfg.initial.x_m.abs(), cfg.track.length_m + 10.0);
        dynamics.track_profile = track_profile(irr).tabulated(span, irr.wavelength_min_m);
    }
    if let Some(s) = cfg.stabiliser.as_ref().filter(|s| s.law == StabiliserLaw::Lqr) {
        let law = lqr_law(&dynamics, s, &initial_state(&cfg.initial)).map_err(BuildError::Lqr)?;
        if let Some(st) = dynamics.models.stabiliser.as_mut() {
            st.law = law;
        }
    }
    let plan = match (&cfg.uav, &cfg.landing) {
        (Some(u), Some(l)) => Plan::Landing(Box::new(landing(u, l, dynamics, &cfg.simulation)?)),
        (Some(u), None) => Plan::Takeoff(Box::new(takeoff(u, dynamics, cfg.simulation.site_altitude_m)?)),
        (None, _) => Plan::Cart(Box::new(dynamics)),
    };
    Ok(Simulation {
        name: cfg.name.clone(),
        plan,
        initial_state: initial_state(&cfg.initial),
        t_end_s: cfg.simulation.t_end_s,
        output_rate_hz: cfg.simulation.output_rate_hz,
        row_interpolation: RowInterpolation::Dense,
        solver: solver_settings(&cfg.solver),
    })
}

/// Refuses a scenario whose supports cannot lift its weight at any gap above the rails'
/// contact clearance (four centred supports' greatest lift against the supported weight)
/// where a contact ends the run: it could only fall onto the rails at once. With the
/// penalty contact a cart resting on the rails is a state the model carries, so it runs. A
/// necessary condition only (an off-centre mass loads some supports more).
fn check_lift(cfg: &ScenarioConfig, suspension: &Suspension, supported_kg: f64) -> Result<(), BuildError> {
    if cfg.track.on_contact != OnContact::Stop {
        return Ok(());
    }
    let g = cfg.simulation.gravity_m_s2;
    let clearance_m = cfg.track.contact_clearance_m;
    let lift_n = suspension.greatest_centred_lift_n(clearance_m).unwrap_or(0.0) * SUPPORT_COUNT as f64;
    let weight_n = supported_kg * g;
    if weight_n <= lift_n {
        return Ok(());
    }
    let (mass, mass_kg) = match &cfg.uav {
        Some(u) if u.mass_kg > cfg.cart.mass_kg => ("uav.mass_kg", u.mass_kg),
        _ => ("cart.mass_kg", cfg.cart.mass_kg),
    };
    Err(BuildError::Overweight { mass, mass_kg, lift_n, weight_n, clearance_m, most_kg: lift_n / g })
}

/// A free flight: the UAV alone from its `[free_flight]` start.
pub(super) fn free_flight(cfg: &FreeFlightConfig) -> Result<Simulation, BuildError> {
    let y0 = start_state(&cfg.free_flight);
    let sim = &cfg.simulation;
    let free = FreeFlight::new(uav(&cfg.uav)?, wind_field(&cfg.wind), sim.gravity_m_s2, sim.site_altitude_m);
    let system = flight(&cfg.uav, free, false)?;
    Ok(Simulation {
        name: cfg.name.clone(),
        plan: Plan::FreeFlight(Box::new(system)),
        initial_state: y0,
        t_end_s: sim.t_end_s,
        output_rate_hz: sim.output_rate_hz,
        row_interpolation: RowInterpolation::Dense,
        solver: solver_settings(&cfg.solver),
    })
}

fn cart(c: &CartConfig) -> Result<Cart, BuildError> {
    let mass = MassProperties::new(c.mass_kg, c.com.body_m(), c.inertia_kg_m2.tensor())
        .map_err(|e| BuildError::MassProperties { body: "cart", reason: format!("{e:?}") })?;
    Ok(Cart::new(mass, c.half_wheelbase_m, c.half_gauge_m))
}

/// The closed-form law (validation guarantees its parameters for that model).
pub(crate) fn levitation_law(l: &LevitationConfig) -> LevitationLaw {
    LevitationLaw {
        f0_n: l.f0_n.unwrap_or(f64::NAN),
        decay_length_m: l.decay_length_m.unwrap_or(f64::NAN),
        image_distance_m: l.field_cooling_height_m.map(|d| d + l.image_offset_m),
    }
}

fn stiffness_at_quarter_weight(law: &LevitationLaw, weight_n: f64) -> f64 {
    let load = weight_n / SUPPORT_COUNT as f64;
    law.equilibrium_gap_m(load).map_or(0.0, |gap| law.stiffness_n_m(gap).max(0.0))
}

/// Per-support damping: given directly, or `zeta sqrt(k_eq m)` with `k_eq` the stiffness at
/// the gap that carries a quarter of the weight (see `models::levitation`).
fn damping_coefficient(l: &LevitationConfig, mass_kg: f64, k_eq_n_m: f64) -> f64 {
    match (l.damping_n_s_m, l.damping_ratio) {
        (Some(c), _) => c,
        (None, Some(zeta)) => zeta * (k_eq_n_m * mass_kg).sqrt(),
        (None, None) => 0.0,
    }
}

/// The rail's field source and a key that identifies it by content for the table cache.
fn field_source(f: &FieldConfig, res: &Resources) -> (Arc<dyn FieldSource>, String) {
    if let Some(map) = &res.field_map {
        return (map.clone() as Arc<dyn FieldSource>, map.content_key().to_owned());
    }
    let layout = match &f.bars {
        Some(bars) => BarLayout {
            bars: bars
                .iter()
                .map(|b| Bar {
                    y_min_m: b.y_min_m,
                    y_max_m: b.y_max_m,
                    height_m: b.height_m,
                    direction: if b.magnetisation == Magnetisation::Up { 1.0 } else { -1.0 },
                    remanence_t: b.remanence_t,
                })
                .collect(),
        },
        None => BarLayout::gabriel_effective(),
    };
    // Every bar's numbers, bit for bit (`{:?}` of an f64 round-trips).
    let key = format!("bars {:?}", layout.bars);
    (Arc::new(layout), key)
}

/// The support geometry and table range the field configuration gives.
pub fn table_inputs(f: &FieldConfig) -> (SupportGeometry, TableRange) {
    let geometry = SupportGeometry {
        plane_height_m: f.plane_height_m,
        width_m: f.support_width_m,
        meissner_volume_m3: f.meissner_volume_m3,
    };
    let range = TableRange {
        u_max_m: f.table_u_max_m,
        g_min_m: f.table_g_min_m,
        g_max_m: f.table_g_max_m,
        step_m: f.table_step_m,
    };
    (geometry, range)
}

/// The support table for the scenario's rail and support geometry (cached per geometry).
pub(crate) fn support_table(f: &FieldConfig, res: &Resources) -> Result<Arc<SupportFieldTable>, TableError> {
    let (source, key) = field_source(f, res);
    let (geometry, range) = table_inputs(f);
    support_table::cached(format!("{key} {geometry:?} {range:?}"), || {
        SupportFieldTable::build(&*source, geometry, range)
    })
}

/// The frozen moment along the support's up axis: the frozen-image scaling of the
/// reference moment, parallel to the field at the cooling position (see
/// `models::field_levitation`); zero for zero-field cooling.
fn frozen_moment(l: &LevitationConfig, table: &SupportFieldTable) -> Result<f64, TableError> {
    let Some(d_fc) = l.field_cooling_height_m else { return Ok(0.0) };
    let f = &l.field;
    let bw_at = |g: f64| {
        table.eval(0.0, g).map(|s| s.bw_t).ok_or(TableError::OutsideSource {
            y_m: 0.0,
            w_m: g + f.plane_height_m,
            u_max_m: f.table_u_max_m,
            g_min_m: f.table_g_min_m,
            g_max_m: f.table_g_max_m,
        })
    };
    let reference = bw_at(f.moment_reference_cooling_height_m + l.image_offset_m)?;
    if reference == 0.0 || reference.is_nan() {
        // The scale would be 0/0: NaN forces in every row. A rail without field pins nothing.
        return Err(TableError::NoField { w_m: f.moment_reference_cooling_height_m + l.image_offset_m });
    }
    let scale = bw_at(d_fc + l.image_offset_m)? / reference;
    Ok(f.frozen_moment_a_m2 * scale.abs() * bw_at(d_fc)?.signum())
}

fn field_levitation(
    cfg: &ScenarioConfig,
    res: &Resources,
    supported_kg: f64,
    weight_n: f64,
) -> Result<FieldLevitation, TableError> {
    let l = &cfg.levitation;
    let table = support_table(&l.field, res)?;
    let moment_up_a_m2 = frozen_moment(l, &table)?;
    let lateral_pinning = l.field.lateral_pinning == crate::scenario::config::LateralPinning::Full;
    let mut model = FieldLevitation {
        lateral_limits: FieldLevitation::derailment_limits(&table, moment_up_a_m2, lateral_pinning),
        moment_up_a_m2,
        table,
        lateral_pinning,
        vertical_damping_n_s_m: 0.0,
        lateral_damping_n_s_m: l.lateral_damping_n_s_m,
    };
    let k_eq = field_stiffness_at_quarter_weight(&model, weight_n);
    model.vertical_damping_n_s_m = damping_coefficient(l, supported_kg, k_eq);
    Ok(model)
}

/// Vertical stiffness of the field model where one centred support carries a quarter of the
/// weight (bisection over the table's gaps); 0 if it cannot carry it.
fn field_stiffness_at_quarter_weight(m: &FieldLevitation, weight_n: f64) -> f64 {
    let load = weight_n / SUPPORT_COUNT as f64;
    let (_, _, g_lo, g_hi) = m.table.range_m();
    let f = |g: f64| m.vertical_force_n(g).unwrap_or(f64::NAN);
    if !(f(g_lo) > load && f(g_hi) < load) {
        return 0.0;
    }
    let (mut lo, mut hi) = (g_lo, g_hi);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > load {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let (g, h) = (0.5 * (lo + hi), 1e-6);
    ((f(g - h) - f(g + h)) / (2.0 * h)).max(0.0)
}

fn contact(t: &TrackConfig) -> RailContact {
    let response = match t.on_contact {
        OnContact::Stop => ContactResponse::Stop,
        OnContact::Penalty => ContactResponse::Penalty {
            stiffness_n_m: t.contact_stiffness_n_m,
            damping_n_s_m: t.contact_damping_n_s_m,
        },
    };
    RailContact { clearance_m: t.contact_clearance_m, lift_off_gap_m: t.lift_off_gap_m, response }
}

/// The LQR law for the cart `d` (its stabiliser taken off for the design): trim and
/// linearise at the start, take the lateral block, solve the CARE from the PD gains.
fn lqr_law(d: &CartDynamics, s: &StabiliserConfig, initial: &[f64]) -> Result<ControlLaw, String> {
    let Some(st) = &d.models.stabiliser else { return Err("no stabiliser".into()) };
    let mut bare = d.clone();
    bare.models.stabiliser = None;
    // The later models' states move up by the stabiliser's two.
    bare.models.place_states();
    let mut start = vec![0.0; bare.state_len()];
    start[..initial.len().min(CART_STATE_LEN)].copy_from_slice(&initial[..CART_STATE_LEN]);
    let (a, y0) =
        crate::control::linear::cart_linearisation(&bare, &start, 0.0).map_err(|e| e.to_string())?;
    let (a_lat, b) = lqr::lateral_model(&bare, &a, &y0, &st.points_b_m);
    let weights = lqr::LqrWeights {
        offset_m: s.lqr_offset_m,
        roll_rad: s.lqr_roll_rad,
        yaw_rad: s.lqr_yaw_rad,
        force_n: s.force_limit_n,
    };
    let k0 = lqr::pd_gain(s.kp_n_m, s.kd_n_s_m, st.points_b_m.map(|p| p.x));
    Ok(ControlLaw::Gain(lqr::design(&a_lat, &b, &weights, &k0)?.gain))
}

fn track_profile(c: &IrregularityConfig) -> TrackProfile {
    let joints = (c.joint_pitch_m > 0.0 && c.joint_depth_m != 0.0).then_some(Joints {
        pitch_m: c.joint_pitch_m,
        depth_m: c.joint_depth_m,
        width_m: c.joint_width_m,
    });
    TrackProfile::new(
        joints,
        (c.vertical_psd_m3, c.lateral_psd_m3),
        (c.wavelength_min_m, c.wavelength_max_m),
        c.seed,
    )
}

fn initial_state(i: &InitialConfig) -> [f64; CART_STATE_LEN] {
    body_state(
        Vector3::new(i.x_m, i.lateral_offset_m, -i.height_m),
        [i.roll_deg, i.pitch_deg, i.yaw_deg],
        i.velocity_m_s,
        i.rates_deg_s,
    )
}

/// The UAV's body state from a free flight's (or a landing's) start.
fn start_state(s: &FreeFlightStart) -> [f64; BODY_STATE_LEN] {
    body_state(
        Vector3::new(s.x_m, s.y_m, -s.height_m),
        [s.roll_deg, s.pitch_deg, s.yaw_deg],
        s.velocity_m_s,
        s.rates_deg_s,
    )
}

/// A body state from a track position (z down), Euler angles in degrees, a track velocity
/// `[x, y, up]` and body rates in deg/s.
fn body_state(
    position_t_m: Vector3<f64>,
    [roll_deg, pitch_deg, yaw_deg]: [f64; 3],
    [vx, vy, v_up]: [f64; 3],
    rates_deg_s: [f64; 3],
) -> [f64; BODY_STATE_LEN] {
    let attitude = EulerAngles {
        roll_rad: roll_deg.to_radians(),
        pitch_rad: pitch_deg.to_radians(),
        yaw_rad: yaw_deg.to_radians(),
    }
    .to_quaternion();
    let state = BodyState {
        position_t_m,
        attitude,
        velocity_b_m_s: attitude.inverse() * Vector3::new(vx, vy, -v_up),
        omega_b_rad_s: Vector3::from(rates_deg_s.map(f64::to_radians)),
    };
    let mut y = [0.0; BODY_STATE_LEN];
    state.write(&mut y);
    y
}

/// The wind of a run: a function of time alone (the turbulence of a seed is the same whatever
/// the run's length, output rate or phases).
fn wind_field(w: &WindConfig) -> WindField {
    let [x, y, h] = w.constant_m_s;
    let gusts = w
        .gusts
        .iter()
        .map(|g| Gust {
            shape: match g.shape {
                GustShapeConfig::HalfSine => GustShape::HalfSine,
                GustShapeConfig::OneMinusCosine => GustShape::OneMinusCosine,
            },
            amplitude_m_s: g.amplitude_m_s,
            start_s: g.start_s,
            duration_s: g.duration_s,
            direction_t: gust_direction_t(&g.axis).unwrap_or_else(Vector3::x),
        })
        .collect();
    let turbulence = w.turbulence.map(|t| {
        let form = match t.model {
            TurbulenceModelConfig::Dryden => SpectrumForm::Dryden,
            TurbulenceModelConfig::VonKarman => SpectrumForm::VonKarman,
        };
        let spec = TurbulenceSpec {
            form,
            height_m: t.height_m,
            w20_m_s: t.w20_m_s,
            airspeed_m_s: t.airspeed_m_s,
            max_frequency_hz: t.max_frequency_hz,
            components: usize::try_from(t.components).unwrap_or(usize::MAX),
        };
        Turbulence::new(spec, t.seed)
    });
    WindField { constant_t_m_s: Vector3::new(x, y, -h), gusts, turbulence }
}

fn uav(u: &UavConfig) -> Result<Uav, BuildError> {
    let aero = u.aero;
    let mass = MassProperties::new(u.mass_kg, Vector3::zeros(), u.inertia_kg_m2.tensor())
        .map_err(|e| BuildError::MassProperties { body: "UAV", reason: format!("{e:?}") })?;
    let controls = Controls {
        elevator_rad: u.elevator_deg.to_radians(),
        aileron_rad: u.aileron_deg.to_radians(),
        rudder_rad: 0.0,
    };
    let propeller = u
        .propulsion
        .map(|p| Propeller { static_thrust_n: p.static_thrust_n, pitch_speed_m_s: p.pitch_speed_m_s });
    let throttle = u.propulsion.map_or(0.0, |p| p.throttle);
    Ok(Uav { mass, aero, controls, thrust_n: u.thrust_n, propeller, throttle })
}

/// The UAV in flight: its flight control if it has an autopilot, and (takeoffs) its
/// climb-out rule.
fn flight(u: &UavConfig, free: FreeFlight, takeoff: bool) -> Result<FreeFlight, BuildError> {
    let free = match &u.autopilot {
        Some(a) => {
            let actuators = actuators(&u.actuators.unwrap_or_default());
            let autopilot = autopilot(a, &actuators, &free.uav)?;
            free.with_control(FlightControl { actuators, autopilot })
        }
        None => free,
    };
    if !takeoff {
        return Ok(free);
    }
    let c = &u.climb_out;
    Ok(free.with_climb_out(ClimbOut {
        safe_height_m: c.safe_height_m,
        within_s: c.within_s,
        min_stall_margin: c.min_stall_margin,
        max_load_factor: c.max_load_factor,
    }))
}

/// The approach of `[uav.autopilot.approach]`, its flare designed for the airspeed loop's
/// target (validation guarantees one, and a flare that can join the path).
fn approach(p: &ApproachConfig, design_speed_m_s: f64) -> Result<Approach, BuildError> {
    Approach::new(
        p.aim_x_m,
        p.aim_height_m,
        p.glide_deg.to_radians(),
        p.flare_height_m,
        p.touchdown_sink_m_s,
        design_speed_m_s,
        (p.intercept_per_m, p.max_intercept_deg.to_radians()),
        (p.course_kp, p.max_roll_deg.to_radians()),
    )
    .map_err(|e| BuildError::Section {
        section: "uav.autopilot.approach",
        message: format!(
            "the flare ends at a slope of {} (sink rate over speed), not below the glide path's {}",
            e.flare_slope, e.glide_slope
        ),
    })
}

fn actuators(a: &ActuatorsConfig) -> Actuators {
    let servo = |s: &ServoConfig| Actuator {
        time_constant_s: s.time_constant_s,
        rate_limit_per_s: s.rate_deg_s.to_radians(),
        min: s.min_deg.to_radians(),
        max: s.max_deg.to_radians(),
    };
    let t = &a.throttle;
    Actuators {
        elevator: servo(&a.elevator),
        aileron: servo(&a.aileron),
        rudder: servo(&a.rudder),
        throttle: Actuator {
            time_constant_s: t.time_constant_s,
            rate_limit_per_s: t.rate_per_s,
            min: 0.0,
            max: 1.0,
        },
    }
}

/// The autopilot's loops; each loop's output range is its actuator's range seen from the
/// loop (about the trim, through the surface's sign), so its anti-windup knows the true limit.
fn autopilot(a: &AutopilotConfig, act: &Actuators, uav: &Uav) -> Result<Autopilot, BuildError> {
    let trim = Channels {
        elevator_rad: uav.controls.elevator_rad,
        aileron_rad: uav.controls.aileron_rad,
        rudder_rad: uav.controls.rudder_rad,
        throttle: uav.throttle,
    };
    let c = &uav.aero;
    let signs = [c.cm_de.signum(), c.cl_da.signum(), c.cn_dr.signum()];
    let pid = |g: &PidConfig, (lo, hi): (f64, f64)| Pid {
        kp: g.kp,
        ki: g.ki,
        kd: g.kd,
        min: lo,
        max: hi,
        tracking_s: a
            .anti_windup
            .then(|| g.tracking_s.unwrap_or(if g.kp > 0.0 && g.ki > 0.0 { g.kp / g.ki } else { 1.0 })),
    };
    // The demand u with trim + sign u in [min, max].
    let seen = |act: &Actuator, trim: f64, sign: f64| {
        let (a, b) = ((act.min - trim) * sign, (act.max - trim) * sign);
        (a.min(b), a.max(b))
    };
    let (climb, least) = (a.climb_pitch_deg.to_radians(), a.min_pitch_deg.to_radians());
    let approach = match (&a.approach, a.airspeed_m_s) {
        (Some(p), Some(v)) => Some(approach(p, v)?),
        _ => None,
    };
    // An approach flies the altitude loop along its path (the target height then unused).
    let altitude_m = a.altitude_m.or(a.approach.map(|p| p.aim_height_m));
    Ok(Autopilot {
        inhibit_s: a.inhibit_s,
        climb_pitch_rad: climb,
        pitch: pid(&a.pitch, seen(&act.elevator, trim.elevator_rad, signs[0])),
        roll: pid(&a.roll, seen(&act.aileron, trim.aileron_rad, signs[1])),
        yaw_damper: a.yaw_damper_s,
        altitude: altitude_m.map(|h| (h, pid(&a.altitude, (least, climb)))),
        approach,
        airspeed: a.airspeed_m_s.map(|v| (v, pid(&a.airspeed, (-trim.throttle, 1.0 - trim.throttle)))),
        heading: a.heading.map(|h| HeadingHold {
            heading_rad: h.heading_deg.to_radians(),
            kp: h.kp,
            max_roll_rad: h.max_roll_deg.to_radians(),
        }),
        trim,
        signs,
    })
}

fn takeoff(u: &UavConfig, cart: CartDynamics, site_altitude_m: f64) -> Result<Takeoff, BuildError> {
    let mount = Mount {
        position_b_m: u.mount.position.body_m(),
        incidence_rad: u.mount.incidence_deg.to_radians(),
        latch_force_n: u.mount.latch_force_n,
    };
    let s = &u.separation;
    let rule = SeparationRule {
        on_lift: s.on_lift,
        min_airspeed_m_s: s.min_airspeed_m_s,
        min_ground_speed_m_s: s.min_ground_speed_m_s,
        dwell_s: s.dwell_s,
        airspeed_m_s: s.airspeed_m_s,
        track_length_m: s.track_length_m,
    };
    let after = match s.cart_thrust_after {
        AfterSeparationConfig::Continue => AfterSeparation::Continue,
        AfterSeparationConfig::Cut => AfterSeparation::Cut,
        AfterSeparationConfig::Brake => AfterSeparation::Brake { thrust_n: s.brake_thrust_n },
    };
    let mut t = Takeoff::new(cart, uav(u)?, mount, rule, after, site_altitude_m).map_err(|e| {
        BuildError::MassProperties { body: "cart and UAV assembly", reason: format!("{e:?}") }
    })?;
    t.catapult_peak_g = s.catapult_peak_g;
    let free = flight(u, t.alone().clone(), true)?;
    Ok(t.with_free_flight(free))
}

/// A landing: the cart (its motor's lag driven by the tracking law), the UAV under its
/// approach autopilot from `[landing]`'s start, in the cart's wind.
fn landing(
    u: &UavConfig,
    l: &LandingConfig,
    cart: CartDynamics,
    sim: &SimulationConfig,
) -> Result<Landing, BuildError> {
    let vehicle = uav(u)?;
    let mount = Mount {
        position_b_m: u.mount.position.body_m(),
        incidence_rad: u.mount.incidence_deg.to_radians(),
        latch_force_n: u.mount.latch_force_n,
    };
    // The latch cuts the UAV's engine: the captured assembly carries it at zero throttle.
    let captured = Uav { throttle: 0.0, ..vehicle.clone() };
    let assembly = Assembly::new(&cart, &captured, mount, sim.site_altitude_m).map_err(|e| {
        BuildError::MassProperties { body: "cart and UAV assembly", reason: format!("{e:?}") }
    })?;
    let free = FreeFlight::new(vehicle, cart.models.wind.clone(), sim.gravity_m_s2, sim.site_altitude_m);
    let uav_start = start_state(&l.uav_start);
    let t = &l.tracking;
    let (p, w) = (&l.pads, &l.capture);
    Ok(Landing {
        uav: flight(u, free, false)?,
        cart,
        pads: MountPads {
            stiffness_n_m: p.stiffness_n_m,
            damping_n_s_m: p.damping_n_s_m,
            friction: p.friction,
            slip_speed_m_s: p.slip_speed_m_s,
        },
        capture: CaptureWindow {
            max_speed_m_s: w.max_speed_m_s,
            max_sink_m_s: w.max_sink_m_s,
            max_attitude_rad: w.max_attitude_deg.to_radians(),
            within_s: w.within_s,
        },
        max_interface_load_n: l.max_interface_load_n,
        bounce_clearance_m: l.bounce_clearance_m,
        brake_thrust_n: l.brake_thrust_n,
        assembly,
        uav_start,
        mount: LandingMount {
            position_b_m: u.mount.position.body_m(),
            incidence_rad: u.mount.incidence_deg.to_radians(),
            window_along_m: l.window_along_m,
            window_across_m: l.window_across_m,
        },
        tracking: CartTracking {
            natural_frequency_rad_s: t.natural_frequency_rad_s,
            damping_ratio: t.damping_ratio,
            integral_rate_per_s: t.integral_rate_per_s,
            max_thrust_n: t.max_thrust_n,
            start_behind_m: t.start_behind_m,
        },
    })
}

fn solver_settings(s: &SolverConfig) -> SolverSettings {
    SolverSettings {
        method: match s.method {
            MethodConfig::Dopri5 => Method::Dopri5,
            MethodConfig::Dop853 => Method::Dop853,
        },
        rtol: s.rtol,
        atol: s.atol,
        max_step_s: s.max_step_s.unwrap_or(f64::INFINITY),
        max_steps: usize::try_from(s.max_steps).unwrap_or(usize::MAX),
    }
}
