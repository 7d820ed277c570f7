//! The suspension: which levitation model carries the supports, behind one interface that
//! gives each support's vertical and lateral force and moment, and the wrench of all four.

use super::field_levitation::FieldLevitation;
use super::levitation::{Levitation, LevitationLaw};
use super::{ForceContext, ForceModel, SupportLoad, SUPPORT_COUNT};
use crate::wrench::Wrench;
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

    pub fn field(&self) -> Option<&FieldLevitation> {
        match self {
            Suspension::Field(f) => Some(f),
            Suspension::ClosedForm(_) => None,
        }
    }
}

impl ForceModel for Suspension {
    fn wrench(&self, ctx: &ForceContext) -> Wrench {
        let up_b = ctx.to_body(&Vector3::new(0.0, 0.0, -1.0));
        let right_b = ctx.to_body(&Vector3::new(0.0, 1.0, 0.0));
        let mut w = Wrench::ZERO;
        for (s, load) in ctx.supports.iter().zip(self.support_loads(ctx)) {
            w += Wrench::at_point(up_b * load.up_n + right_b * load.lateral_n, &s.point_b_m);
            if load.moment_t_n_m != Vector3::zeros() {
                w += Wrench::pure_moment(ctx.to_body(&load.moment_t_n_m));
            }
        }
        w
    }
}
