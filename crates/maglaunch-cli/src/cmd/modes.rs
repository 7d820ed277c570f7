//! `maglaunch modes SCENARIO [--at T] [--json]`: the cart's trim (static gaps, pitch and roll
//! under its CoM offset) and the modes of its dynamics linearised there; for a UAV its glide
//! or, under an autopilot, the steady flight it holds, the closed loop's modes and each loop's
//! gain and phase margins.

use crate::Outcome;
use maglaunch::analysis::modes::{modes, ModesReport};
use maglaunch::analysis::pitch_design::{place_short_period, PitchDesign};
use maglaunch::scenario::Scenario;

/// `maglaunch modes`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// Preset name or scenario file.
    pub scenario: String,
    /// Time whose thrust and wind the trim is taken under (s).
    #[arg(long, default_value_t = 0.0)]
    pub at: f64,
    /// The report as JSON (trim, modes, state matrix).
    #[arg(long)]
    pub json: bool,
    /// Override a scenario field first, e.g. --set cart.mass_kg=1.5 (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub overrides: Vec<String>,
    /// Place the closed loop's short period at this damping ratio and natural frequency
    /// (rad/s) by the pitch loop's kp and kd; the modes printed are then the designed loop's.
    #[arg(long, value_name = "ZETA,WN_RAD_S")]
    pub place_short_period: Option<String>,
}

/// `ZETA,WN_RAD_S` as two numbers.
fn target(text: &str) -> anyhow::Result<(f64, f64)> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let numbers: Option<Vec<f64>> = parts.iter().map(|p| p.parse::<f64>().ok()).collect();
    match numbers.as_deref() {
        Some(&[zeta, wn]) => Ok((zeta, wn)),
        _ => anyhow::bail!(
            "--place-short-period {text:?}: expected ZETA,WN_RAD_S (a damping ratio in (0, 1) and a natural frequency in rad/s), e.g. 0.7,15"
        ),
    }
}

pub fn execute(a: &Args) -> anyhow::Result<Outcome> {
    let (scenario, overrides, at_t_s, json) = (a.scenario.as_str(), &a.overrides[..], a.at, a.json);
    if !(at_t_s.is_finite() && at_t_s >= 0.0) {
        anyhow::bail!("--at {at_t_s} is out of range: it must be a finite time >= 0 s");
    }
    let mut sim = Scenario::load(scenario, overrides)?.build()?;
    let mut design = None;
    if let Some(text) = &a.place_short_period {
        let (zeta, wn) = target(text)?;
        let d = place_short_period(&sim, zeta, wn)?;
        let mut designed = overrides.to_vec();
        designed.push(format!("uav.autopilot.pitch.kp={}", d.kp));
        designed.push(format!("uav.autopilot.pitch.kd={}", d.kd));
        sim = Scenario::load(scenario, &designed)?.build()?;
        design = Some(d);
    }
    let report = modes(&sim, at_t_s)?;
    if let Some(d) = &design {
        if !json {
            print_design(d);
        }
    }
    if json {
        let mut value = serde_json::to_value(&report)?;
        if let Some(d) = &design {
            value["pitch_design"] = serde_json::to_value(d)?;
        }
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        print(&report);
    }
    Ok(Outcome::Ok)
}

fn print_design(d: &PitchDesign) {
    let (zeta_wn, wd) = (-d.after.0, d.after.1);
    let wn = zeta_wn.hypot(wd);
    println!(
        "pitch loop placed in {} Newton steps: kp = {:.6}, kd = {:.6} (short period {:.4} {:+.4}j -> {:.4} {:+.4}j: zeta {:.4}, wn {:.4} rad/s)",
        d.iterations, d.kp, d.kd, d.before.0, d.before.1, d.after.0, d.after.1, zeta_wn / wn, wn
    );
    println!("  to fly it: --set uav.autopilot.pitch.kp={} --set uav.autopilot.pitch.kd={}", d.kp, d.kd);
}

fn print(r: &ModesReport) {
    let t = &r.trim;
    println!(
        "{}: trim at t = {} s ({} Newton iterations, residual {:.1e})",
        r.scenario, t.at_t_s, t.iterations, t.residual
    );
    if let (Some(v), Some(alpha)) = (t.airspeed_m_s, t.alpha_rad) {
        let what = if r.loops.is_empty() { "steady glide" } else { "steady flight under the autopilot" };
        println!(
            "  {what} at {:.1} m: airspeed {v:.4} m/s, alpha {alpha:.6} rad, pitch {:.6} rad, flight path {:.6} rad",
            t.height_m,
            t.pitch_rad,
            t.pitch_rad - alpha
        );
    } else {
        print_cart_trim(t);
    }
    println!(
        "  {:<16} {:<12} {:>10} {:>10} {:>10} {:>12}  dominant motion (share of displacement)",
        "mode", "kind", "f [Hz]", "period [s]", "zeta", "tau [s]"
    );
    for m in &r.modes {
        let dominant: Vec<String> =
            m.dominant.iter().map(|(n, s)| format!("{n} {:.0} %", 100.0 * s)).collect();
        let period = if m.frequency_hz > 0.0 { format!("{:.4}", 1.0 / m.frequency_hz) } else { "-".into() };
        let tau = super::fixed_or(m.time_constant_s, 4, "-");
        println!(
            "  {:<16} {:<12} {:>10.4} {:>10} {:>10.4} {:>12}  {}",
            m.name.unwrap_or("-"),
            m.kind,
            m.frequency_hz,
            period,
            m.damping_ratio,
            tau,
            dominant.join(", ")
        );
    }
    if !r.loops.is_empty() {
        println!("  loops broken at the actuator's input (gain margin at the phase crossover, phase margin at the gain crossover):");
        let opt = |v: Option<f64>, digits: usize| super::fixed_or(v, digits, "none");
        for l in &r.loops {
            println!(
                "  {:<10} gain margin {:>8} dB at {:>9} rad/s, phase margin {:>8} deg at {:>9} rad/s",
                l.channel,
                opt(l.gain_margin_db, 2),
                opt(l.phase_crossover_rad_s, 3),
                opt(l.phase_margin_deg, 2),
                opt(l.gain_crossover_rad_s, 3)
            );
        }
    }
}

fn print_cart_trim(t: &maglaunch::analysis::modes::Trim) {
    println!(
        "  height {:.4} mm, pitch {:.6} rad, roll {:.6} rad, lateral {:.4} mm; gaps fl {:.4}, fr {:.4}, rl {:.4}, rr {:.4} mm",
        t.height_m * 1e3,
        t.pitch_rad,
        t.roll_rad,
        t.lateral_m * 1e3,
        t.gaps_m[0] * 1e3,
        t.gaps_m[1] * 1e3,
        t.gaps_m[2] * 1e3,
        t.gaps_m[3] * 1e3
    );
    if t.track_accel_m_s2.abs() > 1e-9 {
        println!("  (accelerating along the track at {:.4} m/s^2: a quasi-steady trim)", t.track_accel_m_s2);
    }
}
