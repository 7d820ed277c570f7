//! Every run kind against our own committed past output (`data/regress/`): the cart presets,
//! a takeoff and a free flight, every 50th row, all channels of the channel table.
//! Regenerate after an intended change of the physics with
//! `MAGLAUNCH_BLESS=1 cargo test -p maglaunch --test regress_output` and say why in the commit.
//! Tolerance `1e-8 + 1e-6 |value|`: far above solver noise at rtol 1e-8 between builds of the
//! same arithmetic (~1e-10), far below any change of the model (a 1e-4 change in any parameter
//! shows). A change of floating-point evaluation order (a faster RHS) changes the step
//! sequence and with it the solution by up to the solver's own global error, which for the
//! lateral oscillation reaches 1e-8 m and 3e-6 m/s^2: re-bless then, after checking at
//! `solver.rtol=1e-12` that old and new agree far closer (2e-11 m in lateral position against
//! the code before the run surface, 3fbf551, when the track-frame load sum and the rearranged
//! rigid-body accelerations came in).

use maglaunch::launch::RunResult;
use maglaunch::output::{channels_of, Channel};
use maglaunch::scenario::load_simulation;
use std::path::Path;

#[test]
fn regress_paper_longitudinal_matches_committed_output() {
    check_against_committed("paper-longitudinal");
}

#[test]
fn regress_paper_lateral_matches_committed_output() {
    check_against_committed("paper-lateral");
}

#[test]
fn regress_paper_takeoff_calm_matches_committed_output() {
    check_against_committed("paper-takeoff-calm");
}

#[test]
fn regress_free_flight_glide_matches_committed_output() {
    check_against_committed("free-flight-glide");
}

/// Every 50th row: `None` where a channel's body has no row.
fn rows(run: &RunResult, channels: &[&Channel]) -> Vec<Vec<Option<f64>>> {
    (0..run.len()).step_by(50).map(|i| channels.iter().map(|c| c.value(run, i)).collect()).collect()
}

fn check_against_committed(preset: &str) {
    let run = load_simulation(preset, &[]).unwrap().run().unwrap();
    let channels = channels_of(&run);
    let rows = rows(&run, &channels);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/regress/{preset}.csv"));
    if std::env::var_os("MAGLAUNCH_BLESS").is_some() {
        let mut text = channels.iter().map(|c| c.name).collect::<Vec<_>>().join(",") + "\n";
        for r in &rows {
            let cells: Vec<String> =
                r.iter().map(|v| v.map_or(String::new(), |v| format!("{v:e}"))).collect();
            text += &(cells.join(",") + "\n");
        }
        std::fs::write(&path, text).unwrap();
    }
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    // Compared by name: channels added since the file was made are not in it; a channel that
    // was removed or renamed fails here.
    let committed: Vec<&str> = lines.next().unwrap().split(',').collect();
    let index: Vec<usize> = committed
        .iter()
        .map(|c| channels.iter().position(|k| k.name == *c).unwrap_or_else(|| panic!("channel {c} is gone")))
        .collect();
    let expected: Vec<Vec<Option<f64>>> =
        lines.map(|l| l.split(',').map(|v| (!v.is_empty()).then(|| v.parse().unwrap())).collect()).collect();
    assert!(expected.len() > 10, "{preset}: the committed file has rows");
    assert_eq!(expected.len(), rows.len(), "{preset}: row count");
    for (got, want) in rows.iter().zip(&expected) {
        for ((w, &k), name) in want.iter().zip(&index).zip(&committed) {
            match (got[k], *w) {
                (Some(g), Some(w)) => {
                    assert!(
                        (g - w).abs() <= 1e-8 + 1e-6 * w.abs(),
                        "{preset} t = {:?}: {name} = {g}, committed {w}",
                        got[0]
                    )
                }
                (None, None) => {}
                (g, w) => panic!("{preset} t = {:?}: {name} is {g:?}, committed {w:?}", got[0]),
            }
        }
    }
}
