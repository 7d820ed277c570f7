//! Aerodynamics of a fixed-wing UAV from a coefficient set (parameters.md section 4 for the
//! Bullit; the paper's ref. [18] model is not available).
//!
//! Body axes (x forward, y right, z down), moments about the CoM. With the air-relative
//! velocity `V_a = (u, v, w)` in body axes, `alpha = atan2(w, u)`, `beta = asin(v / |V_a|)`,
//! non-dimensional rates `p^ = p b / 2V`, `q^ = q c / 2V`, `r^ = r b / 2V`:
//!
//! ```text
//!   CL = (1 - s) (CL0 + CLa a + CLq q^ + CLde de) + s 2 sign(a) sin^2 a cos a
//!   s  = [1 + e^(-M (a - a0)) + e^(M (a + a0))] / {[1 + e^(-M (a - a0))] [1 + e^(M (a + a0))]}
//!   CD = CD0 + k CL^2 + CDde2 de^2          CY = CYb b + CYdr dr
//!   Cm = Cm0 + Cma a + Cmq q^ + Cmde de
//!   Cl = Clb b + Clp p^ + Clr r^ + Clda da + Cldr dr
//!   Cn = Cnb b + Cnp p^ + Cnr r^ + Cnda da + Cndr dr
//!   F  = qbar S (-CD V^ + CL l^ + CY y^),   l^ = (sin a, 0, -cos a)
//!   M  = qbar S (b Cl, c Cm, b Cn)
//! ```
//!
//! The stall blend is Beard & McLain's sigmoid (Small Unmanned Aircraft, 2012, eq. 4.10):
//! `a0` the stall angle, `M` the blend rate. Control deflections in radians (elevator up
//! negative-pitch convention: positive `de` trailing edge down; rudder `dr` positive for a
//! positive yawing moment through `Cndr`).
//!
//! WARNING: coefficients are engineering estimates (vortex lattice, strip theory, DATCOM
//! style), not measurements; no propeller slipstream, no ground effect, linear beyond the
//! blend only as a flat plate.

use super::atmosphere::isa_density_kg_m3;
use super::{ForceContext, ForceModel, LoadSum};
use crate::numerics::{self, exp_lanes};
use crate::wrench::Wrench;
use nalgebra::Vector3;

/// The coefficient set and the reference geometry; in a scenario, `[uav.aero]` with these
/// keys (any left out keep the Bullit's value).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct AeroCoefficients {
    /// Reference wing area S: the area all force and moment coefficients are referred to.
    /// Paper Table 1.
    pub wing_area_m2: f64,
    /// Wing span b: reference length of the rolling and yawing moments and of the
    /// non-dimensional roll and yaw rates p b / 2V and r b / 2V. Paper Table 1.
    pub span_m: f64,
    /// Mean aerodynamic chord c: reference length of the pitching moment and of the
    /// non-dimensional pitch rate q c / 2V. Paper Table 1 (MAC).
    pub chord_m: f64,
    /// Lift coefficient at zero angle of attack, pitch rate and elevator (CL0).
    /// docs/parameters.md section 4.
    pub cl0: f64,
    /// Lift-curve slope CLalpha: lift coefficient per radian of angle of attack, below the stall.
    /// docs/parameters.md section 4.
    pub cl_alpha: f64,
    /// Lift coefficient per unit of non-dimensional pitch rate q c / 2V (CLq).
    /// docs/parameters.md section 4.
    pub cl_q: f64,
    /// Lift coefficient per radian of elevator deflection, positive trailing edge down (CLde).
    /// docs/parameters.md section 4.
    pub cl_de: f64,
    /// Drag coefficient at zero lift and zero elevator (CD0).
    /// docs/parameters.md section 4.
    pub cd0: f64,
    /// Induced-drag factor k: the drag coefficient grows by k CL^2.
    /// docs/parameters.md section 4: k = 1 / (pi e AR) with an Oswald factor e of 0.8.
    pub k_induced: f64,
    /// Elevator drag: the drag coefficient grows by this times the elevator deflection squared
    /// (CDde2). docs/parameters.md section 4.
    pub cd_de2: f64,
    /// Pitching-moment coefficient about the CoM at zero angle of attack, pitch rate and
    /// elevator, positive nose up (Cm0). docs/parameters.md section 4.
    pub cm0: f64,
    /// Pitch stiffness Cmalpha: pitching-moment coefficient about the CoM per radian of angle of
    /// attack; negative is statically stable. docs/parameters.md section 4 (static margin 8 %
    /// of the MAC).
    pub cm_alpha: f64,
    /// Pitch damping Cmq: pitching-moment coefficient per unit of non-dimensional pitch rate
    /// q c / 2V; negative damps. docs/parameters.md section 4.
    pub cm_q: f64,
    /// Elevator power Cmde: pitching-moment coefficient per radian of elevator deflection
    /// (positive trailing edge down, which a negative Cmde turns into a nose-down moment).
    /// docs/parameters.md section 4.
    pub cm_de: f64,
    /// Side-force coefficient CYbeta per radian of sideslip, positive along the body y axis
    /// (right). Sideslip is positive with the relative wind from the right.
    /// docs/parameters.md section 4.
    pub cy_beta: f64,
    /// Rolling-moment (not lift) coefficient per radian of sideslip, the dihedral effect
    /// (Clbeta). A positive rolling moment puts the right side down; a negative Clbeta is
    /// stable. docs/parameters.md section 4.
    pub cl_beta: f64,
    /// Roll damping Clp: rolling-moment coefficient per unit of non-dimensional roll rate
    /// p b / 2V. docs/parameters.md section 4.
    pub cl_p: f64,
    /// Rolling-moment coefficient per unit of non-dimensional yaw rate r b / 2V (Clr).
    /// docs/parameters.md section 4.
    pub cl_r: f64,
    /// Aileron power Clda: rolling-moment coefficient per radian of aileron deflection.
    /// docs/parameters.md section 4.
    pub cl_da: f64,
    /// Weathercock stability Cnbeta: yawing-moment coefficient per radian of sideslip; positive
    /// (nose right) turns the nose into the relative wind, which is stable.
    /// docs/parameters.md section 4.
    pub cn_beta: f64,
    /// Yawing-moment coefficient per unit of non-dimensional roll rate p b / 2V (Cnp).
    /// docs/parameters.md section 4.
    pub cn_p: f64,
    /// Yaw damping Cnr: yawing-moment coefficient per unit of non-dimensional yaw rate r b / 2V.
    /// docs/parameters.md section 4.
    pub cn_r: f64,
    /// Aileron yaw Cnda: yawing-moment coefficient per radian of aileron deflection; of the
    /// opposite sign to `cl_da` it is adverse yaw. docs/parameters.md section 4.
    pub cn_da: f64,
    /// Side-force coefficient per radian of rudder deflection (CYdr).
    /// Rudder derivatives (the Bullit, a tailless wing, has no rudder: 0).
    pub cy_dr: f64,
    /// Rolling-moment coefficient per radian of rudder deflection (Cldr); 0 for the Bullit,
    /// which has no rudder.
    pub cl_dr: f64,
    /// Rudder power Cndr: yawing-moment coefficient per radian of rudder deflection; 0 for the
    /// Bullit, which has no rudder. Positive rudder is taken as the deflection that yaws the
    /// nose right, so a working rudder has this positive.
    pub cn_dr: f64,
    /// Stall angle a0: the angle of attack on which the sigmoid blending the lift from the
    /// linear law into flat-plate lift is centred (likewise at -a0). Also the critical angle
    /// of the free flight's `stall` event.
    /// docs/parameters.md section 4 ("Stall").
    pub stall_alpha_rad: f64,
    /// Blend rate M of the stall sigmoid: how sharply the lift passes from the linear law to
    /// flat-plate lift about the stall angle (Beard & McLain 2012, eq. 4.10).
    /// docs/parameters.md section 4 ("Stall").
    pub stall_blend_per_rad: f64,
}

impl Default for AeroCoefficients {
    fn default() -> Self {
        Self::bullit()
    }
}

impl AeroCoefficients {
    /// docs/parameters.md section 4: the Bullit (Table 1 geometry, estimated coefficients).
    pub fn bullit() -> Self {
        Self {
            wing_area_m2: 0.295,
            span_m: 0.84,
            chord_m: 0.3738,
            cl0: 0.0,
            cl_alpha: 3.1,
            cl_q: 3.0,
            cl_de: 0.7,
            cd0: 0.025,
            k_induced: 0.166,
            cd_de2: 0.3,
            cm0: 0.023,
            cm_alpha: -0.25,
            cm_q: -1.2,
            cm_de: -0.25,
            cy_beta: -0.10,
            cl_beta: -0.07,
            cl_p: -0.29,
            cl_r: 0.09,
            cl_da: 0.30,
            cn_beta: 0.015,
            cn_p: -0.01,
            cn_r: -0.03,
            cn_da: -0.01,
            cy_dr: 0.0,
            cl_dr: 0.0,
            cn_dr: 0.0,
            stall_alpha_rad: 15f64.to_radians(),
            stall_blend_per_rad: 50.0,
        }
    }
}

/// Control surface deflections, rad.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Controls {
    pub elevator_rad: f64,
    pub aileron_rad: f64,
    pub rudder_rad: f64,
}

/// Aerodynamic state and loads at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AeroLoads {
    pub airspeed_m_s: f64,
    pub alpha_rad: f64,
    pub beta_rad: f64,
    pub lift_n: f64,
    pub drag_n: f64,
    pub force_b_n: Vector3<f64>,
    /// About the CoM, body axes.
    pub moment_b_n_m: Vector3<f64>,
}

impl AeroLoads {
    /// The loads as a wrench about the CoM (UAV body axes).
    pub fn wrench(&self) -> Wrench {
        Wrench { force_n: self.force_b_n, moment_n_m: self.moment_b_n_m }
    }
}

impl AeroCoefficients {
    /// Lift coefficient with the stall blend.
    pub fn lift_coefficient(&self, alpha: f64, q_hat: f64, de: f64) -> f64 {
        self.lift_coefficient_sc(alpha, alpha.sin(), alpha.cos(), q_hat, de)
    }

    /// The largest lift coefficient below the stall angle (no pitch rate, elevator `de`):
    /// the stall speed's `CL_max`. The blend lowers it below the linear law's value at the
    /// stall angle (the flat plate's higher lift in deep stall, near 55 deg, is not a
    /// flyable maximum). A scan at 0.05 deg, refined by golden sections to 1e-9 rad.
    pub fn max_lift_coefficient(&self, de: f64) -> f64 {
        let cl = |a: f64| self.lift_coefficient(a, 0.0, de);
        let step = 0.05f64.to_radians();
        let n = (self.stall_alpha_rad / step).ceil().max(1.0) as usize;
        let (best, _) = (0..=n)
            .map(|i| (i as f64 * step).min(self.stall_alpha_rad))
            .map(|a| (a, cl(a)))
            .fold((0.0, cl(0.0)), |b, a| if a.1 > b.1 { a } else { b });
        let (mut lo, mut hi) = ((best - step).max(0.0), (best + step).min(self.stall_alpha_rad));
        let r = 0.5 * (5f64.sqrt() - 1.0);
        while hi - lo > 1e-9 {
            let (a, b) = (hi - r * (hi - lo), lo + r * (hi - lo));
            if cl(a) < cl(b) {
                lo = a;
            } else {
                hi = b;
            }
        }
        cl(0.5 * (lo + hi)).max(cl(best))
    }

    /// As [`lift_coefficient`](Self::lift_coefficient) with `sin(alpha)` and `cos(alpha)`
    /// given (the loads have them from the velocity components, without trigonometry).
    fn lift_coefficient_sc(&self, alpha: f64, sin_a: f64, cos_a: f64, q_hat: f64, de: f64) -> f64 {
        let (m, a0) = (self.stall_blend_per_rad, self.stall_alpha_rad);
        let [e1, e2] = exp_lanes([-m * (alpha - a0), m * (alpha + a0)]);
        let sigma = (1.0 + e1 + e2) / ((1.0 + e1) * (1.0 + e2));
        let linear = self.cl0 + self.cl_alpha * alpha + self.cl_q * q_hat + self.cl_de * de;
        let plate = 2.0 * alpha.signum() * sin_a * sin_a * cos_a;
        (1.0 - sigma) * linear + sigma * plate
    }

    /// Loads for the air-relative velocity `v_air_b` and body rates `omega_b` at density `rho`.
    pub fn loads(&self, v_air_b: &Vector3<f64>, omega_b: &Vector3<f64>, rho: f64, c: Controls) -> AeroLoads {
        let speed = v_air_b.norm();
        if speed < 1e-6 {
            return AeroLoads::default();
        }
        let alpha = v_air_b.z.atan2(v_air_b.x);
        // sin and cos of alpha = atan2(w, u) from the components themselves (`hypot`'s
        // guard against overflow is not needed for an airspeed).
        let uw = (v_air_b.x * v_air_b.x + v_air_b.z * v_air_b.z).sqrt();
        let (sin_a, cos_a) = if uw > 0.0 { (v_air_b.z / uw, v_air_b.x / uw) } else { (0.0, 1.0) };
        let beta = numerics::asin((v_air_b.y / speed).clamp(-1.0, 1.0));
        let (b, ch) = (self.span_m, self.chord_m);
        let (p_hat, q_hat, r_hat) =
            (omega_b.x * b / (2.0 * speed), omega_b.y * ch / (2.0 * speed), omega_b.z * b / (2.0 * speed));
        let cl = self.lift_coefficient_sc(alpha, sin_a, cos_a, q_hat, c.elevator_rad);
        let cd = self.cd0 + self.k_induced * cl * cl + self.cd_de2 * c.elevator_rad * c.elevator_rad;
        let cy = self.cy_beta * beta + self.cy_dr * c.rudder_rad;
        let cm = self.cm0 + self.cm_alpha * alpha + self.cm_q * q_hat + self.cm_de * c.elevator_rad;
        let (da, dr) = (c.aileron_rad, c.rudder_rad);
        let cl_roll =
            self.cl_beta * beta + self.cl_p * p_hat + self.cl_r * r_hat + self.cl_da * da + self.cl_dr * dr;
        let cn =
            self.cn_beta * beta + self.cn_p * p_hat + self.cn_r * r_hat + self.cn_da * da + self.cn_dr * dr;
        let qs = 0.5 * rho * speed * speed * self.wing_area_m2;
        let v_hat = v_air_b / speed;
        let lift_dir = Vector3::new(sin_a, 0.0, -cos_a);
        let force = qs * (-cd * v_hat + cl * lift_dir + cy * Vector3::y());
        AeroLoads {
            airspeed_m_s: speed,
            alpha_rad: alpha,
            beta_rad: beta,
            lift_n: qs * cl,
            drag_n: qs * cd,
            force_b_n: force,
            moment_b_n_m: qs * Vector3::new(b * cl_roll, ch * cm, b * cn),
        }
    }
}

/// The free UAV's aerodynamics as a force model: the air-relative velocity
/// `V_a = v_B - R^T w_T(t)` (body axes, the wind from the context), the density of the
/// standard atmosphere at the site altitude plus the CoM's height above the track, and the
/// loads of [`AeroCoefficients::loads`] at the CoM (the UAV's reference point).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UavAerodynamics {
    pub coefficients: AeroCoefficients,
    pub controls: Controls,
    pub site_altitude_m: f64,
}

impl UavAerodynamics {
    /// The aerodynamic state and loads at the context's state.
    pub fn loads(&self, ctx: &ForceContext) -> AeroLoads {
        self.loads_with(ctx, self.controls)
    }

    /// As [`loads`](Self::loads) with the surfaces at `controls` (an actuator's deflections).
    pub fn loads_with(&self, ctx: &ForceContext, controls: Controls) -> AeroLoads {
        let s = &ctx.state;
        let v_air_b = s.velocity_b_m_s - ctx.to_body(&ctx.wind_t_m_s);
        let rho = isa_density_kg_m3(self.site_altitude_m - s.position_t_m.z);
        self.coefficients.loads(&v_air_b, &s.omega_b_rad_s, rho, controls)
    }
}

impl ForceModel for UavAerodynamics {
    const NAME: &'static str = "UAV aerodynamics";

    #[inline]
    fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum) {
        sum.body += self.loads(ctx).wrench();
    }

    fn wrench(&self, ctx: &ForceContext) -> Wrench {
        self.loads(ctx).wrench()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_max_lift_coefficient_is_the_scan_maximum() {
        let a = AeroCoefficients::bullit();
        let fine = (0..=15_000).map(|i| a.lift_coefficient((i as f64 * 1e-3).to_radians(), 0.0, 0.0));
        let scanned = fine.fold(f64::NEG_INFINITY, f64::max);
        let cl_max = a.max_lift_coefficient(0.0);
        assert!(cl_max >= scanned - 1e-12 && cl_max - scanned < 1e-6, "{cl_max} vs {scanned}");
        // The regression below: 0.617 at 12.6 deg.
        assert!((cl_max - 0.617).abs() < 1e-3, "{cl_max}");
    }

    #[test]
    fn regress_bullit_stall_blend() {
        // docs/parameters.md section 4: "CLmax 0.8 at 15 deg": the linear lift reaches 0.81 there.
        // The sigmoid centred at 15 deg (rate 50/rad) takes half the flat-plate value at the
        // stall angle, so the blended curve peaks lower before stall: 0.617 at 12.6 deg, a stall
        // speed of 10.6 m/s at 1.27 kg instead of docs/parameters.md's 9.3 m/s (which takes
        // CLmax = 0.8). Beyond, the flat plate takes over (0.77 at 55 deg, deep stall).
        let a = AeroCoefficients::bullit();
        assert!((a.cl_alpha * a.stall_alpha_rad - 0.81).abs() < 0.01);
        let (cl_max, at) = (0..200)
            .map(|i| (a.lift_coefficient((i as f64 * 0.1).to_radians(), 0.0, 0.0), i as f64 * 0.1))
            .fold((0.0, 0.0), |m, x| if x.0 > m.0 { x } else { m });
        assert!((cl_max - 0.617).abs() < 0.005 && (at - 12.6).abs() < 0.5, "CLmax {cl_max} at {at} deg");
        let v_stall = (2.0 * 1.27 * 9.80665 / (1.225 * a.wing_area_m2 * cl_max)).sqrt();
        assert!((v_stall - 10.57).abs() < 0.05, "stall speed {v_stall}");
    }

    #[test]
    fn analytic_lift_is_perpendicular_to_the_airflow_and_drag_along_it() {
        let a = AeroCoefficients::bullit();
        let v = Vector3::new(20.0, 0.0, 2.0);
        let l = a.loads(&v, &Vector3::zeros(), 1.225, Controls::default());
        let along = l.force_b_n.dot(&v.normalize());
        assert!((along + l.drag_n).abs() < 1e-9 * l.drag_n.abs().max(1.0));
        let across = (l.force_b_n + l.drag_n * v.normalize()).norm();
        assert!((across - l.lift_n.abs()).abs() < 1e-9 * l.lift_n.abs());
    }
}
