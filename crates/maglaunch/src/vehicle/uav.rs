//! The UAV: a rigid body (reference point at its CoM) with the aerodynamic model of
//! `models::uav_aero`, its control deflections as mounted, and a constant thrust or a
//! throttled propeller along the body x axis (the paper's takeoffs are unpowered).

use crate::body::MassProperties;
use crate::models::uav_aero::{AeroCoefficients, Controls};
use crate::models::uav_thrust::Propeller;
use nalgebra::{Matrix3, Vector3};

#[derive(Debug, Clone, PartialEq)]
pub struct Uav {
    /// Mass properties about the CoM (the UAV's reference point).
    pub mass: MassProperties,
    pub aero: AeroCoefficients,
    pub controls: Controls,
    /// Constant thrust along body x (without a propeller).
    pub thrust_n: f64,
    pub propeller: Option<Propeller>,
    /// The throttle held while mounted, and in flight without an autopilot (0-1).
    pub throttle: f64,
}

impl Uav {
    /// The Bullit of the paper's Table 1: 1.27 kg; Ixx 0.0184, Iyy 0.0367, Izz 0.0550,
    /// Izx -0.00021 kg m^2 (product of inertia, so the tensor entry is +0.00021).
    pub fn bullit() -> Self {
        let ixz = -0.00021;
        let inertia = Matrix3::new(0.0184, 0.0, -ixz, 0.0, 0.0367, 0.0, -ixz, 0.0, 0.0550);
        let mass = MassProperties::new(1.27, Vector3::zeros(), inertia)
            .expect("Table 1 inertia is positive definite");
        Self {
            mass,
            aero: AeroCoefficients::bullit(),
            controls: Controls::default(),
            thrust_n: 0.0,
            propeller: None,
            throttle: 0.0,
        }
    }
}
