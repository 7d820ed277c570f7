//! The paper's claims beside ours. Every "ours" number comes from a run (or from the model the
//! run used), never typed in; the paper's numbers are quoted from the text with the section.
//!
//! A claim counts as reproduced when ours lies within the paper's printed precision (half a
//! unit of its last digit), widened to 1 % where that is tighter than any reconstruction of
//! unpublished parameters can promise.

use crate::analysis::envelope::{find_limit, EnvelopeError, EnvelopeSpec};
use crate::batch::Base;
use crate::launch::metrics::{CartMetrics, LateralMetrics};
use crate::launch::{RunResult, Simulation};
use crate::models::field_levitation::FieldLevitation;
use crate::models::SUPPORT_COUNT;
use crate::scenario::Scenario;
use serde::Serialize;

/// One quantitative claim of the paper and our value.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    pub section: &'static str,
    pub claim: &'static str,
    pub unit: &'static str,
    pub paper: f64,
    pub ours: f64,
    /// Allowed |ours - paper|.
    pub tolerance: f64,
    /// A qualitative claim: `paper` is +1 or -1 and only the sign of `ours` is judged.
    pub sign_only: bool,
    pub kind: ClaimKind,
    /// What the reader needs beside the numbers (a condition, how a claim is read).
    pub note: Option<&'static str>,
}

/// What a claim is to the reconstruction (the tags of docs/parameters.md): only a *predicted*
/// claim tests the model; an input or a fit target comes out because a value was chosen so.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ClaimKind {
    /// The scenario sets it (an initial condition) or it is computed from paper numbers alone.
    Input,
    /// A parameter of docs/parameters.md was fitted ([F], [D]) so that this number comes out.
    Fitted,
    /// Nothing was fitted to it.
    Predicted,
}

impl Serialize for Claim {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Claim", 12)?;
        st.serialize_field("section", self.section)?;
        st.serialize_field("claim", self.claim)?;
        st.serialize_field("unit", self.unit)?;
        st.serialize_field("paper", &self.paper)?;
        st.serialize_field("ours", &self.ours)?;
        st.serialize_field("tolerance", &self.tolerance)?;
        st.serialize_field("tolerance_text", &self.tolerance_text())?;
        st.serialize_field("sign_only", &self.sign_only)?;
        st.serialize_field("kind", &self.kind)?;
        st.serialize_field("reproduced", &self.reproduced())?;
        st.serialize_field("note", &self.note)?;
        st.end()
    }
}

impl Claim {
    fn new(
        section: &'static str,
        claim: &'static str,
        unit: &'static str,
        paper: f64,
        printed_step: f64,
        ours: f64,
    ) -> Self {
        let tolerance = (0.5 * printed_step).max(0.01 * paper.abs());
        let kind = ClaimKind::Predicted;
        Self { section, claim, unit, paper, ours, tolerance, sign_only: false, kind, note: None }
    }

    /// A claim about a direction (rises, antiphase): `expected` is +1 or -1.
    fn sign(section: &'static str, claim: &'static str, expected: f64, ours: f64) -> Self {
        let kind = ClaimKind::Predicted;
        Self {
            section,
            claim,
            unit: "sign",
            paper: expected,
            ours,
            tolerance: 0.0,
            sign_only: true,
            kind,
            note: None,
        }
    }

    fn fitted(self) -> Self {
        Self { kind: ClaimKind::Fitted, ..self }
    }

    fn input(self) -> Self {
        Self { kind: ClaimKind::Input, ..self }
    }

    fn note(self, note: &'static str) -> Self {
        Self { note: Some(note), ..self }
    }

    /// The tolerance in words: `+-0.05 s (2.3 %)`, half the paper's last printed digit or 1 %
    /// of its value, whichever is larger; `sign` for a claim about a direction.
    pub fn tolerance_text(&self) -> String {
        if self.sign_only {
            return "sign".into();
        }
        let tol = format!("+-{}", short(self.tolerance));
        if self.paper == 0.0 {
            tol
        } else {
            format!("{tol} ({:.1} %)", 100.0 * self.tolerance / self.paper.abs())
        }
    }

    /// `(ours - paper) / |paper|`, or the absolute difference where the paper says 0.
    pub fn deviation(&self) -> f64 {
        if self.paper == 0.0 {
            self.ours - self.paper
        } else {
            (self.ours - self.paper) / self.paper.abs()
        }
    }

    pub fn reproduced(&self) -> bool {
        if self.sign_only {
            self.ours.is_finite() && self.ours.signum() == self.paper.signum() && self.ours != 0.0
        } else {
            (self.ours - self.paper).abs() <= self.tolerance
        }
    }
}

/// A number in at most four significant digits, without trailing zeros.
fn short(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" {
        "0".into()
    } else {
        s.to_owned()
    }
}

/// Reproduced and total claims of each kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Tally {
    pub predicted: (usize, usize),
    pub fitted: (usize, usize),
    pub input: (usize, usize),
}

impl Tally {
    pub fn of(claims: &[Claim]) -> Self {
        let count = |k: ClaimKind| {
            let of_kind = claims.iter().filter(|c| c.kind == k);
            (of_kind.clone().filter(|c| c.reproduced()).count(), of_kind.count())
        };
        Self {
            predicted: count(ClaimKind::Predicted),
            fitted: count(ClaimKind::Fitted),
            input: count(ClaimKind::Input),
        }
    }

    /// The headline: predicted claims only, the others beside them.
    pub fn headline(&self) -> String {
        let (p, f, i) = (self.predicted, self.fitted, self.input);
        format!(
            "{} of {} predicted claims reproduced (besides them, {} of {} fit targets and {} of {} inputs come out as set)",
            p.0, p.1, f.0, f.1, i.0, i.1
        )
    }
}

/// A claim our reconstruction cannot reproduce, with the reason (parameters.md section 6).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unreproducible {
    pub section: &'static str,
    pub claim: &'static str,
    pub paper: &'static str,
    /// Our corresponding number, where a run gives one.
    pub ours: Option<String>,
    pub reason: &'static str,
}

/// Section 4.1 (paper-longitudinal): the claims a faithful reconstruction reproduces.
pub fn longitudinal_claims(sim: &Simulation, run: &RunResult) -> Vec<Claim> {
    let (Some(m), Some(d)) = (CartMetrics::of(run), sim.cart()) else { return Vec::new() };
    let accel = |i: usize| m.thrust_segments.get(i).and_then(|s| s.mean_accel_m_s2).unwrap_or(f64::NAN);
    let quarter_weight = d.cart.mass.mass_kg * d.models.gravity.g_m_s2 / SUPPORT_COUNT as f64;
    let equilibrium = d
        .models
        .levitation
        .closed_form_law()
        .and_then(|l| l.equilibrium_gap_m(quarter_weight))
        .unwrap_or(f64::NAN);
    let mm = 1e3;
    vec![
        Claim::new("4.1", "distance travelled after 2 s", "m", 14.2, 0.1, m.distance_m),
        Claim::new(
            "4.1",
            "top speed (text: 14 m/s; 14.2 from a = 14.2 m/s^2 for 1 s)",
            "m/s",
            14.2,
            0.1,
            m.max_speed_m_s,
        ),
        Claim::new("4.1", "acceleration while driven (0-1 s)", "m/s^2", 14.2, 0.1, accel(0)).fitted(),
        Claim::new("4.1", "acceleration while braking (1-2 s)", "m/s^2", -14.2, 0.1, accel(1)).fitted(),
        Claim::new("4.1", "settled pitch angle", "rad", -0.005, 0.001, m.settled_pitch_rad).fitted(),
        Claim::new("4.1", "equilibrium gap (weight / 4 per support)", "mm", 6.6, 0.1, equilibrium * mm)
            .fitted(),
        Claim::new("4.1", "initial height", "mm", 6.6, 0.1, m.initial_height_m * mm).input(),
        Claim::new("4.1", "maximum height", "mm", 7.16, 0.01, m.max_height_m * mm).fitted(),
        Claim::new("4.1", "rail contacts", "count", 0.0, 0.0, m.rail_contacts as f64),
    ]
}

/// Section 4.2 (paper-lateral): the lateral oscillation of the cart detached from the stator.
pub fn lateral_claims(run: &RunResult) -> Vec<Claim> {
    let Some(m) = CartMetrics::of(run) else { return Vec::new() };
    let lat = m.lateral;
    let get = |f: fn(&LateralMetrics) -> f64| lat.as_ref().map_or(f64::NAN, f);
    vec![
        Claim::new("4.2", "lateral oscillation period", "s", 0.45, 0.01, get(|l| l.period_s)).fitted(),
        Claim::new("4.2", "lateral amplitude", "mm", 2.0, 1.0, get(|l| l.amplitude_m) * 1e3)
            .input()
            .note("the run starts 2 mm off centre and the lateral motion is undamped"),
        Claim::new("4.2", "derailments at a 2 mm offset", "count", 0.0, 0.0, m.derailments as f64),
        Claim::sign(
            "4.2",
            "the cart rises as it moves off centre (corr. of height with |y|)",
            1.0,
            get(|l| l.height_offcentre_correlation),
        ),
        Claim::sign(
            "4.2",
            "roll and lateral motion in antiphase: the side the cart moves toward rises (corr. of right-minus-left support height with y)",
            1.0,
            side_rise_correlation(run),
        )
        .note(ROLL_PHASE_NOTE),
    ]
}

/// How the roll-phase claim is read and why ours differs.
const ROLL_PHASE_NOTE: &str = "read without a sign convention: the paper says the tilt keeps the centre of mass over the rail centre, so the side the cart moves toward rises and the cart leans back; ours sinks on that side, because the centring force acts at the support bottoms, below the CoM, and the aligning torque adds to it (antiphase holds for roll and y only if one of the paper's axes is reversed against ours, e.g. z up)";

/// The condition under which the longitudinal limit is the paper's.
const LONGITUDINAL_LIMIT_NOTE: &str = "with track.contact_clearance_m = 4 mm, the clearance fitted so that 16 cm comes out; with the default clearance the cart keeps equilibrium beyond 20 cm (22 cm, where the rear supports lift off)";

/// Correlation of the cart's lateral position with the height of its right supports over its
/// left ones (gaps, so no roll sign convention enters): > 0 when the side it moves toward
/// rises.
fn side_rise_correlation(run: &RunResult) -> f64 {
    // Supports in SUPPORT_NAMES order: front-left, front-right, rear-left, rear-right.
    let y: Vec<f64> = run.cart.iter().map(|o| o.state.position_t_m.y).collect();
    let rise: Vec<f64> =
        run.cart.iter().map(|o| (o.gaps_m[1] + o.gaps_m[3]) - (o.gaps_m[0] + o.gaps_m[2])).collect();
    correlation(&y, &rise)
}

/// Section 3: the levitation force and the flux-pinning identification, from the field model.
pub fn levitation_claims(field: &FieldLevitation) -> Vec<Claim> {
    let at = |g: f64| field.table.eval(0.0, g);
    let meissner = |g: f64| at(g).map_or(f64::NAN, |f| -f.denergy_dg_n);
    let fc_over_zfc = field.vertical_force_n(1e-3).unwrap_or(f64::NAN) / meissner(1e-3);
    let gradient = at(5.2e-3).map_or(f64::NAN, |f| f.dbw_dg_t_m.abs());
    vec![
        Claim::new("3", "Meissner force at 5.2 mm (ZFC)", "N", 5.4, 0.1, meissner(5.2e-3)).fitted(),
        Claim::new("3", "vertical field gradient at 5.2 mm", "T/m", 20.6, 0.1, gradient).fitted(),
        Claim::new(
            "3",
            "frozen moment m = F_M / (dB/dz) at the 5.2 mm balance",
            "A m^2",
            0.26,
            0.01,
            meissner(5.2e-3) / gradient,
        )
        .fitted(),
        Claim::new(
            "3",
            "FC (d_FC = 3 mm) over ZFC force at small gap (1 mm): almost half",
            "ratio",
            0.5,
            0.2,
            fc_over_zfc,
        )
        .fitted(),
    ]
}

/// The takeoff runs of section 5, by preset.
pub struct TakeoffRuns<'a> {
    pub calm: &'a RunResult,
    pub headwind: &'a RunResult,
    pub tailwind: &'a RunResult,
    pub gust_headwind: &'a RunResult,
    pub gust_tailwind: &'a RunResult,
}

/// Correlation of two equally long series.
fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().max(1) as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

/// Section 5: separation, the wind trends, the flight after separation, the gust.
pub fn takeoff_claims(r: &TakeoffRuns<'_>) -> Vec<Claim> {
    fn sep(run: &RunResult) -> Option<&crate::launch::takeoff::Separation> {
        run.separation.as_ref()
    }
    let get =
        |run: &RunResult, f: fn(&crate::launch::takeoff::Separation) -> f64| sep(run).map_or(f64::NAN, f);
    let calm = r.calm;
    let after = |run: &RunResult| -> (f64, f64) {
        // UAV climb after separation (max height - height at separation) and speed change.
        let t_sep = sep(run).map_or(f64::INFINITY, |s| s.t_s);
        let rows: Vec<&crate::launch::UavRow> = run.uav.iter().filter(|u| u.obs.t_s >= t_sep).collect();
        let (Some(first), Some(last)) = (rows.first(), rows.last()) else { return (f64::NAN, f64::NAN) };
        let h = |u: &crate::launch::UavRow| -u.obs.state.position_t_m.z;
        let climb = rows.iter().map(|u| h(u)).fold(f64::NEG_INFINITY, f64::max) - h(first);
        (climb, last.obs.velocity_t_m_s.norm() - first.obs.velocity_t_m_s.norm())
    };
    let (climb, speed_change) = after(calm);
    // The lift unloads the cart progressively before separation: compare with the loaded start.
    let cart_rise = {
        let h = |o: &crate::launch::Observation| -o.state.position_t_m.z;
        calm.cart.last().map_or(f64::NAN, h) - calm.cart.first().map_or(f64::NAN, h)
    };
    let gust_corr = |run: &RunResult| {
        let window: Vec<usize> =
            (0..run.cart.len()).filter(|&i| (2.3..=3.3).contains(&run.cart[i].t_s)).collect();
        let wind: Vec<f64> = window.iter().map(|&i| run.uav[i].obs.wind_t_m_s.x).collect();
        let lev: Vec<f64> = window.iter().map(|&i| run.cart[i].levitation_force_n()).collect();
        correlation(&wind, &lev)
    };
    vec![
        Claim::new("5.1", "separation time, calm air", "s", 2.2, 0.1, get(calm, |s| s.t_s)).fitted(),
        Claim::new("5.1", "separation speed, calm air", "m/s", 24.0, 1.0, get(calm, |s| s.ground_speed_m_s))
            .fitted(),
        Claim::new("5.1", "separation distance, calm air", "m", 28.0, 1.0, get(calm, |s| s.distance_m))
            .fitted(),
        Claim::sign(
            "5.1",
            "a headwind shortens the takeoff run (distance headwind - calm)",
            -1.0,
            get(r.headwind, |s| s.distance_m) - get(calm, |s| s.distance_m),
        ),
        Claim::sign(
            "5.1",
            "a headwind lowers the ground speed at separation",
            -1.0,
            get(r.headwind, |s| s.ground_speed_m_s) - get(calm, |s| s.ground_speed_m_s),
        ),
        Claim::sign(
            "5.1",
            "a tailwind lengthens the takeoff run",
            1.0,
            get(r.tailwind, |s| s.distance_m) - get(calm, |s| s.distance_m),
        ),
        Claim::sign("5.1", "after separation the unpowered UAV climbs (climb in m)", 1.0, climb),
        Claim::sign("5.1", "and loses speed (speed change in m/s, negative)", -1.0, speed_change),
        Claim::sign(
            "5.1",
            "the cart, unloaded by the UAV's lift, rises (height change in m)",
            1.0,
            cart_rise,
        ),
        Claim::sign(
            "5.2",
            "levitation force follows the headwind gust (corr. with wind)",
            1.0,
            gust_corr(r.gust_headwind),
        ),
        Claim::sign(
            "5.2",
            "levitation force follows the tailwind gust (corr. with wind)",
            1.0,
            gust_corr(r.gust_tailwind),
        ),
        Claim::sign(
            "1",
            "the UAV's peak acceleration stays far below a catapult's 10 g (10 g - peak)",
            1.0,
            10.0 - get(calm, |s| s.peak_accel_g),
        ),
    ]
}

/// Section 6's two stability limits, by envelope searches over the paper presets (about 35
/// runs; tens of milliseconds).
pub fn envelope_claims() -> Result<Vec<Claim>, EnvelopeError> {
    let search = |name: &'static str, overrides: &[String], param: &str, hi: f64, tol: f64| {
        let scenario_err = |source| EnvelopeError::Scenario { param: param.to_owned(), value: 0.0, source };
        let base = Scenario::load(name, overrides).and_then(Base::new).map_err(scenario_err)?;
        find_limit(&base, &EnvelopeSpec::new(param, 0.0, hi, tol)).map(|r| r.limit)
    };
    let lateral = search("paper-lateral", &[], "initial.lateral_offset_m", 0.008, 1e-5)?;
    let clearance = ["track.contact_clearance_m=0.004".to_string()];
    let longitudinal = search("paper-longitudinal", &clearance, "cart.com.x_m", 0.5, 1e-3)?;
    Ok(vec![
        Claim::new("6", "lateral offset beyond which the cart derails", "mm", 5.4, 0.1, lateral * 1e3)
            .fitted(),
        Claim::new(
            "6",
            "longitudinal CoM offset limit (with a 4 mm contact clearance)",
            "cm",
            16.0,
            1.0,
            longitudinal * 1e2,
        )
        .fitted()
        .note(LONGITUDINAL_LIMIT_NOTE),
    ])
}

/// The claims that cannot be reproduced together with the paper's own force data.
pub fn unreproducible(longitudinal: Option<&RunResult>, lateral: Option<&RunResult>) -> Vec<Unreproducible> {
    let m = longitudinal.and_then(CartMetrics::of);
    let lat = lateral.and_then(CartMetrics::of);
    let ours_lat = |f: &dyn Fn(&CartMetrics) -> String| lat.as_ref().map(f);
    let ours = |f: &dyn Fn(&CartMetrics) -> String| m.as_ref().map(f);
    vec![
        Unreproducible {
            section: "4.1",
            claim: "vertical velocity oscillates within +-0.0035 m/s",
            paper: "0.0035 m/s",
            ours: ours(&|m| format!("{:.4} m/s", m.max_abs_vertical_speed_m_s)),
            reason: "with the measured force curve (1103 N/m per support at 6.6 mm) the supports are about 20 times stiffer than this amplitude needs",
        },
        Unreproducible {
            section: "4.2",
            claim: "maximum roll in the lateral oscillation",
            paper: "0.033 rad",
            ours: ours_lat(&|m| format!("{:.4} rad", m.max_abs_roll_rad)),
            reason: "needs supports about 20 times softer than the measured force curve",
        },
        Unreproducible {
            section: "4.2",
            claim: "height at zero lateral offset",
            paper: "5 mm",
            ours: ours_lat(&|m| m.lateral.map_or("no oscillation".into(), |l| format!("{:.2} mm", l.height_at_centre_m * 1e3))),
            reason: "needs supports about 20 times softer than the measured force curve (the FC law settles near 2.9 mm)",
        },
        Unreproducible {
            section: "6",
            claim: "maximum height of the unloaded cart",
            paper: "17.3 mm",
            ours: ours(&|m| format!("{:.2} mm", m.max_height_m * 1e3)),
            reason: "the force at 17.3 mm is 3 % of the weight; evidently a slip for the 7.16 mm of section 4.1",
        },
        Unreproducible {
            section: "6",
            claim: "longitudinal CoM offset beyond which the cart strikes the rails",
            paper: "16 cm",
            ours: None,
            reason: "a force that only grows as the gap closes keeps equilibrium beyond 20 cm (ours: 22 cm, where the rear supports lift off the rails); 16 cm comes out only with a contact clearance of about 4 mm, listed with the claims above",
        },
        Unreproducible {
            section: "5.2",
            claim: "gust onset 2.3 s coincides with UAV detachment",
            paper: "2.3 s",
            ours: None,
            reason: "section 5.1 separates the UAV at 2.2 s; the two statements disagree by 0.1 s",
        },
    ]
}
