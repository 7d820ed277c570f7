//! Builds a validated scenario into the runtime [`Simulation`]: degrees become radians, points
//! become body vectors (z down), damping ratios become coefficients. No I/O, no failure.

use super::config::*;
use super::validate::inertia_tensor;
use crate::body::{BodyState, MassProperties};
use crate::frames::EulerAngles;
use crate::launch::{CartDynamics, Simulation, SolverSettings, CART_STATE_LEN};
use crate::models::aero::CartDrag;
use crate::models::contact::{ContactResponse, RailContact};
use crate::models::gravity::Gravity;
use crate::models::levitation::{Levitation, LevitationLaw};
use crate::models::motor::{Motor, ThrustProfile, ThrustSegment};
use crate::models::stator::StatorGuide;
use crate::models::SUPPORT_COUNT;
use crate::vehicle::cart::Cart;
use maglaunch_ode::Method;
use nalgebra::Vector3;

/// A cart point in body axes (x forward, y right, z down).
fn body_point(p: &PointConfig) -> Vector3<f64> {
    Vector3::new(p.x_m, p.y_m, -p.height_m)
}

pub(super) fn simulation(cfg: &ScenarioConfig) -> Simulation {
    let cart = cart(&cfg.cart);
    let law = levitation_law(&cfg.levitation);
    let damping = damping_coefficient(
        &cfg.levitation,
        &law,
        cfg.cart.mass_kg,
        cfg.simulation.gravity_m_s2,
    );
    let dynamics = CartDynamics::new(
        cart,
        Gravity {
            g_m_s2: cfg.simulation.gravity_m_s2,
        },
        Levitation {
            law,
            damping_n_s_m: damping,
        },
        contact(&cfg.track),
        motor(&cfg.motor),
        CartDrag {
            cda_m2: cfg.aero.cda_m2,
            air_density_kg_m3: cfg.aero.air_density_kg_m3,
        },
        stator(&cfg.stator),
    );
    Simulation {
        name: cfg.name.clone(),
        dynamics,
        initial_state: initial_state(&cfg.initial),
        t_end_s: cfg.simulation.t_end_s,
        output_rate_hz: cfg.simulation.output_rate_hz,
        solver: SolverSettings {
            method: match cfg.solver.method {
                MethodConfig::Dopri5 => Method::Dopri5,
                MethodConfig::Dop853 => Method::Dop853,
            },
            rtol: cfg.solver.rtol,
            atol: cfg.solver.atol,
            max_step_s: cfg.solver.max_step_s,
        },
    }
}

fn cart(c: &CartConfig) -> Cart {
    let mass = MassProperties::new(c.mass_kg, body_point(&c.com), inertia_tensor(&c.inertia_kg_m2))
        .expect("validated mass properties are non-singular");
    Cart {
        mass,
        supports_b_m: Cart::support_layout(c.half_wheelbase_m, c.half_gauge_m),
    }
}

pub(crate) fn levitation_law(l: &LevitationConfig) -> LevitationLaw {
    LevitationLaw {
        f0_n: l.f0_n,
        decay_length_m: l.decay_length_m,
        image_distance_m: l.field_cooling_height_m.map(|d| d + l.image_offset_m),
    }
}

/// Per-support damping: given directly, or `zeta sqrt(k_eq m)` with `k_eq` the stiffness at
/// the gap that carries a quarter of the weight (see `models::levitation`).
fn damping_coefficient(l: &LevitationConfig, law: &LevitationLaw, mass_kg: f64, g: f64) -> f64 {
    match (l.damping_n_s_m, l.damping_ratio) {
        (Some(c), _) => c,
        (None, Some(zeta)) => {
            let load = mass_kg * g / SUPPORT_COUNT as f64;
            let k_eq = law
                .equilibrium_gap_m(load)
                .map_or(0.0, |gap| law.stiffness_n_m(gap).max(0.0));
            zeta * (k_eq * mass_kg).sqrt()
        }
        (None, None) => 0.0,
    }
}

fn contact(t: &TrackConfig) -> RailContact {
    let response = match t.on_contact {
        OnContact::Stop => ContactResponse::Stop,
        OnContact::Penalty => ContactResponse::Penalty {
            stiffness_n_m: t.contact_stiffness_n_m,
            damping_n_s_m: t.contact_damping_n_s_m,
        },
    };
    RailContact {
        clearance_m: t.contact_clearance_m,
        response,
    }
}

fn motor(m: &MotorConfig) -> Motor {
    let segments = m
        .thrust_profile
        .iter()
        .map(|s| ThrustSegment {
            until_s: s.until_s,
            thrust_n: s.thrust_n,
        })
        .collect();
    Motor {
        profile: ThrustProfile { segments },
        point_b_m: body_point(&m.application_point),
    }
}

fn stator(s: &StatorConfig) -> StatorGuide {
    let shoe = |x: f64| Vector3::new(x, 0.0, -s.shoe_height_m);
    StatorGuide {
        coupled: s.coupled,
        shoes_b_m: [shoe(s.shoe_half_spacing_m), shoe(-s.shoe_half_spacing_m)],
        stiffness_n_m: s.stiffness_n_m,
        damping_n_s_m: s.damping_n_s_m,
    }
}

fn initial_state(i: &InitialConfig) -> [f64; CART_STATE_LEN] {
    let attitude = EulerAngles {
        roll_rad: i.roll_deg.to_radians(),
        pitch_rad: i.pitch_deg.to_radians(),
        yaw_rad: i.yaw_deg.to_radians(),
    }
    .to_quaternion();
    let [vx, vy, vh] = i.velocity_m_s;
    let velocity_t = Vector3::new(vx, vy, -vh);
    let state = BodyState {
        position_t_m: Vector3::new(i.x_m, i.lateral_offset_m, -i.height_m),
        attitude,
        velocity_b_m_s: attitude.inverse() * velocity_t,
        omega_b_rad_s: Vector3::from(i.rates_deg_s.map(f64::to_radians)),
    };
    let mut y = [0.0; CART_STATE_LEN];
    state.write(&mut y);
    y
}
