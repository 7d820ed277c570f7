//! Scenario validation: every problem at once, each with its field path, value and the
//! allowed range. Runs before anything is built, so a run never starts on bad input.

use super::config::*;
pub use crate::problems::{Problem, Problems, ValidationError};
use nalgebra::SymmetricEigen;

/// The collector validation fills (the crate's one [`Problems`]).
type Checker = Problems;

impl ScenarioConfig {
    /// Checks every field; returns all problems found.
    pub fn validate(&self) -> Result<(), ValidationError> {
        let mut c = Checker::default();
        self.check_into(&mut c);
        c.into_result()
    }

    /// The `(path, allowed)` of every check this scenario's validation makes: the allowed
    /// ranges the scenario reference prints, from the validator itself.
    pub fn checked_ranges(&self) -> Vec<(String, String)> {
        let mut c = Checker::recording();
        self.check_into(&mut c);
        c.checked().to_vec()
    }

    fn check_into(&self, c: &mut Checker) {
        check_name(c, &self.name);
        check_cart(c, &self.cart);
        check_levitation(c, &self.levitation);
        self.held_sections().validate(c);
        check_track(c, &self.track);
        check_initial(c, &self.initial, &self.track);
        check_simulation(c, &self.simulation);
        check_solver(c, &self.solver, self.simulation.t_end_s);
        if let Some(u) = &self.uav {
            check_uav(c, u);
        }
        if let Some(l) = &self.landing {
            check_landing(c, self, l);
        }
        check_wind(c, &self.wind);
        self.model_sections.validate(c);
        c.within(
            "simulation.site_altitude_m",
            self.simulation.site_altitude_m,
            -500.0,
            11_000.0,
            "finite and in [-500, 11000] m",
        );
        if let Some(e) = &self.envelope {
            c.check(
                "envelope.param",
                format!("{:?}", e.param),
                !e.param.trim().is_empty(),
                "a field path such as cart.com.x_m",
            );
            c.check(
                "envelope.hi",
                e.hi,
                e.lo.is_finite() && e.hi.is_finite() && e.hi > e.lo,
                "finite and > envelope.lo",
            );
            if let Some(p) = e.paper_limit {
                c.check("envelope.paper_limit", p, p.is_finite(), "a finite number");
            }
        }
    }
}

/// A scenario's name: it labels outputs, reports and cluster jobs, so it is one line of
/// printable text (a newline in it would start a new line of a generated script); it is also
/// the default output directory's name (`out/NAME`), so it holds no path separator and is not
/// `.` or `..` (a shared scenario must not make `run` write outside `out/`).
fn check_name(c: &mut Checker, name: &str) {
    let printable = !name.trim().is_empty() && !name.chars().any(char::is_control) && name.len() <= 200;
    let one_directory = !name.contains(['/', '\\']) && !matches!(name.trim(), "." | "..");
    c.check(
        "name",
        format!("{name:?}"),
        printable && one_directory,
        "a non-empty line of printable text, at most 200 bytes, without `/` or `\\`, not `.` or `..`",
    );
}

fn check_cart(c: &mut Checker, cart: &CartConfig) {
    c.within("cart.mass_kg", cart.mass_kg, 1e-3, 1e5, "finite and in [1e-3, 1e5] kg");
    cart.com.check("cart.com", c);
    c.within("cart.half_wheelbase_m", cart.half_wheelbase_m, 1e-3, 10.0, "finite and in [0.001, 10] m");
    c.within("cart.half_gauge_m", cart.half_gauge_m, 1e-3, 10.0, "finite and in [0.001, 10] m");
    check_inertia(c, "cart.inertia_kg_m2", &cart.inertia_kg_m2);
}

/// Physically possible inertia: principal moments positive and each no larger than the sum
/// of the other two (the triangle inequality every real mass distribution satisfies).
fn check_inertia(c: &mut Checker, path: &str, i: &InertiaConfig) {
    let parts = [("xx", i.xx), ("yy", i.yy), ("zz", i.zz), ("xy", i.xy), ("xz", i.xz), ("yz", i.yz)];
    let mut all_finite = true;
    for (k, v) in parts {
        let ok = v.is_finite() && v.abs() <= 1e6;
        c.check(&format!("{path}.{k}"), v, ok, "finite and within +-1e6 kg m^2");
        all_finite &= ok;
    }
    if !all_finite {
        return;
    }
    for (k, v) in &parts[..3] {
        c.positive(&format!("{path}.{k}"), *v);
    }
    let eig = SymmetricEigen::new(i.tensor()).eigenvalues;
    let (a, b, d) = (eig[0], eig[1], eig[2]);
    let possible = a > 0.0 && b > 0.0 && d > 0.0 && a <= b + d && b <= a + d && d <= a + b;
    c.check(
        path,
        format!("principal moments [{a:.6}, {b:.6}, {d:.6}]"),
        possible,
        "a physically possible tensor: principal moments > 0, each <= the sum of the other two",
    );
}

fn check_levitation(c: &mut Checker, l: &LevitationConfig) {
    let closed_form = l.model == LevitationModel::ClosedForm;
    match (l.f0_n, closed_form) {
        (Some(f0), _) => c.positive_up_to("levitation.f0_n", f0, 1e7, "N"),
        (None, true) => c.check("levitation.f0_n", "missing", false, "given for model = \"closed_form\""),
        (None, false) => {}
    }
    match (l.decay_length_m, closed_form) {
        (Some(d), _) => c.within("levitation.decay_length_m", d, 1e-6, 1.0, "finite and in [1e-6, 1] m"),
        (None, true) => {
            c.check("levitation.decay_length_m", "missing", false, "given for model = \"closed_form\"")
        }
        (None, false) => {}
    }
    c.up_to("levitation.lateral_damping_n_s_m", l.lateral_damping_n_s_m, 1e6, "N s/m");
    if !closed_form {
        check_field(c, &l.field);
    }
    if let Some(d) = l.field_cooling_height_m {
        c.up_to("levitation.field_cooling_height_m", d, 1.0, "m");
        // The field model knows the field over its support table's gaps only.
        let top = l.field.table_g_max_m - l.image_offset_m;
        if !closed_form && d.is_finite() && d > top {
            c.check(
                "levitation.field_cooling_height_m",
                d,
                false,
                &format!(
                    "at most levitation.field.table_g_max_m - levitation.image_offset_m = {top} m \
                     (the field model has no field above its table; raise table_g_max_m)"
                ),
            );
        }
    }
    c.up_to("levitation.image_offset_m", l.image_offset_m, 1.0, "m");
    match (l.damping_ratio, l.damping_n_s_m) {
        (Some(_), Some(_)) => c.check(
            "levitation.damping_ratio",
            "given together with damping_n_s_m",
            false,
            "given alone: set damping_ratio or damping_n_s_m, not both",
        ),
        (Some(z), None) => c.within("levitation.damping_ratio", z, 0.0, 10.0, "finite and in [0, 10]"),
        (None, Some(d)) => c.up_to("levitation.damping_n_s_m", d, 1e6, "N s/m"),
        (None, None) => {}
    }
}

fn check_field(c: &mut Checker, f: &FieldConfig) {
    let p = |k: &str| format!("levitation.field.{k}");
    if f.bars.is_some() && f.map_file.is_some() {
        c.check(
            &p("map_file"),
            "given together with bars",
            false,
            "given alone: a rail is bars or a map, not both",
        );
    }
    let checked = c.count(&p("bars"), f.bars.as_ref().map_or(0, Vec::len), 64);
    for (i, b) in f.bars.iter().flatten().enumerate().take(checked) {
        let q = |k: &str| format!("levitation.field.bars[{i}].{k}");
        c.within(&q("y_min_m"), b.y_min_m, -1.0, 1.0, "finite and within +-1 m");
        c.check(
            &q("y_max_m"),
            b.y_max_m,
            b.y_max_m.is_finite() && b.y_max_m > b.y_min_m && b.y_max_m <= 1.0,
            "finite, > y_min_m and <= 1 m",
        );
        c.within(&q("height_m"), b.height_m, 1e-5, 1.0, "finite and in [1e-5, 1] m");
        c.within(&q("remanence_t"), b.remanence_t, 1e-3, 3.0, "finite and in [0.001, 3] T");
    }
    if f.bars.as_ref().is_some_and(|b| b.is_empty()) {
        c.check(&p("bars"), "[]", false, "at least one bar");
    }
    c.up_to(&p("plane_height_m"), f.plane_height_m, 0.2, "m");
    c.within(&p("support_width_m"), f.support_width_m, 1e-4, 1.0, "finite and in [1e-4, 1] m");
    c.positive_up_to(&p("meissner_volume_m3"), f.meissner_volume_m3, 1.0, "m^3");
    c.up_to(&p("frozen_moment_a_m2"), f.frozen_moment_a_m2, 1e6, "A m^2");
    c.up_to(&p("moment_reference_cooling_height_m"), f.moment_reference_cooling_height_m, 1.0, "m");
    c.within(&p("table_step_m"), f.table_step_m, 1e-5, 2e-3, "finite and in [1e-5, 2e-3] m");
    c.within(&p("table_u_max_m"), f.table_u_max_m, 1e-3, 0.2, "finite and in [0.001, 0.2] m");
    c.check(
        &p("table_g_min_m"),
        f.table_g_min_m,
        f.table_g_min_m.is_finite() && f.table_g_min_m + f.plane_height_m > 0.0,
        "finite, with the superconducting plane above the magnets (table_g_min_m + plane_height_m > 0)",
    );
    c.check(
        &p("table_g_max_m"),
        f.table_g_max_m,
        f.table_g_max_m.is_finite()
            && f.table_g_max_m > f.table_g_min_m + 4.0 * f.table_step_m
            && f.table_g_max_m <= 0.2,
        "finite, at least 4 steps above table_g_min_m and <= 0.2 m",
    );
    let nodes =
        (2.0 * f.table_u_max_m / f.table_step_m) * ((f.table_g_max_m - f.table_g_min_m) / f.table_step_m);
    if nodes.is_finite() && nodes > 2e6 {
        c.check(&p("table_step_m"), f.table_step_m, false, "coarse enough for at most 2e6 table nodes");
    }
}

fn check_track(c: &mut Checker, t: &TrackConfig) {
    if let Some(s) = t.rail_half_spacing_m {
        c.positive_up_to("track.rail_half_spacing_m", s, 10.0, "m");
    }
    c.within("track.contact_clearance_m", t.contact_clearance_m, 0.0, 0.1, "finite and in [0, 0.1] m");
    c.check(
        "track.lift_off_gap_m",
        t.lift_off_gap_m,
        t.lift_off_gap_m.is_finite() && t.lift_off_gap_m > t.contact_clearance_m && t.lift_off_gap_m <= 1.0,
        "finite, above the contact clearance and <= 1 m",
    );
    c.within("track.length_m", t.length_m, f64::MIN_POSITIVE, 1e5, "finite, > 0 and <= 1e5 m");
    if t.on_contact == OnContact::Penalty {
        c.positive_up_to("track.contact_stiffness_n_m", t.contact_stiffness_n_m, 1e10, "N/m");
        c.up_to("track.contact_damping_n_s_m", t.contact_damping_n_s_m, 1e8, "N s/m");
    }
    if let Some(i) = &t.irregularity {
        check_irregularity(c, i);
    }
}

fn check_irregularity(c: &mut Checker, i: &IrregularityConfig) {
    let p = "track.irregularity";
    c.within(
        &format!("{p}.joint_pitch_m"),
        i.joint_pitch_m,
        0.0,
        100.0,
        "finite and in [0, 100] m (0: no joints)",
    );
    c.within(&format!("{p}.joint_depth_m"), i.joint_depth_m, -5e-3, 5e-3, "finite and within +-5 mm");
    c.check(
        &format!("{p}.joint_width_m"),
        i.joint_width_m,
        i.joint_width_m.is_finite()
            && i.joint_width_m > 1e-4
            && (i.joint_pitch_m == 0.0 || i.joint_width_m <= i.joint_pitch_m),
        "finite, > 0.1 mm and no longer than the joint pitch",
    );
    c.within(
        &format!("{p}.vertical_psd_m3"),
        i.vertical_psd_m3,
        0.0,
        1e-5,
        "finite and in [0, 1e-5] m^2/(cycle/m)",
    );
    c.within(
        &format!("{p}.lateral_psd_m3"),
        i.lateral_psd_m3,
        0.0,
        1e-5,
        "finite and in [0, 1e-5] m^2/(cycle/m)",
    );
    c.within(&format!("{p}.wavelength_min_m"), i.wavelength_min_m, 1e-3, 1e3, "finite and in [1e-3, 1e3] m");
    c.check(
        &format!("{p}.wavelength_max_m"),
        i.wavelength_max_m,
        i.wavelength_max_m.is_finite()
            && i.wavelength_max_m > i.wavelength_min_m
            && i.wavelength_max_m <= 1e4,
        "finite, above wavelength_min_m and <= 1e4 m",
    );
}

fn check_initial(c: &mut Checker, i: &InitialConfig, t: &TrackConfig) {
    c.check(
        "initial.x_m",
        i.x_m,
        i.x_m.is_finite() && i.x_m >= -1e5 && i.x_m < t.length_m,
        &format!("finite, >= -1e5 m and before the end of the track (track.length_m = {} m)", t.length_m),
    );
    c.within("initial.lateral_offset_m", i.lateral_offset_m, -1.0, 1.0, "finite and within +-1 m");
    let floor = t.contact_clearance_m;
    c.check(
        "initial.height_m",
        i.height_m,
        i.height_m.is_finite() && i.height_m > floor && i.height_m < 1.0,
        &format!("finite, above the contact clearance ({floor} m) and < 1 m"),
    );
    c.within("initial.roll_deg", i.roll_deg, -90.0, 90.0, "finite and in [-90, 90] deg");
    check_motion_start(c, "initial", [i.pitch_deg, i.yaw_deg], &i.velocity_m_s, &i.rates_deg_s);
}

fn check_simulation(c: &mut Checker, s: &SimulationConfig) {
    c.within("simulation.t_end_s", s.t_end_s, f64::MIN_POSITIVE, 1e5, "finite, > 0 and <= 1e5 s");
    c.within(
        "simulation.output_rate_hz",
        s.output_rate_hz,
        f64::MIN_POSITIVE,
        1e6,
        "finite, > 0 and <= 1e6 Hz",
    );
    c.check("simulation.max_rows", s.max_rows, (1..=100_000_000).contains(&s.max_rows), "in 1..=1e8 rows");
    let rows = s.t_end_s * s.output_rate_hz;
    if rows.is_finite() && s.t_end_s > 0.0 && s.output_rate_hz > 0.0 {
        c.check(
            "simulation.output_rate_hz",
            s.output_rate_hz,
            rows <= s.max_rows as f64,
            &format!(
                "such that t_end_s * output_rate_hz <= simulation.max_rows = {} rows (here {rows:.0}; \
                 raise simulation.max_rows, up to 1e8, to write more)",
                s.max_rows
            ),
        );
    }
    // Weight is what the supports carry and what the load factor and stall speed are
    // measured against: zero gravity would make them undefined (inf in the outputs).
    c.within("simulation.gravity_m_s2", s.gravity_m_s2, 0.1, 100.0, "finite and in [0.1, 100] m/s^2");
}

fn check_solver(c: &mut Checker, s: &SolverConfig, t_end_s: f64) {
    c.within("solver.rtol", s.rtol, 1e-14, 1e-2, "finite and in [1e-14, 1e-2]");
    c.within("solver.atol", s.atol, f64::MIN_POSITIVE, 1.0, "finite, > 0 and <= 1");
    c.check("solver.max_steps", s.max_steps, (1_000..=100_000_000).contains(&s.max_steps), "in 1e3..=1e8");
    if let Some(max_step_s) = s.max_step_s {
        check_step_cap(c, max_step_s, s.max_steps, t_end_s);
    }
}

fn check_step_cap(c: &mut Checker, max_step_s: f64, max_steps: u64, t_end_s: f64) {
    let cap = if t_end_s.is_finite() && t_end_s > 0.0 { t_end_s } else { f64::INFINITY };
    c.check(
        "solver.max_step_s",
        max_step_s,
        max_step_s.is_finite() && max_step_s > 0.0 && max_step_s <= cap,
        "finite, > 0 and <= simulation.t_end_s (or left out: no cap)",
    );
    // `needed` may overflow to infinity (a denormal cap of 1e-315 s): still too many steps.
    let needed = t_end_s / max_step_s;
    if t_end_s.is_finite() && max_step_s > 0.0 && needed > max_steps as f64 {
        c.check(
            "solver.max_step_s",
            max_step_s,
            false,
            &format!(
                "at least simulation.t_end_s / solver.max_steps = {:e} s: a cap of {max_step_s:e} s needs {needed:.3e} \
                 steps, more than solver.max_steps = {max_steps}",
                t_end_s / max_steps as f64,
            ),
        );
    }
}

fn check_uav(c: &mut Checker, u: &UavConfig) {
    c.within("uav.mass_kg", u.mass_kg, 1e-3, 1e4, "finite and in [1e-3, 1e4] kg");
    check_inertia(c, "uav.inertia_kg_m2", &u.inertia_kg_m2);
    let a = &u.aero;
    c.positive_up_to("uav.aero.wing_area_m2", a.wing_area_m2, 1000.0, "m^2");
    c.positive_up_to("uav.aero.span_m", a.span_m, 100.0, "m");
    c.positive_up_to("uav.aero.chord_m", a.chord_m, 100.0, "m");
    let coefficients = [
        ("cl0", a.cl0),
        ("cl_alpha", a.cl_alpha),
        ("cl_q", a.cl_q),
        ("cl_de", a.cl_de),
        ("cd0", a.cd0),
        ("k_induced", a.k_induced),
        ("cd_de2", a.cd_de2),
        ("cm0", a.cm0),
        ("cm_alpha", a.cm_alpha),
        ("cm_q", a.cm_q),
        ("cm_de", a.cm_de),
        ("cy_beta", a.cy_beta),
        ("cl_beta", a.cl_beta),
        ("cl_p", a.cl_p),
        ("cl_r", a.cl_r),
        ("cl_da", a.cl_da),
        ("cn_beta", a.cn_beta),
        ("cn_p", a.cn_p),
        ("cn_r", a.cn_r),
        ("cn_da", a.cn_da),
    ];
    for (k, v) in coefficients {
        c.within(&format!("uav.aero.{k}"), v, -1e3, 1e3, "finite and within +-1000");
    }
    c.non_negative("uav.aero.cd0", a.cd0);
    c.within("uav.aero.stall_alpha_rad", a.stall_alpha_rad, 0.02, 1.0, "finite and in [0.02, 1] rad");
    c.positive_up_to("uav.aero.stall_blend_per_rad", a.stall_blend_per_rad, 1e4, "1/rad");
    c.within("uav.elevator_deg", u.elevator_deg, -45.0, 45.0, "finite and in [-45, 45] deg");
    c.within("uav.aileron_deg", u.aileron_deg, -45.0, 45.0, "finite and in [-45, 45] deg");
    c.within("uav.thrust_n", u.thrust_n, -1e5, 1e5, "finite and within +-1e5 N");
    check_flight_control(c, u);
    u.mount.position.check("uav.mount.position", c);
    c.within("uav.mount.incidence_deg", u.mount.incidence_deg, -30.0, 30.0, "finite and in [-30, 30] deg");
    c.up_to("uav.mount.latch_force_n", u.mount.latch_force_n, 1e6, "N");
    let s = &u.separation;
    if let Some(v) = s.airspeed_m_s {
        c.positive_up_to("uav.separation.airspeed_m_s", v, 1000.0, "m/s");
    }
    if let Some(l) = s.track_length_m {
        c.positive_up_to("uav.separation.track_length_m", l, 1e5, "m");
    }
    if let Some(v) = s.min_airspeed_m_s {
        c.positive_up_to("uav.separation.min_airspeed_m_s", v, 1000.0, "m/s");
    }
    if let Some(v) = s.min_ground_speed_m_s {
        c.positive_up_to("uav.separation.min_ground_speed_m_s", v, 1000.0, "m/s");
    }
    c.within("uav.separation.dwell_s", s.dwell_s, 0.0, 10.0, "finite and in [0, 10] s");
    let gated = s.min_airspeed_m_s.is_some() || s.min_ground_speed_m_s.is_some() || s.dwell_s > 0.0;
    if gated && !s.on_lift {
        c.check(
            "uav.separation.on_lift",
            false,
            false,
            "true when min_airspeed_m_s, min_ground_speed_m_s or dwell_s is given: they gate the lift rule",
        );
    }
    if s.cart_thrust_after == AfterSeparationConfig::Brake {
        c.positive_up_to("uav.separation.brake_thrust_n", s.brake_thrust_n, 1e6, "N");
    } else {
        c.up_to("uav.separation.brake_thrust_n", s.brake_thrust_n, 1e6, "N");
    }
    c.positive_up_to("uav.separation.catapult_peak_g", s.catapult_peak_g, 1000.0, "g");
    if !s.on_lift && s.airspeed_m_s.is_none() && s.track_length_m.is_none() {
        c.check(
            "uav.separation.on_lift",
            false,
            false,
            "true, or give airspeed_m_s or track_length_m: something must release the UAV",
        );
    }
}

/// `[uav.propulsion]`, `[uav.actuators]`, `[uav.autopilot]` and `[uav.climb_out]`.
fn check_flight_control(c: &mut Checker, u: &UavConfig) {
    if let Some(p) = &u.propulsion {
        c.positive_up_to("uav.propulsion.static_thrust_n", p.static_thrust_n, 1e5, "N");
        c.positive_up_to("uav.propulsion.pitch_speed_m_s", p.pitch_speed_m_s, 1000.0, "m/s");
        c.within("uav.propulsion.throttle", p.throttle, 0.0, 1.0, "finite and in [0, 1]");
        if u.thrust_n != 0.0 {
            c.check(
                "uav.thrust_n",
                u.thrust_n,
                false,
                "0 with [uav.propulsion] (one thrust model: the propeller's)",
            );
        }
    }
    if u.actuators.is_some() && u.autopilot.is_none() {
        c.check(
            "uav.actuators",
            "given",
            false,
            "only with [uav.autopilot], which drives them (without one the surfaces hold their mounted settings)",
        );
    }
    let act = u.actuators.unwrap_or_default();
    for (name, s) in [("elevator", &act.elevator), ("aileron", &act.aileron), ("rudder", &act.rudder)] {
        let at = |k: &str| format!("uav.actuators.{name}.{k}");
        c.within(&at("time_constant_s"), s.time_constant_s, 1e-3, 10.0, "finite and in [0.001, 10] s");
        c.positive_up_to(&at("rate_deg_s"), s.rate_deg_s, 1e5, "deg/s");
        c.within(&at("min_deg"), s.min_deg, -60.0, 0.0, "finite and in [-60, 0] deg");
        c.within(&at("max_deg"), s.max_deg, 0.0, 60.0, "finite and in [0, 60] deg");
    }
    c.within(
        "uav.actuators.throttle.time_constant_s",
        act.throttle.time_constant_s,
        1e-3,
        10.0,
        "finite and in [0.001, 10] s",
    );
    c.positive_up_to("uav.actuators.throttle.rate_per_s", act.throttle.rate_per_s, 1e3, "1/s");
    if u.autopilot.is_some() {
        let (e, a) = (u.elevator_deg, u.aileron_deg);
        c.check(
            "uav.elevator_deg",
            e,
            (act.elevator.min_deg..=act.elevator.max_deg).contains(&e),
            "within the elevator actuator's range [min_deg, max_deg]",
        );
        c.check(
            "uav.aileron_deg",
            a,
            (act.aileron.min_deg..=act.aileron.max_deg).contains(&a),
            "within the aileron actuator's range [min_deg, max_deg]",
        );
    }
    if let Some(a) = &u.autopilot {
        check_autopilot(c, a, u.propulsion.is_some());
    }
    let r = &u.climb_out;
    c.positive_up_to("uav.climb_out.safe_height_m", r.safe_height_m, 1e4, "m");
    c.positive_up_to("uav.climb_out.within_s", r.within_s, 1e4, "s");
    c.within("uav.climb_out.min_stall_margin", r.min_stall_margin, 0.0, 10.0, "finite and in [0, 10]");
    c.within("uav.climb_out.max_load_factor", r.max_load_factor, 1.0, 100.0, "finite and in [1, 100]");
}

fn check_autopilot(c: &mut Checker, a: &AutopilotConfig, powered: bool) {
    c.within("uav.autopilot.inhibit_s", a.inhibit_s, 0.0, 1e4, "finite and in [0, 1e4] s");
    c.within("uav.autopilot.climb_pitch_deg", a.climb_pitch_deg, -30.0, 45.0, "finite and in [-30, 45] deg");
    c.check(
        "uav.autopilot.min_pitch_deg",
        a.min_pitch_deg,
        a.min_pitch_deg.is_finite() && a.min_pitch_deg >= -45.0 && a.min_pitch_deg < a.climb_pitch_deg,
        "finite, at least -45 deg and below climb_pitch_deg",
    );
    if let Some(h) = a.altitude_m {
        c.positive_up_to("uav.autopilot.altitude_m", h, 1e4, "m");
    }
    if let Some(v) = a.airspeed_m_s {
        c.positive_up_to("uav.autopilot.airspeed_m_s", v, 1000.0, "m/s");
        if !powered {
            c.check(
                "uav.autopilot.airspeed_m_s",
                v,
                false,
                "only with [uav.propulsion] (the loop drives the throttle)",
            );
        }
    }
    if let Some(h) = &a.heading {
        c.within(
            "uav.autopilot.heading.heading_deg",
            h.heading_deg,
            -360.0,
            360.0,
            "finite and in [-360, 360] deg",
        );
        c.within("uav.autopilot.heading.kp", h.kp, 0.0, 100.0, "finite and in [0, 100]");
        c.within(
            "uav.autopilot.heading.max_roll_deg",
            h.max_roll_deg,
            0.0,
            80.0,
            "finite and in [0, 80] deg",
        );
    }
    if let Some(p) = &a.approach {
        check_approach(c, a, p);
    }
    for (name, g) in
        [("pitch", &a.pitch), ("roll", &a.roll), ("altitude", &a.altitude), ("airspeed", &a.airspeed)]
    {
        let at = |k: &str| format!("uav.autopilot.{name}.{k}");
        c.within(&at("kp"), g.kp, 0.0, 1e3, "finite and in [0, 1000]");
        c.within(&at("ki"), g.ki, 0.0, 1e3, "finite and in [0, 1000]");
        c.within(&at("kd"), g.kd, 0.0, 1e3, "finite and in [0, 1000]");
        if let Some(t) = g.tracking_s {
            c.within(&at("tracking_s"), t, 1e-3, 1e4, "finite and in [0.001, 1e4] s");
        }
    }
    if a.airspeed.kd != 0.0 {
        c.check("uav.autopilot.airspeed.kd", a.airspeed.kd, false, "0 (the airspeed's rate is not sensed)");
    }
    c.within("uav.autopilot.yaw_damper_s", a.yaw_damper_s, 0.0, 100.0, "finite and in [0, 100] s");
}

/// `[landing]`: its ranges, the UAV and approach it flies, the motor the tracking law drives
/// (a thrust lag, no profile), and no takeoff settings that a landing would leave unused.
fn check_landing(c: &mut Checker, cfg: &ScenarioConfig, l: &LandingConfig) {
    check_start(c, "landing.uav_start", &l.uav_start);
    let t = &l.tracking;
    c.positive_up_to("landing.tracking.natural_frequency_rad_s", t.natural_frequency_rad_s, 100.0, "rad/s");
    c.within("landing.tracking.damping_ratio", t.damping_ratio, 0.0, 10.0, "finite and in [0, 10]");
    // The cubic's Routh-Hurwitz condition: 2 zeta wn > wi, else the closed loop is unstable.
    c.check(
        "landing.tracking.integral_rate_per_s",
        t.integral_rate_per_s,
        t.integral_rate_per_s >= 0.0
            && t.integral_rate_per_s < 2.0 * t.damping_ratio * t.natural_frequency_rad_s,
        "at least 0 and below 2 damping_ratio natural_frequency_rad_s (the closed loop's stability)",
    );
    c.positive_up_to("landing.tracking.max_thrust_n", t.max_thrust_n, 1e6, "N");
    c.within("landing.tracking.start_behind_m", t.start_behind_m, 0.0, 1e4, "finite and in [0, 1e4] m");
    c.positive_up_to("landing.window_along_m", l.window_along_m, 100.0, "m");
    c.positive_up_to("landing.window_across_m", l.window_across_m, 100.0, "m");
    check_touchdown(c, l);
    let Some(u) = &cfg.uav else {
        c.check("uav", "none", false, "given with [landing]: the UAV that lands");
        return;
    };
    if u.autopilot.and_then(|a| a.approach).is_none() {
        c.check("uav.autopilot.approach", "none", false, "given with [landing]: the UAV flies its approach");
    }
    if cfg.motor.thrust_lag_s.is_none() {
        c.check(
            "motor.thrust_lag_s",
            "none",
            false,
            "given with [landing]: the tracking law drives the motor's lag",
        );
    }
    if !cfg.motor.thrust_profile.is_empty() {
        c.check(
            "motor.thrust_profile",
            format!("{} segments", cfg.motor.thrust_profile.len()),
            false,
            "empty with [landing] (the tracking law drives the motor)",
        );
    }
    if u.separation != SeparationConfig::default() {
        c.check(
            "uav.separation",
            "given",
            false,
            "absent with [landing] (a takeoff's release: unused by a landing)",
        );
    }
    if u.climb_out != ClimbOutConfig::default() {
        c.check(
            "uav.climb_out",
            "given",
            false,
            "absent with [landing] (a takeoff's verdict: unused by a landing)",
        );
    }
}

/// `[landing]`'s pads, latch, limits and brake.
fn check_touchdown(c: &mut Checker, l: &LandingConfig) {
    let p = &l.pads;
    c.positive_up_to("landing.pads.stiffness_n_m", p.stiffness_n_m, 1e8, "N/m");
    c.up_to("landing.pads.damping_n_s_m", p.damping_n_s_m, 1e6, "N s/m");
    c.within("landing.pads.friction", p.friction, 0.0, 2.0, "finite and in [0, 2]");
    c.positive_up_to("landing.pads.slip_speed_m_s", p.slip_speed_m_s, 1.0, "m/s");
    let w = &l.capture;
    c.positive_up_to("landing.capture.max_speed_m_s", w.max_speed_m_s, 100.0, "m/s");
    c.positive_up_to("landing.capture.max_sink_m_s", w.max_sink_m_s, 10.0, "m/s");
    c.positive_up_to("landing.capture.max_attitude_deg", w.max_attitude_deg, 90.0, "deg");
    c.positive_up_to("landing.capture.within_s", w.within_s, 100.0, "s");
    c.positive_up_to("landing.max_interface_load_n", l.max_interface_load_n, 1e7, "N");
    c.positive_up_to("landing.bounce_clearance_m", l.bounce_clearance_m, 1.0, "m");
    c.positive_up_to("landing.brake_thrust_n", l.brake_thrust_n, 1e6, "N");
}

/// `[uav.autopilot.approach]`: its own ranges, the loops it needs and replaces, and a flare
/// that ends shallower than the glide path (`L = h_f / (tan(gamma) - w_td / V)` positive).
fn check_approach(c: &mut Checker, a: &AutopilotConfig, p: &ApproachConfig) {
    let at = |k: &str| format!("uav.autopilot.approach.{k}");
    c.within(&at("aim_x_m"), p.aim_x_m, -1e5, 1e5, "finite and within +-1e5 m");
    c.within(&at("aim_height_m"), p.aim_height_m, 0.0, 1e3, "finite and in [0, 1000] m");
    c.within(&at("glide_deg"), p.glide_deg, 0.5, 20.0, "finite and in [0.5, 20] deg");
    c.within(&at("flare_height_m"), p.flare_height_m, 0.0, 100.0, "finite and in [0, 100] m");
    c.within(&at("touchdown_sink_m_s"), p.touchdown_sink_m_s, 0.01, 10.0, "finite and in [0.01, 10] m/s");
    c.within(&at("intercept_per_m"), p.intercept_per_m, 0.0, 10.0, "finite and in [0, 10] 1/m");
    c.within(&at("max_intercept_deg"), p.max_intercept_deg, 0.0, 90.0, "finite and in [0, 90] deg");
    c.within(&at("course_kp"), p.course_kp, 0.0, 100.0, "finite and in [0, 100]");
    c.within(&at("max_roll_deg"), p.max_roll_deg, 0.0, 80.0, "finite and in [0, 80] deg");
    if let Some(h) = a.altitude_m {
        c.check(
            "uav.autopilot.altitude_m",
            h,
            false,
            "absent with [uav.autopilot.approach] (its glide path is the altitude loop's target)",
        );
    }
    if a.heading.is_some() {
        c.check("uav.autopilot.heading", "given", false, "absent with [uav.autopilot.approach] (its localiser steers the roll loop by the course over the ground)");
    }
    let Some(v) = a.airspeed_m_s else {
        c.check(
            "uav.autopilot.airspeed_m_s",
            "none",
            false,
            "given with [uav.autopilot.approach] (the approach speed, the flare's design speed)",
        );
        return;
    };
    let (glide, sink) = (p.glide_deg.to_radians().tan(), p.touchdown_sink_m_s / v);
    if p.flare_height_m > 0.0 && v > 0.0 && glide.is_finite() && sink >= glide {
        c.check(
            &at("touchdown_sink_m_s"),
            p.touchdown_sink_m_s,
            false,
            &format!(
                "below airspeed_m_s tan(glide_deg) = {:.4} m/s, the glide path's own sink rate (a flare that ends steeper than its path cannot join it)",
                v * glide
            ),
        );
    }
}

fn check_wind(c: &mut Checker, w: &WindConfig) {
    for (k, v) in w.constant_m_s.iter().enumerate() {
        c.within(&format!("wind.constant_m_s[{k}]"), *v, -100.0, 100.0, "finite and within +-100 m/s");
    }
    let checked = c.count("wind.gusts", w.gusts.len(), 1000);
    for (i, g) in w.gusts.iter().enumerate().take(checked) {
        let p = |k: &str| format!("wind.gusts[{i}].{k}");
        c.within(&p("amplitude_m_s"), g.amplitude_m_s, -100.0, 100.0, "finite and within +-100 m/s");
        c.within(&p("start_s"), g.start_s, -1e5, 1e5, "finite and within +-1e5 s");
        c.positive_up_to(&p("duration_s"), g.duration_s, 1e5, "s");
        c.check(
            &p("axis"),
            format!("{:?}", g.axis),
            crate::models::wind::gust_direction_t(&g.axis).is_some(),
            "\"x\" (along the track), \"y\" (lateral) or \"h\" (up)",
        );
    }
    if let Some(t) = &w.turbulence {
        c.within("wind.turbulence.w20_m_s", t.w20_m_s, 0.0, 50.0, "finite and in [0, 50] m/s");
        c.positive_up_to("wind.turbulence.height_m", t.height_m, 1e4, "m");
        c.positive_up_to("wind.turbulence.airspeed_m_s", t.airspeed_m_s, 1000.0, "m/s");
        c.within(
            "wind.turbulence.max_frequency_hz",
            t.max_frequency_hz,
            1.0,
            1000.0,
            "finite and in [1, 1000] Hz",
        );
        let components = t.components;
        c.check("wind.turbulence.components", components, (4..=4096).contains(&components), "4 to 4096");
    }
}

/// Pitch, yaw, rates and velocity of a start state (roll ranges differ by scenario kind).
fn check_motion_start(
    c: &mut Checker,
    table: &str,
    [pitch, yaw]: [f64; 2],
    velocity: &[f64; 3],
    rates: &[f64; 3],
) {
    c.check(
        &format!("{table}.pitch_deg"),
        pitch,
        pitch.is_finite() && pitch.abs() < 90.0,
        "finite and in (-90, 90) deg",
    );
    c.within(&format!("{table}.yaw_deg"), yaw, -360.0, 360.0, "finite and in [-360, 360] deg");
    for (k, v) in velocity.iter().enumerate() {
        c.within(&format!("{table}.velocity_m_s[{k}]"), *v, -1000.0, 1000.0, "finite and within +-1000 m/s");
    }
    for (k, v) in rates.iter().enumerate() {
        c.within(&format!("{table}.rates_deg_s[{k}]"), *v, -3600.0, 3600.0, "finite and within +-3600 deg/s");
    }
}

impl FreeFlightConfig {
    /// Checks every field; returns all problems found.
    pub fn validate(&self) -> Result<(), ValidationError> {
        let mut c = Checker::default();
        check_free_flight(&mut c, self);
        c.into_result()
    }

    /// The `(path, allowed)` of every check this scenario's validation makes.
    pub fn checked_ranges(&self) -> Vec<(String, String)> {
        let mut c = Checker::recording();
        check_free_flight(&mut c, self);
        c.checked().to_vec()
    }
}

/// A UAV's start in the air (`[free_flight]`, `[landing] uav_start`), at `table`.
fn check_start(c: &mut Checker, table: &str, s: &FreeFlightStart) {
    let at = |k: &str| format!("{table}.{k}");
    c.within(&at("x_m"), s.x_m, -1e6, 1e6, "finite and within +-1e6 m");
    c.within(&at("y_m"), s.y_m, -1e6, 1e6, "finite and within +-1e6 m");
    c.within(&at("height_m"), s.height_m, f64::MIN_POSITIVE, 11_000.0, "finite, > 0 and <= 11000 m");
    for (k, v) in s.velocity_m_s.iter().enumerate() {
        c.within(&at(&format!("velocity_m_s[{k}]")), *v, -300.0, 300.0, "finite and within +-300 m/s");
    }
    c.within(&at("roll_deg"), s.roll_deg, -180.0, 180.0, "finite and in [-180, 180] deg");
    check_motion_start(c, table, [s.pitch_deg, s.yaw_deg], &[0.0; 3], &s.rates_deg_s);
}

/// Every problem of a free-flight scenario.
fn check_free_flight(c: &mut Checker, f: &FreeFlightConfig) {
    check_name(c, &f.name);
    check_start(c, "free_flight", &f.free_flight);
    check_uav(c, &f.uav);
    if f.uav.climb_out != ClimbOutConfig::default() {
        c.check(
            "uav.climb_out",
            "given",
            false,
            "only in a takeoff (a free flight has no release to climb out from)",
        );
    }
    check_wind(c, &f.wind);
    check_simulation(c, &f.simulation);
    c.within(
        "simulation.site_altitude_m",
        f.simulation.site_altitude_m,
        -500.0,
        11_000.0,
        "finite and in [-500, 11000] m",
    );
    check_solver(c, &f.solver, f.simulation.t_end_s);
}
