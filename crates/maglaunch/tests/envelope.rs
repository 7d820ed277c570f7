//! Stability limits by multisection over full runs, against the paper's two numbers.

use maglaunch::analysis::envelope::{find_limit, EnvelopeError, EnvelopeSpec};
use maglaunch::batch::Base;
use maglaunch::scenario::Scenario;

fn base(name: &str, overrides: &[String]) -> Base {
    Base::new(Scenario::load(name, overrides).unwrap()).unwrap()
}

fn spec(param: &str, lo: f64, hi: f64, tol: f64) -> EnvelopeSpec {
    EnvelopeSpec::new(param, lo, hi, tol)
}

#[test]
fn xval_lateral_offset_limit_is_near_the_papers_5_4_mm() {
    // Paper section 6: beyond 5.4 mm the cart derails. Ours: where the support passes the
    // lateral limit u_b of the effective rail (~5.7 mm at 2.9 mm gap). Within 5 %.
    let r =
        find_limit(&base("paper-lateral", &[]), &spec("initial.lateral_offset_m", 0.0, 0.008, 1e-5)).unwrap();
    assert!((r.limit / 5.4e-3 - 1.0).abs() < 0.05, "limit {} m", r.limit);
    assert!(r.bracket[1] - r.bracket[0] <= 1e-5);
    let fail = r.runs.iter().find(|x| x.value == r.bracket[1]).unwrap();
    assert!(fail.outcome.starts_with("derail"), "{}", fail.outcome);
}

#[test]
fn xval_longitudinal_com_limit_is_16_cm_with_a_4_mm_clearance() {
    // Paper section 6: beyond 16 cm the cart strikes the rails; docs/parameters.md: it takes a
    // contact clearance of ~4 mm. Within 5 %; without the clearance the limit is beyond 20 cm.
    let clearance = vec!["track.contact_clearance_m=0.004".to_string()];
    let r =
        find_limit(&base("paper-longitudinal", &clearance), &spec("cart.com.x_m", 0.0, 0.5, 1e-3)).unwrap();
    assert!((r.limit / 0.16 - 1.0).abs() < 0.05, "limit {} m", r.limit);
    let r = find_limit(&base("paper-longitudinal", &[]), &spec("cart.com.x_m", 0.0, 0.5, 1e-3)).unwrap();
    assert!(r.limit > 0.2, "limit {} m", r.limit);
}

#[test]
fn regress_envelope_is_the_same_on_one_thread_and_on_many() {
    let s = spec("initial.lateral_offset_m", 0.0, 0.008, 1e-4);
    // Two explicit pools, so that the comparison holds something on a one-CPU machine too.
    let pool = |n| rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
    let (one, four) = (pool(1), pool(4));
    assert_eq!((one.current_num_threads(), four.current_num_threads()), (1, 4));
    let a = one.install(|| find_limit(&base("paper-lateral", &[]), &s).unwrap());
    let b = four.install(|| find_limit(&base("paper-lateral", &[]), &s).unwrap());
    assert!(a.runs.len() > 2, "the search ran rounds beyond its two ends");
    assert_eq!(a, b);
}

#[test]
fn regress_brackets_that_do_not_bracket_are_errors() {
    let e = find_limit(&base("paper-lateral", &[]), &spec("initial.lateral_offset_m", 0.007, 0.008, 1e-4))
        .unwrap_err();
    assert!(matches!(e, EnvelopeError::LowerFails { .. }), "{e}");
    let e = find_limit(&base("paper-lateral", &[]), &spec("initial.lateral_offset_m", 0.0, 0.001, 1e-4))
        .unwrap_err();
    assert!(matches!(e, EnvelopeError::UpperPasses { .. }), "{e}");
    let e = find_limit(&base("paper-lateral", &[]), &spec("cart.mass_kgg", 0.0, 1.0, 1e-2)).unwrap_err();
    assert!(matches!(e, EnvelopeError::Scenario { .. }) && e.to_string().contains("mass_kgg"), "{e}");
}

#[test]
fn regress_the_lateral_limit_is_not_monotone_and_the_scan_reports_every_change() {
    // 2 s runs of the detached cart derail in a narrow band (4.375-4.427 mm), pass again
    // above it, and derail for good beyond 5.607 mm. A bisection from 0..8 mm sees only the
    // last; a scan every 0.025 mm finds all three changes, each refined to 1 um.
    use maglaunch::analysis::envelope::TransitionKind::{FailToPass, PassToFail};
    let s = EnvelopeSpec { scan_points: 81, ..spec("initial.lateral_offset_m", 0.004, 0.006, 1e-6) };
    let r = find_limit(&base("paper-lateral", &[]), &s).unwrap();
    let kinds: Vec<_> = r.transitions.iter().map(|t| t.kind).collect();
    assert_eq!(kinds, [PassToFail, FailToPass, PassToFail], "{:#?}", r.transitions);
    let at = |k: usize| r.transitions[k].bracket;
    assert!(
        (at(0)[0] - 4.375e-3).abs() < 5e-6 && (at(1)[1] - 4.427e-3).abs() < 5e-6,
        "{:?} {:?}",
        at(0),
        at(1)
    );
    assert!((at(2)[0] - 5.607e-3).abs() < 5e-6, "{:?}", at(2));
    assert!(r.transitions.iter().all(|t| t.bracket[1] - t.bracket[0] <= 1e-6));
    assert_eq!(r.limit, at(0)[0], "the limit is the first value beyond which a run fails");
    assert!((r.scan_spacing - 2.5e-5).abs() < 1e-12 && r.run_length_s == 2.0);
    // The default scan (every 0.5 mm over 0..8 mm) misses the band, and says how coarse it was.
    let coarse =
        find_limit(&base("paper-lateral", &[]), &spec("initial.lateral_offset_m", 0.0, 0.008, 1e-5)).unwrap();
    assert_eq!(coarse.transitions.len(), 1);
    assert!((coarse.scan_spacing - 5e-4).abs() < 1e-12);
}

#[test]
fn regress_the_limit_is_found_for_the_stated_run_length() {
    // A slow yaw instability: over 20 s the cart derails from 4.36 mm, below the 2 s band.
    let s = |t: f64| EnvelopeSpec {
        scan_points: 11,
        run_length_s: Some(t),
        ..spec("initial.lateral_offset_m", 0.004, 0.0045, 1e-5)
    };
    let long = find_limit(&base("paper-lateral", &[]), &s(20.0)).unwrap();
    let short = find_limit(&base("paper-lateral", &[]), &s(2.0)).unwrap();
    assert_eq!((long.run_length_s, short.run_length_s), (20.0, 2.0));
    assert!((long.limit - 4.356e-3).abs() < 2e-5, "20 s: {}", long.limit);
    assert!((short.limit - 4.375e-3).abs() < 2e-5, "2 s: {}", short.limit);
    assert!(long.limit < short.limit);
    let late = long
        .runs
        .iter()
        .filter(|r| !r.passed)
        .any(|r| r.outcome.contains("derail at") && !r.outcome.contains("at 1."));
    assert!(late, "the 20 s runs fail after 2 s: {:?}", long.runs);
    let e = find_limit(&base("paper-lateral", &[]), &s(-1.0)).unwrap_err();
    assert!(e.to_string().contains("run length = -1.0 s"), "{e}");
}
