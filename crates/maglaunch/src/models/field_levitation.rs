//! Superconducting support model on the track field (paper sections 3 and 4.2;
//! docs/parameters.md section 3): Meissner repulsion and lateral centring, flux pinning with the
//! moment frozen at the field-cooling height, the aligning torque, and damping.
//!
//! Per support, with `u` its lateral offset from its rail's centre line and `g` its gap, the
//! support-averaged quantities of [`SupportFieldTable`] give (cross-section frame: y right,
//! w up):
//!
//! ```text
//!   Meissner:  F = -grad U,   U = V_eff <|B|^2> / (2 mu0)           (vertical and lateral)
//!   pinning:   F = grad (m . <B>)                                   (vertical part by default)
//!   torque:    tau = m x <B>                                        (aligns m with the field)
//!   damping:   F_w -= c_v dg/dt,   F_y -= c_y du/dt
//! ```
//!
//! The frozen moment `m` is fixed in the superconductor, along the support's vertical axis
//! (it turns with the cart, so the torque grows with roll). Its size follows the frozen-image
//! law: `|m| = m_ref <B_w>(0, d_FC + offset) / <B_w>(0, d_ref + offset)`, with
//! `m_ref = 0.262 A m^2` at `d_ref = 3 mm` (5.4 N / 20.6 T/m, paper section 3); it points along
//! the field at the cooling position, which makes pinning attract. Zero-field cooling: `m = 0`.
//!
//! `lateral_pinning = "reduced"` (the default) keeps only the vertical component of the
//! pinning force, as the paper's 0.45 s lateral period implies, but keeps the whole aligning
//! torque `m x <B>`. That pair derives from no potential: the force is `grad(m . B)` without
//! its lateral part while the torque is the full `m x B`, so around a closed path in (y, roll)
//! the loads do net work and an undamped reduced cart does not conserve energy (measured in
//! `tests/field_model.rs`: its total energy wanders by about 1 % of the motion's over 1 s
//! where the full model holds it to 1e-6). `lateral_pinning = "full"` adds
//! `F_y = d(m . B)/du`: the frozen dipole's whole potential `-m . B`, conservative, with real
//! field-cooled maglev's strong guidance (~1,200 N/m per support at 2.9 mm against ~85 N/m of
//! Meissner centring: a ~0.12 s lateral period instead of 0.45 s). Its derailment limits are
//! where Meissner *and* lateral pinning together stop centring a support
//! ([`SupportFieldTable::lateral_limits_with_pinning`]), not the Meissner-only `u_b` of the
//! reduced model.
//!
//! Frames: forces are applied at the support bottom, in track axes (vertical and lateral);
//! the torque is a pure moment. Validity: gaps and offsets inside the table (a support that
//! leaves it stops the run with an error); rigid, reversible superconductor.
//!
//! WARNING: an ideal-diamagnet plus frozen-dipole model with an *effective* rail fitted to the
//! paper's numbers. No hysteresis, no flux creep, no field of the other rail (1-2 % of B,
//! left out as in the fit), and the vertical-only pinning default is a reproduction choice.

use super::{ForceContext, SupportLoad, SUPPORT_COUNT};
use crate::magnetics::support_table::{LateralLimits, SupportFieldTable};
use nalgebra::Vector3;
use std::sync::Arc;

#[derive(Debug, Clone, PartialEq)]
pub struct FieldLevitation {
    pub table: Arc<SupportFieldTable>,
    /// Frozen moment along the support's up axis, A m^2 (negative: pointing down).
    pub moment_up_a_m2: f64,
    pub lateral_pinning: bool,
    pub vertical_damping_n_s_m: f64,
    pub lateral_damping_n_s_m: f64,
    /// Where a support derails: Meissner-only limits for the reduced model, Meissner plus
    /// lateral pinning for the full one ([`FieldLevitation::derailment_limits`]).
    pub lateral_limits: LateralLimits,
}

impl FieldLevitation {
    /// Loads of the four supports. Outside the table a support gets no load (the run's
    /// event for leaving the table stops it at the boundary).
    pub fn support_loads(&self, ctx: &ForceContext) -> [SupportLoad; SUPPORT_COUNT] {
        let m_t = ctx.rot_b_to_t * Vector3::new(0.0, 0.0, -self.moment_up_a_m2);
        let (m_lat, m_up) = (m_t.y, -m_t.z);
        std::array::from_fn(|i| {
            let k = &ctx.supports[i];
            let Some(f) = self.table.eval(k.offset_m, k.gap_m) else { return SupportLoad::default() };
            let pin_up = m_lat * f.dby_dg_t_m + m_up * f.dbw_dg_t_m;
            let pin_lat = if self.lateral_pinning { m_lat * f.dby_du_t_m + m_up * f.dbw_du_t_m } else { 0.0 };
            let b_t = Vector3::new(0.0, f.by_t, -f.bw_t);
            SupportLoad {
                up_n: -f.denergy_dg_n + pin_up - self.vertical_damping_n_s_m * k.gap_rate_m_s,
                lateral_n: -f.denergy_du_n + pin_lat - self.lateral_damping_n_s_m * k.lateral_rate_m_s,
                moment_t_n_m: m_t.cross(&b_t),
            }
        })
    }

    /// The derailment limits that go with the pinning model.
    pub fn derailment_limits(
        table: &SupportFieldTable,
        moment_up_a_m2: f64,
        lateral_pinning: bool,
    ) -> LateralLimits {
        if lateral_pinning {
            table.lateral_limits_with_pinning(moment_up_a_m2)
        } else {
            table.meissner_lateral_limits()
        }
    }

    /// Vertical force of one centred, level, still support at gap `g` (Meissner + pinning).
    pub fn vertical_force_n(&self, g_m: f64) -> Option<f64> {
        let f = self.table.eval(0.0, g_m)?;
        Some(-f.denergy_dg_n + self.moment_up_a_m2 * f.dbw_dg_t_m)
    }
}
