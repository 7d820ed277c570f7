//! The cart's models: the one list. Its order is the order of evaluation (JSBSim-style,
//! documented so that outputs are reproducible): gravity, levitation, rail contact, motor,
//! aerodynamic drag, stator guide, lateral stabiliser, the mounted UAV's aerodynamics while
//! it rides the cart, magnetic drag. The states the models own follow the body's 13 in the
//! same order (the motor's lag, then the stabiliser's two forces, then any later model's).
//!
//! A new model is its file (a [`ForceModel`], and a [`Section`](super::registry::Section)
//! for its `[section]`) and one line `name: section Option<Type>,` below, at its place in the
//! order: the registry ([`cart_models!`](crate::cart_models)) does the rest (see
//! `docs/architecture.md`). The paper's own sections (`[motor]`, `[aero]`, `[stator]`,
//! `[stabiliser]`) are `held(key)` entries: their models' files carry their types,
//! validation and build the same way, while the scenario's struct keeps them at their fixed
//! places. The plain entries are assembled by `scenario::build` from several sections.

use super::aero::CartDrag;
use super::contact::RailContact;
use super::gravity::Gravity;
use super::magnetic_drag::MagneticDrag;
use super::motor::Motor;
use super::payload::MountedUav;
use super::stabiliser::LateralStabiliser;
use super::stator::StatorGuide;
use super::suspension::Suspension;
use super::wind::WindField;
use super::{ForceContext, ForceModel, LoadSum, ObservedLoads};

crate::cart_models! {
    inputs {
        /// The wind the models see (through the context), not a force model.
        wind: WindField,
    }
    models {
        gravity: Gravity,
        levitation: Suspension,
        contact: RailContact,
        motor: held(motor) Motor,
        drag: held(aero) CartDrag,
        stator: held(stator) StatorGuide,
        /// Active lateral stabilisation (two lateral actuators with states of their own).
        stabiliser: held(stabiliser) Option<LateralStabiliser>,
        /// The UAV's aerodynamics while it rides the cart (takeoffs).
        payload: Option<MountedUav>,
        /// `[magnetic_drag]`: eddy-current drag along the track.
        magnetic_drag: section Option<MagneticDrag>,
    }
}
