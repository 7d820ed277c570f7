//! The paper's section 4.1 numbers (Electronics 2023, 12, 2883), reproduced by the
//! `paper-longitudinal` preset with docs/parameters.md's reconstruction, and a check that the
//! claims table is computed from the run, not typed in.

use maglaunch::analysis::paper::longitudinal_claims;
use maglaunch::scenario::load_simulation;

#[test]
fn xval_paper_section_4_1_claims_are_reproduced() {
    let sim = load_simulation("paper-longitudinal", &[]).unwrap();
    let run = sim.run().unwrap();
    let claims = longitudinal_claims(&sim, &run);
    assert_eq!(claims.len(), 9);
    for c in &claims {
        // Tolerance per claim: the paper's printed precision, at least 1 % (analysis::paper).
        assert!(
            c.reproduced(),
            "{}: paper {} {}, ours {} (tolerance {})",
            c.claim,
            c.paper,
            c.unit,
            c.ours,
            c.tolerance
        );
    }
}

#[test]
fn regress_claims_follow_the_parameters() {
    // 30 N instead of 20 N: 1.5 x the distance, the claims table must see it.
    let o =
        vec!["motor.thrust_profile=[{until_s = 1.0, thrust_n = 30.0}, {until_s = 2.0, thrust_n = -30.0}]"
            .to_string()];
    let sim = load_simulation("paper-longitudinal", &o).unwrap();
    let claims = longitudinal_claims(&sim, &sim.run().unwrap());
    let distance = claims.iter().find(|c| c.claim.starts_with("distance")).unwrap();
    assert!((distance.ours - 1.5 * 14.2045).abs() < 0.01, "{}", distance.ours);
    assert!(!distance.reproduced());
}
