//! The unit of every numeric scenario field, declared: what a batch's input column is
//! labelled with (`runs.parquet`'s Arrow field metadata, the report's axes). Never guessed
//! from a name's suffix (`stiffness_n_m` is N/m, not "N m"). A model configured by a section
//! (`[motor]`, `[magnetic_drag]`, ...) declares its keys' units in its file
//! ([`Section::UNITS`](crate::models::registry::Section::UNITS)).
//!
//! Paths as a batch gives them, with `*` for an array index (`motor.thrust_profile.*.thrust_n`).
//! `"1"` marks a dimensionless quantity (a ratio, a coefficient, a tolerance), `""` a field
//! that is not a quantity (a seed, a count) or whose unit is another field's (the bounds of a
//! dispersion, of an envelope, the absolute tolerance over states of several units).
//! `tests/units.rs` checks that every numeric field of every preset is declared here.

use crate::models::cart_models::CartModels;
use crate::models::registry::unit_in;

/// `(path pattern, unit)` for every numeric field of the scenario types.
const DECLARED: &[(&str, &str)] = &[
    ("cart.com.height_m", "m"),
    ("cart.com.x_m", "m"),
    ("cart.com.y_m", "m"),
    ("cart.half_gauge_m", "m"),
    ("cart.half_wheelbase_m", "m"),
    ("cart.inertia_kg_m2.xx", "kg m^2"),
    ("cart.inertia_kg_m2.xy", "kg m^2"),
    ("cart.inertia_kg_m2.xz", "kg m^2"),
    ("cart.inertia_kg_m2.yy", "kg m^2"),
    ("cart.inertia_kg_m2.yz", "kg m^2"),
    ("cart.inertia_kg_m2.zz", "kg m^2"),
    ("cart.mass_kg", "kg"),
    ("envelope.hi", ""),
    ("envelope.lo", ""),
    ("envelope.paper_limit", ""),
    ("free_flight.height_m", "m"),
    ("free_flight.pitch_deg", "deg"),
    ("free_flight.rates_deg_s.*", "deg/s"),
    ("free_flight.roll_deg", "deg"),
    ("free_flight.velocity_m_s.*", "m/s"),
    ("free_flight.x_m", "m"),
    ("free_flight.y_m", "m"),
    ("free_flight.yaw_deg", "deg"),
    ("initial.height_m", "m"),
    ("initial.lateral_offset_m", "m"),
    ("initial.pitch_deg", "deg"),
    ("initial.rates_deg_s.*", "deg/s"),
    ("initial.roll_deg", "deg"),
    ("initial.velocity_m_s.*", "m/s"),
    ("initial.x_m", "m"),
    ("initial.yaw_deg", "deg"),
    ("levitation.damping_n_s_m", "N s/m"),
    ("levitation.damping_ratio", "1"),
    ("levitation.decay_length_m", "m"),
    ("levitation.f0_n", "N"),
    ("levitation.field.frozen_moment_a_m2", "A m^2"),
    ("levitation.field.meissner_volume_m3", "m^3"),
    ("levitation.field.moment_reference_cooling_height_m", "m"),
    ("levitation.field.plane_height_m", "m"),
    ("levitation.field.support_width_m", "m"),
    ("levitation.field.table_g_max_m", "m"),
    ("levitation.field.table_g_min_m", "m"),
    ("levitation.field.table_step_m", "m"),
    ("levitation.field.table_u_max_m", "m"),
    ("levitation.field_cooling_height_m", "m"),
    ("levitation.image_offset_m", "m"),
    ("levitation.lateral_damping_n_s_m", "N s/m"),
    ("montecarlo.dispersion.*.integer.hi", ""),
    ("montecarlo.dispersion.*.integer.lo", ""),
    ("montecarlo.dispersion.*.normal.hi", ""),
    ("montecarlo.dispersion.*.normal.lo", ""),
    ("montecarlo.dispersion.*.normal.mean", ""),
    ("montecarlo.dispersion.*.normal.sd", ""),
    ("montecarlo.dispersion.*.triangular.hi", ""),
    ("montecarlo.dispersion.*.triangular.lo", ""),
    ("montecarlo.dispersion.*.triangular.mode", ""),
    ("montecarlo.dispersion.*.uniform.hi", ""),
    ("montecarlo.dispersion.*.uniform.lo", ""),
    ("montecarlo.runs", ""),
    ("montecarlo.seed", ""),
    ("simulation.gravity_m_s2", "m/s^2"),
    ("simulation.max_rows", ""),
    ("simulation.output_rate_hz", "Hz"),
    ("simulation.site_altitude_m", "m"),
    ("simulation.t_end_s", "s"),
    ("solver.atol", ""),
    ("solver.max_step_s", "s"),
    ("solver.max_steps", ""),
    ("solver.rtol", "1"),
    ("track.contact_clearance_m", "m"),
    ("track.contact_damping_n_s_m", "N s/m"),
    ("track.contact_stiffness_n_m", "N/m"),
    ("track.irregularity.joint_depth_m", "m"),
    ("track.irregularity.joint_pitch_m", "m"),
    ("track.irregularity.joint_width_m", "m"),
    ("track.irregularity.lateral_psd_m3", "m^3"),
    ("track.irregularity.seed", ""),
    ("track.irregularity.vertical_psd_m3", "m^3"),
    ("track.irregularity.wavelength_max_m", "m"),
    ("track.irregularity.wavelength_min_m", "m"),
    ("track.length_m", "m"),
    ("track.lift_off_gap_m", "m"),
    ("track.rail_half_spacing_m", "m"),
    ("uav.aero.cd0", "1"),
    ("uav.aero.cd_de2", "1/rad^2"),
    ("uav.aero.chord_m", "m"),
    ("uav.aero.cl0", "1"),
    ("uav.aero.cl_alpha", "1/rad"),
    ("uav.aero.cl_beta", "1/rad"),
    ("uav.aero.cl_da", "1/rad"),
    ("uav.aero.cl_de", "1/rad"),
    ("uav.aero.cl_p", "1/rad"),
    ("uav.aero.cl_q", "1/rad"),
    ("uav.aero.cl_r", "1/rad"),
    ("uav.aero.cm0", "1"),
    ("uav.aero.cm_alpha", "1/rad"),
    ("uav.aero.cm_de", "1/rad"),
    ("uav.aero.cm_q", "1/rad"),
    ("uav.aero.cn_beta", "1/rad"),
    ("uav.aero.cn_da", "1/rad"),
    ("uav.aero.cn_p", "1/rad"),
    ("uav.aero.cn_r", "1/rad"),
    ("uav.aero.cy_beta", "1/rad"),
    ("uav.aero.k_induced", "1"),
    ("uav.aero.span_m", "m"),
    ("uav.aero.stall_alpha_rad", "rad"),
    ("uav.aero.stall_blend_per_rad", "1/rad"),
    ("uav.aero.wing_area_m2", "m^2"),
    ("uav.aileron_deg", "deg"),
    ("uav.elevator_deg", "deg"),
    ("uav.inertia_kg_m2.xx", "kg m^2"),
    ("uav.inertia_kg_m2.xy", "kg m^2"),
    ("uav.inertia_kg_m2.xz", "kg m^2"),
    ("uav.inertia_kg_m2.yy", "kg m^2"),
    ("uav.inertia_kg_m2.yz", "kg m^2"),
    ("uav.inertia_kg_m2.zz", "kg m^2"),
    ("uav.mass_kg", "kg"),
    ("uav.mount.incidence_deg", "deg"),
    ("uav.mount.latch_force_n", "N"),
    ("uav.mount.position.height_m", "m"),
    ("uav.mount.position.x_m", "m"),
    ("uav.mount.position.y_m", "m"),
    ("uav.rudder_deg", "deg"),
    ("uav.separation.airspeed_m_s", "m/s"),
    ("uav.separation.brake_thrust_n", "N"),
    ("uav.separation.catapult_peak_g", "g"),
    ("uav.separation.track_length_m", "m"),
    ("uav.thrust_n", "N"),
    ("wind.constant_m_s.*", "m/s"),
    ("wind.gusts.*.amplitude_m_s", "m/s"),
    ("wind.gusts.*.duration_s", "s"),
    ("wind.gusts.*.start_s", "s"),
    ("wind.turbulence.airspeed_m_s", "m/s"),
    ("wind.turbulence.components", ""),
    ("wind.turbulence.height_m", "m"),
    ("wind.turbulence.max_frequency_hz", "Hz"),
    ("wind.turbulence.seed", ""),
    ("wind.turbulence.w20_m_s", "m/s"),
];

/// The declared unit of the scenario field at `path` (`"1"` dimensionless, `""` not a
/// quantity), or `None` if no field is declared there.
pub fn unit_of(path: &str) -> Option<&'static str> {
    unit_in(DECLARED, path).or_else(|| CartModels::section_unit(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_units_are_the_declared_ones_not_the_suffix_guesses() {
        // The two that the old suffix rule got wrong ("N m" and "m").
        assert_eq!(unit_of("stator.stiffness_n_m"), Some("N/m"));
        assert_eq!(unit_of("stator.damping_n_s_m"), Some("N s/m"));
        assert_eq!(unit_of("motor.thrust_profile.3.thrust_n"), Some("N"));
        assert_eq!(unit_of("wind.constant_m_s.2"), Some("m/s"));
        assert_eq!(unit_of("magnetic_drag.c_n_s_m"), Some("N s/m"));
        // An index where a key belongs, a key past a leaf, an unknown key: undeclared.
        assert_eq!(unit_of("motor.thrust_profile.x.thrust_n"), None);
        assert_eq!(unit_of("cart.mass_kg.extra"), None);
        assert_eq!(unit_of("cart.mass_kgg"), None);
    }
}
