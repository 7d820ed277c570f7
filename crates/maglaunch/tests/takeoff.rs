//! The UAV takeoff presets (paper section 5): separation in calm air against the paper's
//! numbers, the wind trends, the flight after separation, the mount force and the gust.

use maglaunch::analysis::paper::{takeoff_claims, Claim, TakeoffRuns};
use maglaunch::launch::{RunResult, RunStatus};

mod support;

fn run(preset: &str) -> RunResult {
    support::run(preset, &[])
}

/// The section 5 claims of the `paper` command, from the five takeoff presets: the
/// tolerances the tests use are the claims table's (half the paper's last printed digit).
fn section_5_claims() -> Vec<Claim> {
    let [calm, headwind, tailwind, gust_headwind, gust_tailwind] = [
        "paper-takeoff-calm",
        "paper-takeoff-headwind",
        "paper-takeoff-tailwind",
        "paper-gust-headwind",
        "paper-gust-tailwind",
    ]
    .map(run);
    takeoff_claims(&TakeoffRuns {
        calm: &calm,
        headwind: &headwind,
        tailwind: &tailwind,
        gust_headwind: &gust_headwind,
        gust_tailwind: &gust_tailwind,
    })
}

fn claim<'a>(claims: &'a [Claim], text: &str) -> &'a Claim {
    claims.iter().find(|c| c.claim.starts_with(text)).unwrap_or_else(|| panic!("no claim `{text}`"))
}

#[test]
fn xval_calm_takeoff_separates_at_the_papers_time_and_speed() {
    // Paper 5.1: 2.2 s and 24 m/s, within the claims table's +-0.05 s (2.3 %) and +-0.5 m/s
    // (2.1 %). Ours carries the cart's pitch under the UAV's pitching moment and drag (the
    // paper's rule does not): about 1.3 % early and slow.
    let claims = section_5_claims();
    for text in ["separation time, calm air", "separation speed, calm air"] {
        let c = claim(&claims, text);
        assert!(c.reproduced(), "{text}: ours {} vs paper {} +- {}", c.ours, c.paper, c.tolerance);
    }
    let r = run("paper-takeoff-calm");
    assert_eq!(r.status, RunStatus::Completed);
    let s = r.separation.expect("the UAV separates");
    assert_eq!(s.reason, maglaunch::launch::SeparationReason::Lift);
    // The magnetic launcher's gentle ride: about 1.1 g on average, 1.25 g at most.
    assert!(s.peak_accel_g < 1.5 && s.mean_accel_g > 1.0, "{s:?}");
    assert_eq!(r.uav.len(), r.cart.len());
}

#[test]
fn regress_the_separation_distance_misses_the_papers_by_2_6_percent() {
    // A known shortfall, pinned so that a change shows: 27.26 m against the paper's 28 m,
    // outside the claims table's +-0.5 m (1.8 %), as `paper` reports it (NO). The time and
    // speed each come out 1.2-1.3 % low, and the distance, their product's integral, twice
    // that.
    let claims = section_5_claims();
    let c = claim(&claims, "separation distance, calm air");
    assert!(!c.reproduced(), "reproduced now: update the README's headline and this test");
    assert!((c.deviation() + 0.0263).abs() < 0.0005, "deviation {}", c.deviation());
}

#[test]
fn xval_every_section_5_direction_claim_holds() {
    // The wind trends, the climb and the slowing after separation, the cart rising, the
    // levitation force following both gusts (correlation with the wind over 2.3-3.3 s) and
    // the peak acceleration far below a catapult's: every sign claim of the claims table.
    let claims = section_5_claims();
    let signs: Vec<&Claim> = claims.iter().filter(|c| c.sign_only).collect();
    assert!(signs.len() >= 9, "{} sign claims", signs.len());
    for c in signs {
        assert!(c.reproduced(), "{}: ours {}", c.claim, c.ours);
    }
}

#[test]
fn analytic_levitation_force_follows_the_cart_lift_through_the_gust() {
    // Paper Fig. 17b. The cart's lift is L = 1/2 rho ClA v_air^2 (up). A 1 s gust is slow
    // against the ~9 Hz heave, so the supports carry what the lift no longer does:
    // F_lev(gust) - F_lev(calm) = L(calm) - L(gust), row by row. Over the gust's middle
    // (2.6-3.3 s) the two agree to 5 % of the peak change (seen: 1 %; 5 % at 2.5 s, where
    // the rising gust still excites the heave). A gust on the wrong axis, a lift that ignores
    // the wind, or a levitation force that does not carry it fails.
    let (calm, gust) = (run("paper-takeoff-calm"), run("paper-gust-tailwind"));
    let cfg = support::scenario("paper-gust-tailwind", &[]);
    let aero = &cfg.launch().unwrap().aero;
    let lift = |r: &RunResult, i: usize| {
        let v_air = r.cart[i].velocity_t_m_s.x - r.uav[i].obs.wind_t_m_s.x;
        0.5 * aero.air_density_kg_m3 * aero.cla_m2 * v_air * v_air
    };
    let window: Vec<usize> =
        (0..gust.cart.len()).filter(|&i| (2.6..=3.3).contains(&gust.cart[i].t_s)).collect();
    assert!(window.len() > 500, "{} rows", window.len());
    let change = |i: usize| {
        assert_eq!(calm.cart[i].t_s, gust.cart[i].t_s, "one time grid");
        (
            gust.cart[i].levitation_force_n() - calm.cart[i].levitation_force_n(),
            lift(&calm, i) - lift(&gust, i),
        )
    };
    let peak = window.iter().map(|&i| change(i).1.abs()).fold(0.0, f64::max);
    assert!(peak > 0.5, "the gust changes the cart's lift by {peak} N");
    for &i in &window {
        let (d_lev, d_lift) = change(i);
        assert!((d_lev - d_lift).abs() < 0.05 * peak, "t = {}: {d_lev} N vs {d_lift} N", gust.cart[i].t_s);
    }
}

#[test]
fn analytic_mount_force_carries_the_weight_at_rest_and_vanishes_at_separation() {
    let r = run("paper-takeoff-calm");
    let cfg = support::scenario("paper-takeoff-calm", &[]);
    let cfg = cfg.launch().unwrap();
    let w = cfg.uav.as_ref().unwrap().mass_kg * cfg.simulation.gravity_m_s2;
    // At rest the cradle carries the weight, up to the small vertical acceleration of a cart
    // released 0.002 mm off its exact equilibrium (0.1 %).
    assert!((r.uav[0].mount_normal_force_n - w).abs() < 1e-2 * w, "{} vs {w}", r.uav[0].mount_normal_force_n);
    let t_sep = r.separation.as_ref().unwrap().t_s;
    let at_sep = r.uav.iter().rfind(|u| u.attached).unwrap();
    assert!(
        (at_sep.obs.t_s - t_sep).abs() < 1e-9 && at_sep.mount_normal_force_n.abs() < 1e-6,
        "{}",
        at_sep.mount_normal_force_n
    );
    assert!(r.uav.iter().filter(|u| u.obs.t_s > t_sep).all(|u| !u.attached && u.mount_normal_force_n == 0.0));
}

#[test]
fn xval_wind_trends_of_figure_15() {
    // Paper 5.1: a headwind separates sooner, shorter and at a lower ground speed; a tailwind
    // later and longer; the airspeed at separation is the same (lift = weight).
    let (calm, head, tail) =
        (run("paper-takeoff-calm"), run("paper-takeoff-headwind"), run("paper-takeoff-tailwind"));
    let [c, h, t] = [&calm, &head, &tail].map(|r| r.separation.as_ref().unwrap());
    assert!(h.t_s < c.t_s && h.distance_m < c.distance_m && h.ground_speed_m_s < c.ground_speed_m_s);
    assert!(t.t_s > c.t_s && t.distance_m > c.distance_m && t.ground_speed_m_s > c.ground_speed_m_s);
    assert!((h.airspeed_m_s - c.airspeed_m_s).abs() < 0.05 && (t.airspeed_m_s - c.airspeed_m_s).abs() < 0.05);
}

#[test]
fn analytic_unpowered_uav_climbs_and_slows_after_separation() {
    let r = run("paper-takeoff-calm");
    let t_sep = r.separation.as_ref().unwrap().t_s;
    let after: Vec<_> = r.uav.iter().filter(|u| u.obs.t_s >= t_sep).collect();
    let h = |u: &&maglaunch::launch::UavRow| -u.obs.state.position_t_m.z;
    let top = after.iter().map(h).fold(f64::NEG_INFINITY, f64::max);
    assert!(top > h(&after[0]) + 5.0, "climbs: {top}");
    assert!(
        after.last().unwrap().obs.velocity_t_m_s.norm() < after[0].obs.velocity_t_m_s.norm() - 5.0,
        "slows"
    );
    // Energy: with no thrust, kinetic + potential energy can only fall (drag).
    let g = 9.80665;
    let e = |u: &&maglaunch::launch::UavRow| 0.5 * u.obs.velocity_t_m_s.norm_squared() + g * h(u);
    assert!(after.windows(2).all(|w| e(&w[1]) <= e(&w[0]) + 1e-6), "specific energy never rises");
}
