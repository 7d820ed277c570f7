//! Stability limits by multisection over full runs, against the paper's two numbers.

use maglaunch::analysis::envelope::{find_limit, EnvelopeError, EnvelopeSpec};
use maglaunch::scenario::{Scenario, ScenarioError};

fn loader(name: &'static str) -> impl Fn(&[String]) -> Result<Scenario, ScenarioError> + Sync {
    move |o: &[String]| Scenario::load(name, o)
}

fn spec(param: &str, lo: f64, hi: f64, tol: f64) -> EnvelopeSpec {
    EnvelopeSpec { param: param.into(), lo, hi, tol, points_per_round: 3 }
}

#[test]
fn xval_lateral_offset_limit_is_near_the_papers_5_4_mm() {
    // Paper section 6: beyond 5.4 mm the cart derails. Ours: where the support passes the
    // lateral limit u_b of the effective rail (~5.7 mm at 2.9 mm gap). Within 5 %.
    let r = find_limit(&loader("paper-lateral"), &[], &spec("initial.lateral_offset_m", 0.0, 0.008, 1e-5))
        .unwrap();
    assert!((r.limit / 5.4e-3 - 1.0).abs() < 0.05, "limit {} m", r.limit);
    assert!(r.bracket[1] - r.bracket[0] <= 1e-5);
    let fail = r.runs.iter().find(|x| x.value == r.bracket[1]).unwrap();
    assert!(fail.outcome.starts_with("derail"), "{}", fail.outcome);
}

#[test]
fn xval_longitudinal_com_limit_is_16_cm_with_a_4_mm_clearance() {
    // Paper section 6: beyond 16 cm the cart strikes the rails; parameters.md: it takes a
    // contact clearance of ~4 mm. Within 5 %; without the clearance the limit is beyond 20 cm.
    let clearance = vec!["track.contact_clearance_m=0.004".to_string()];
    let r =
        find_limit(&loader("paper-longitudinal"), &clearance, &spec("cart.com.x_m", 0.0, 0.5, 1e-3)).unwrap();
    assert!((r.limit / 0.16 - 1.0).abs() < 0.05, "limit {} m", r.limit);
    let r = find_limit(&loader("paper-longitudinal"), &[], &spec("cart.com.x_m", 0.0, 0.5, 1e-3)).unwrap();
    assert!(r.limit > 0.2, "limit {} m", r.limit);
}

#[test]
fn regress_envelope_is_the_same_on_one_thread_and_on_many() {
    let s = spec("initial.lateral_offset_m", 0.0, 0.008, 1e-4);
    // Two explicit pools, so that the comparison holds something on a one-CPU machine too.
    let pool = |n| rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
    let (one, four) = (pool(1), pool(4));
    assert_eq!((one.current_num_threads(), four.current_num_threads()), (1, 4));
    let a = one.install(|| find_limit(&loader("paper-lateral"), &[], &s).unwrap());
    let b = four.install(|| find_limit(&loader("paper-lateral"), &[], &s).unwrap());
    assert!(a.runs.len() > 2, "the search ran rounds beyond its two ends");
    assert_eq!(a, b);
}

#[test]
fn regress_brackets_that_do_not_bracket_are_errors() {
    let e = find_limit(&loader("paper-lateral"), &[], &spec("initial.lateral_offset_m", 0.007, 0.008, 1e-4))
        .unwrap_err();
    assert!(matches!(e, EnvelopeError::LowerFails { .. }), "{e}");
    let e = find_limit(&loader("paper-lateral"), &[], &spec("initial.lateral_offset_m", 0.0, 0.001, 1e-4))
        .unwrap_err();
    assert!(matches!(e, EnvelopeError::UpperPasses { .. }), "{e}");
    let e = find_limit(&loader("paper-lateral"), &[], &spec("cart.mass_kgg", 0.0, 1.0, 1e-2)).unwrap_err();
    assert!(matches!(e, EnvelopeError::Scenario { .. }) && e.to_string().contains("mass_kgg"), "{e}");
}
