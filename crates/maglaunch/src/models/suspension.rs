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
    /// the weight compares with; `None` where the range is empty or the model gives no force.
    ///
    /// The closed-form law `f0 (e^{-g/l} - e^{-(g+z0)/2l})` has one stationary point, where
    /// its derivative's two terms balance, and it is a minimum (the pinning term decays more
    /// slowly): its greatest value on an interval is at an end. The field model's table is
    /// sampled every 0.05 mm (its forces vary over millimetres).
    pub fn greatest_centred_lift_n(&self, from_gap_m: f64) -> Option<f64> {
        let finite_max = |forces: &mut dyn Iterator<Item = Option<f64>>| {
            forces.flatten().filter(|f| f.is_finite()).reduce(f64::max)
        };
        match self {
            Suspension::ClosedForm(l) => {
                let (lo, hi) = (from_gap_m.max(0.0), 0.1);
                if lo.is_nan() || lo >= hi {
                    return None;
                }
                finite_max(&mut [lo, hi].into_iter().map(|g| Some(l.law.force_n(g))))
            }
            Suspension::Field(f) => {
                let (_, _, g_lo, g_hi) = f.table.range_m();
                let (lo, hi) = (from_gap_m.max(g_lo), g_hi);
                if lo.is_nan() || hi.is_nan() || lo >= hi {
                    return None;
                }
                let samples = ((hi - lo) / 5e-5).ceil().clamp(1.0, 1e5) as usize;
                let gap = |i: usize| lo + (hi - lo) * i as f64 / samples as f64;
                finite_max(&mut (0..=samples).map(|i| f.vertical_force_n(gap(i))))
            }
        }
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
    #[inline(always)]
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_the_closed_form_lift_is_greatest_at_an_end_of_its_interval() {
        // Field cooled (its one stationary point, a minimum, at g* = 2 l ln 2 + z0 = 9.7 mm
        // here) and zero-field cooled: a dense scan never beats the ends' greater value.
        for image in [Some(0.0052), None] {
            let law = LevitationLaw { f0_n: 28.42, decay_length_m: 0.003131, image_distance_m: image };
            let s = Suspension::ClosedForm(Levitation { law, damping_n_s_m: 0.0 });
            for from in [0.0, 0.004, 0.02] {
                let greatest = s.greatest_centred_lift_n(from).unwrap();
                let scanned = (0..=100_000)
                    .map(|i| law.force_n(from + (0.1 - from) * i as f64 / 1e5))
                    .fold(f64::NEG_INFINITY, f64::max);
                assert!(
                    (greatest - scanned).abs() <= 1e-12 * scanned.abs().max(1.0),
                    "{image:?} {from}: {greatest} vs {scanned}"
                );
            }
        }
        let law = LevitationLaw { f0_n: 28.42, decay_length_m: 0.003131, image_distance_m: None };
        let s = Suspension::ClosedForm(Levitation { law, damping_n_s_m: 0.0 });
        assert_eq!(s.greatest_centred_lift_n(0.2), None, "an empty interval has no lift");
    }
}
