//! The suspension: which levitation model carries the supports, behind one interface that
//! gives each support's vertical and lateral force and moment, and the wrench of all four.

use super::field_levitation::FieldLevitation;
use super::levitation::{Levitation, LevitationLaw};
use super::{ForceContext, ForceModel, LoadSum, ObservedLoads, SupportLoad, SUPPORT_COUNT};
use nalgebra::Vector3;

#[derive(Debug, Clone, PartialEq)]
pub enum Suspension {
    /// The closed-form vertical law (fast default; no lateral force).
    ClosedForm(Levitation),
    /// The field-based support model (lateral forces, pinning, torque).
    Field(FieldLevitation),
}

impl Suspension {
    #[inline]
    pub fn support_loads(&self, ctx: &ForceContext) -> [SupportLoad; SUPPORT_COUNT] {
        match self {
            Suspension::ClosedForm(l) => {
                let up = l.support_forces_n(ctx);
                std::array::from_fn(|i| SupportLoad { up_n: up[i], ..Default::default() })
            }
            Suspension::Field(f) => f.support_loads(ctx),
        }
    }

    /// The closed-form law, when that is the model.
    pub fn closed_form_law(&self) -> Option<&LevitationLaw> {
        self.closed_form().map(|l| &l.law)
    }

    /// The closed-form model (law and damping), when that is the model.
    pub fn closed_form(&self) -> Option<&Levitation> {
        match self {
            Suspension::ClosedForm(l) => Some(l),
            Suspension::Field(_) => None,
        }
    }

    /// The greatest upward force of one support centred over its rail at a gap in
    /// `[from_gap_m, 0.1 m]` (the field model: within its table), N: what a static check of
    /// the weight compares with. Sampled every 0.05 mm (the laws vary over millimetres);
    /// `None` where the range is empty or the model gives no force there.
    pub fn greatest_centred_lift_n(&self, from_gap_m: f64) -> Option<f64> {
        let (lo, hi) = match self {
            Suspension::ClosedForm(_) => (from_gap_m.max(0.0), 0.1),
            Suspension::Field(f) => {
                let (_, _, g_lo, g_hi) = f.table.range_m();
                (from_gap_m.max(g_lo), g_hi)
            }
        };
        if lo.is_nan() || hi.is_nan() || lo >= hi {
            return None;
        }
        let samples = ((hi - lo) / 5e-5).ceil().clamp(1.0, 1e5) as usize;
        let force = |g: f64| match self {
            Suspension::ClosedForm(l) => Some(l.law.force_n(g)),
            Suspension::Field(f) => f.vertical_force_n(g),
        };
        (0..=samples)
            .filter_map(|i| force(lo + (hi - lo) * i as f64 / samples as f64))
            .filter(|f| f.is_finite())
            .reduce(f64::max)
    }

    pub fn field(&self) -> Option<&FieldLevitation> {
        match self {
            Suspension::Field(f) => Some(f),
            Suspension::ClosedForm(_) => None,
        }
    }
}

impl Suspension {
    /// Adds the four supports' load to `sum` and returns each support's (for the outputs).
    #[inline]
    pub fn accumulate_loads(&self, ctx: &ForceContext, sum: &mut LoadSum) -> [SupportLoad; SUPPORT_COUNT] {
        let loads = self.support_loads(ctx);
        for (s, load) in ctx.supports.iter().zip(&loads) {
            add_support_load(sum, &s.arm_t_m, load);
        }
        loads
    }
}

/// One support's load in track axes: `F_T = (0, F_lat, -F_up)`, `M_T = r_T x F + M_support`.
#[inline]
fn add_support_load(sum: &mut LoadSum, arm_t: &Vector3<f64>, load: &SupportLoad) {
    sum.add_track_force(Vector3::new(0.0, load.lateral_n, -load.up_n), arm_t);
    sum.moment_t_n_m += load.moment_t_n_m;
}

impl ForceModel for Suspension {
    const NAME: &'static str = "levitation";

    /// The outputs' path: every support's load recorded.
    #[inline]
    fn accumulate_observed(&self, ctx: &ForceContext, sum: &mut LoadSum, parts: &mut ObservedLoads) {
        parts.supports = self.accumulate_loads(ctx, sum);
    }

    /// The right-hand side's path: the closed-form law's forces are vertical, so its cross
    /// products are written out (no multiplications by zero components, no load records).
    #[inline]
    fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum) {
        match self {
            Suspension::ClosedForm(l) => {
                for (s, up) in ctx.supports.iter().zip(l.support_forces_n(ctx)) {
                    sum.force_t_n.z -= up;
                    sum.moment_t_n_m.x -= s.arm_t_m.y * up;
                    sum.moment_t_n_m.y += s.arm_t_m.x * up;
                }
            }
            Suspension::Field(f) => {
                for (s, load) in ctx.supports.iter().zip(&f.support_loads(ctx)) {
                    add_support_load(sum, &s.arm_t_m, load);
                }
            }
        }
    }
}
