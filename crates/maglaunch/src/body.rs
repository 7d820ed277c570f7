//! Rigid-body dynamics about a reference point that is not the centre of mass (paper Eqs. 1-6).
//!
//! State (13 numbers): position of the reference point O in the track frame T, `r` (m);
//! attitude quaternion B -> T, `q = [w, x, y, z]`; velocity of O relative to T in body axes,
//! `v` (m/s); body rates `w` (rad/s). T is treated as inertial (flat, non-rotating Earth).
//!
//! Newton-Euler about O, with `r_g` the CoM position from O in B, `J` the inertia about O:
//!
//! ```text
//!   m (a + eps x r_g + w x (w x r_g)) = F                      a = v' + w x v
//!   J eps + w x (J w) + m r_g x a     = M_O
//!   r' = R(q) v,   q' = 1/2 q (x) (0, w),   w' = eps
//! ```
//!
//! This is the paper's Eq. 1 with the *standard* signs of the velocity-product terms. As
//! printed, Eq. 1 reverses them, which makes a torque-free tumbling body gain energy
//! (parameters.md section 1); the NASA tumbling-brick check-case and the invariant tests catch
//! that. The equations are solved about the CoM, where they decouple (the 6x6 mass matrix
//! `[[m I, -m s(r_g)], [m s(r_g), J]]` about O becomes block-diagonal):
//!
//! ```text
//!   J_G eps = (M_O - r_g x F) - w x (J_G w),   a = F/m - eps x r_g - w x (w x r_g),   v' = a - w x v
//! ```
//!
//! with `J_G^-1` and `1/m` computed once when the body is built.
//!
//! Units SI; all vectors in body axes unless named `_t`.

use crate::frames::{attitude_from_components, quaternion_rate};
use crate::wrench::Wrench;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Length of the rigid-body state vector.
pub const BODY_STATE_LEN: usize = 13;

/// Mass, CoM position and inertia of one rigid body, with the inverse of its inertia about the CoM.
#[derive(Debug, Clone, PartialEq)]
pub struct MassProperties {
    pub mass_kg: f64,
    /// CoM position relative to the reference point O, body axes.
    pub com_b_m: Vector3<f64>,
    /// Inertia tensor about the CoM, body axes.
    pub inertia_com_kg_m2: Matrix3<f64>,
    /// Inertia tensor about O (parallel-axis shift of the above).
    pub inertia_ref_kg_m2: Matrix3<f64>,
    inertia_com_inv: Matrix3<f64>,
    inv_mass_per_kg: f64,
}

/// Why mass properties cannot make a rigid body.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("mass properties are singular (mass {mass_kg} kg): the 6x6 mass matrix has no inverse")]
pub struct SingularMass {
    pub mass_kg: f64,
}

impl MassProperties {
    pub fn new(
        mass_kg: f64,
        com_b_m: Vector3<f64>,
        inertia_com_kg_m2: Matrix3<f64>,
    ) -> Result<Self, SingularMass> {
        let r = com_b_m;
        let shift = mass_kg * (Matrix3::identity() * r.dot(&r) - r * r.transpose());
        let j_ref = inertia_com_kg_m2 + shift;
        // The 6x6 mass matrix `[[m I, -m s(r_g)], [m s(r_g), J_O]]` has determinant
        // `m^3 det(J_G)`: it is regular exactly when the mass is and the inertia about the CoM is.
        if !(mass_kg.is_finite() && mass_kg > 0.0) {
            return Err(SingularMass { mass_kg });
        }
        let inertia_com_inv = inertia_com_kg_m2.try_inverse().ok_or(SingularMass { mass_kg })?;
        Ok(Self {
            mass_kg,
            com_b_m,
            inertia_com_kg_m2,
            inertia_ref_kg_m2: j_ref,
            inertia_com_inv,
            inv_mass_per_kg: 1.0 / mass_kg,
        })
    }

    /// Body-frame accelerations `(v', w')` under the wrench `w` about O.
    #[inline(always)]
    pub fn accelerations(
        &self,
        v_b: &Vector3<f64>,
        w_b: &Vector3<f64>,
        load: &Wrench,
    ) -> (Vector3<f64>, Vector3<f64>) {
        // About the CoM, where the mass matrix is block-diagonal: `J_G eps = M_G - w x J_G w`
        // with `M_G = M_O - r_g x F`, then `a = F/m - eps x r_g - w x (w x r_g)` and
        // `v' = a - w x v` (the same equations as the 6x6 form above, a third less work).
        let r = &self.com_b_m;
        let f = &load.force_n;
        let moment_g = load.moment_n_m - r.cross(f);
        let eps = self.inertia_com_inv * (moment_g - w_b.cross(&(self.inertia_com_kg_m2 * w_b)));
        let a = f * self.inv_mass_per_kg - eps.cross(r) - w_b.cross(&w_b.cross(r));
        (a - w_b.cross(v_b), eps)
    }
}

/// The 13-number rigid-body state, unpacked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    pub position_t_m: Vector3<f64>,
    pub attitude: UnitQuaternion<f64>,
    pub velocity_b_m_s: Vector3<f64>,
    pub omega_b_rad_s: Vector3<f64>,
}

impl BodyState {
    /// Reads a state slice of length [`BODY_STATE_LEN`] (quaternion renormalised).
    // Always inlined: the library's build left it a call in every RHS and event evaluation,
    // which cost the integrations about 2 % (callgrind).
    #[inline(always)]
    pub fn from_slice(y: &[f64]) -> Self {
        Self {
            position_t_m: Vector3::new(y[0], y[1], y[2]),
            attitude: attitude_from_components(&y[3..7]),
            velocity_b_m_s: Vector3::new(y[7], y[8], y[9]),
            omega_b_rad_s: Vector3::new(y[10], y[11], y[12]),
        }
    }

    pub fn write(&self, y: &mut [f64]) {
        let q = self.attitude.quaternion();
        y[..3].copy_from_slice(self.position_t_m.as_slice());
        y[3..7].copy_from_slice(&[q.w, q.i, q.j, q.k]);
        y[7..10].copy_from_slice(self.velocity_b_m_s.as_slice());
        y[10..13].copy_from_slice(self.omega_b_rad_s.as_slice());
    }

    /// Velocity of O in track axes.
    pub fn velocity_t_m_s(&self) -> Vector3<f64> {
        self.attitude * self.velocity_b_m_s
    }
}

/// Writes the state derivative: kinematics (Eqs. 4-6, with `velocity_t` the reference point's
/// velocity in track axes, `R v_B`, which the caller has) and the accelerations.
#[inline]
pub fn state_derivative(
    y: &[f64],
    s: &BodyState,
    velocity_t: &Vector3<f64>,
    acc: (Vector3<f64>, Vector3<f64>),
    dy: &mut [f64],
) {
    dy[..3].copy_from_slice(velocity_t.as_slice());
    dy[3..7].copy_from_slice(&quaternion_rate(&y[3..7], &s.omega_b_rad_s));
    dy[7..10].copy_from_slice(acc.0.as_slice());
    dy[10..13].copy_from_slice(acc.1.as_slice());
}

/// Kinetic energy `1/2 m |v_g|^2 + 1/2 w.J_g w` (J about the CoM).
pub fn kinetic_energy_j(mp: &MassProperties, s: &BodyState) -> f64 {
    let v_g = s.velocity_b_m_s + s.omega_b_rad_s.cross(&mp.com_b_m);
    0.5 * mp.mass_kg * v_g.norm_squared()
        + 0.5 * s.omega_b_rad_s.dot(&(mp.inertia_com_kg_m2 * s.omega_b_rad_s))
}

/// Angular momentum about the CoM in track axes (conserved when no moment acts about it).
pub fn angular_momentum_t(mp: &MassProperties, s: &BodyState) -> Vector3<f64> {
    s.attitude * (mp.inertia_com_kg_m2 * s.omega_b_rad_s)
}

/// A rigid body under uniform gravity only (acting at the CoM): torque-free about the CoM.
/// The reference problem for the NASA tumbling-brick check-case and the invariant tests.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeBody {
    pub mass: MassProperties,
    /// Gravity along +z of the inertial frame, m/s^2.
    pub gravity_m_s2: f64,
}

impl maglaunch_ode::OdeSystem<BODY_STATE_LEN> for FreeBody {
    fn rhs(&self, _t_s: f64, y: &[f64; BODY_STATE_LEN], dydt: &mut [f64; BODY_STATE_LEN]) {
        let s = BodyState::from_slice(y);
        let weight_t = Vector3::new(0.0, 0.0, self.mass.mass_kg * self.gravity_m_s2);
        let load = Wrench::at_point(s.attitude.inverse() * weight_t, &self.mass.com_b_m);
        let acc = self.mass.accelerations(&s.velocity_b_m_s, &s.omega_b_rad_s, &load);
        state_derivative(y, &s, &s.velocity_t_m_s(), acc, dydt);
    }
}
