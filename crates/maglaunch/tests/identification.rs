//! Identification of the levitation law from synthetic measurements: data generated from known
//! laws with seeded Gaussian noise (the paper's raw data are not public), fitted, and checked
//! against the truth with the fit's own 95 % confidence intervals.

use maglaunch::identification::measurements::Curve;
use maglaunch::identification::{fit_levitation, measurements, LevitationFit};
use maglaunch::scenario::{support_table_of, Scenario};

/// xorshift64* with Box-Muller: a small, seeded normal stream (no dependency needed).
struct Noise(u64);
impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self, sigma: f64) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

fn curve(
    cooling: Option<f64>,
    gaps_mm: impl Iterator<Item = f64>,
    law: impl Fn(f64) -> f64,
    noise: &mut Noise,
) -> Curve {
    let gap_m: Vec<f64> = gaps_mm.map(|g| g * 1e-3).collect();
    let force_n = gap_m.iter().map(|&g| law(g) + noise.normal(0.03)).collect();
    Curve { cooling_height_m: cooling, gap_m, force_n }
}

const F0: f64 = 28.42;
const LAM: f64 = 3.131e-3;
const Z0: f64 = 5.2e-3;

fn paper_like(seed: u64) -> Vec<Curve> {
    let mut noise = Noise(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    let zfc = curve(None, (0..77).map(|i| 1.0 + 0.25 * i as f64), |g| F0 * (-g / LAM).exp(), &mut noise);
    let fc_law = |g: f64| F0 * ((-g / LAM).exp() - (-(g + Z0) / (2.0 * LAM)).exp());
    let fc = curve(Some(3e-3), (0..57).map(|i| 1.0 + 0.25 * i as f64), fc_law, &mut noise);
    vec![zfc, fc]
}

fn fit(curves: &[Curve]) -> LevitationFit {
    let loaded = Scenario::load("paper-lateral", &[]).unwrap();
    fit_levitation(curves, &support_table_of(loaded.launch().unwrap(), &loaded.resources).unwrap()).unwrap()
}

#[test]
fn xval_fit_recovers_known_parameters_within_their_confidence_intervals() {
    // 95 % intervals over 20 independent noise draws: each parameter should be covered about
    // 19 times; fewer than 16 would mean intervals that are too narrow (p < 0.02 for a correct
    // interval), and a biased fit would miss most of the time.
    let (mut f0, mut lam, mut z0) = (0, 0, 0);
    for seed in 1..=20 {
        let r = fit(&paper_like(seed));
        f0 += usize::from(r.zfc.f0_n.covers(F0));
        lam += usize::from(r.zfc.decay_length_m.covers(LAM));
        z0 += usize::from(r.fc[0].image_distance_m.covers(Z0));
        assert!(
            r.zfc.two_term.is_none() || r.zfc.runs_z.is_some_and(|z| z < -2.0),
            "two-term only when structured"
        );
    }
    assert!(f0 >= 16 && lam >= 16 && z0 >= 16, "coverage F0 {f0}/20, lambda {lam}/20, z0 {z0}/20");
}

#[test]
fn xval_frozen_moment_follows_from_the_balance_height() {
    // Paper section 3: m = F_M(g_b) / |dB/dz(g_b)|. The frozen-image data balance at z0 =
    // 5.2 mm, where the field model's gradient is 20.87 T/m: m = 5.399 / 20.87 = 0.2587.
    let r = fit(&paper_like(7));
    let fc = &r.fc[0];
    assert!((fc.balance_gap_m - Z0).abs() < 0.02e-3, "balance {}", fc.balance_gap_m);
    let expected = F0 * (-fc.balance_gap_m / LAM).exp() / fc.gradient_t_m;
    assert!((fc.frozen_moment_a_m2.value - expected).abs() < 3.0 * fc.frozen_moment_a_m2.std_error.max(1e-4));
    assert!(
        (fc.frozen_moment_a_m2.value - 0.26).abs() < 0.005,
        "paper: 0.26 A m^2, ours {}",
        fc.frozen_moment_a_m2.value
    );
}

#[test]
fn xval_structured_residuals_call_for_the_two_term_form() {
    // Data from a sum of two exponentials: one exponential leaves long runs of same-signed
    // residuals (runs-test z < -2); the two-term fit recovers all four parameters.
    let (a1, l1, a2, l2) = (20.0, 2.0e-3, 10.0, 6.0e-3);
    let mut noise = Noise(42);
    let c = curve(
        None,
        (0..77).map(|i| 1.0 + 0.25 * i as f64),
        |g| a1 * (-g / l1).exp() + a2 * (-g / l2).exp(),
        &mut noise,
    );
    let r = fit(&[c]);
    assert!(r.zfc.runs_z.unwrap() < -2.0, "runs z {:?}", r.zfc.runs_z);
    let t = r.zfc.two_term.expect("two-term fit");
    let (p, q) = if t.l1_m.value < t.l2_m.value {
        ((&t.a1_n, &t.l1_m), (&t.a2_n, &t.l2_m))
    } else {
        ((&t.a2_n, &t.l2_m), (&t.a1_n, &t.l1_m))
    };
    // 3 standard errors: one draw, four parameters.
    for (e, truth) in [(p.0, a1), (p.1, l1), (q.0, a2), (q.1, l2)] {
        assert!((e.value - truth).abs() < 3.0 * e.std_error, "{} vs {truth} (se {})", e.value, e.std_error);
    }
    assert!(t.runs_z.unwrap() > -2.0, "the two-term residuals look like noise: z {:?}", t.runs_z);
}

#[test]
fn regress_measurement_files_are_parsed_with_clear_errors() {
    let c = measurements::parse("gap_m,force_n\n0.002,10\n0.001,15\n", "m.csv", Some(3e-3)).unwrap();
    assert_eq!(c[0].cooling_height_m, Some(3e-3));
    assert_eq!(c[0].gap_m, vec![0.001, 0.002], "sorted by gap");
    let e = measurements::parse("gap,force_n\n1,2\n", "m.csv", None).unwrap_err();
    assert!(e.to_string().contains("gap_mm"), "{e}");
    let e = measurements::parse("gap_mm,force_n\n1,abc\n", "m.csv", None).unwrap_err();
    assert!(e.to_string().contains("row 2") && e.to_string().contains("abc"), "{e}");
}

#[test]
fn regress_a_scenario_uses_the_fitted_support_model_file() {
    // ZFC data only: the 4.1 cart at 6.6 mm needs the repulsive law (field-cooled at 3 mm it
    // would be pulled down onto the rails, as the run would then show).
    let r = fit(&paper_like(3)[..1]);
    let dir = std::env::temp_dir().join(format!("maglaunch-fit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("support-model.toml"), r.support_model_toml("test")).unwrap();
    let text = maglaunch::scenario::presets::find("paper-longitudinal").unwrap().toml;
    let text: String = text
        .lines()
        .filter(|l| !l.starts_with("f0_n") && !l.starts_with("decay_length_m"))
        .map(|l| {
            if l.starts_with("name =") {
                format!("levitation_file = \"support-model.toml\"\n{l}\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let loaded = Scenario::from_toml(&text, "test", &[], Some(&dir)).unwrap();
    let cfg = loaded.launch().unwrap();
    assert_eq!(cfg.levitation.f0_n, Some(r.zfc.f0_n.value));
    assert_eq!(cfg.levitation.damping_ratio, Some(0.061), "the scenario's own keys stay");
    let run = loaded.build().unwrap().run().unwrap();
    assert_eq!(run.status, maglaunch::launch::RunStatus::Completed);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn regress_an_exact_fit_has_an_undefined_runs_test_not_a_nan() {
    // Three points on one exponential: every residual is (nearly) zero or of one sign, so the
    // runs test has no z. It was NaN (written as an accidental `null`); now `None` by rule,
    // and the estimates stay finite.
    let text = "gap_mm,force_n\n3,10\n4,8\n5,6.4\n";
    let curves = measurements::parse(text, "exact", None).unwrap();
    let r = fit(&curves);
    assert_eq!(r.zfc.runs_z, None);
    assert!(r.zfc.f0_n.value.is_finite() && r.zfc.f0_n.std_error.is_finite());
    let json = serde_json::to_value(&r).unwrap();
    assert!(json["zfc"]["runs_z"].is_null() && json["zfc"]["f0_n"]["std_error"].is_number());
}
