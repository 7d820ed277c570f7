//! The paper presets against our own committed past output (`data/regress/`), every 50 ms,
//! all channels. Regenerate after an intended change of the physics with
//! `MAGLAUNCH_BLESS=1 cargo test -p maglaunch --test regress_output` and say why in the commit.
//! Tolerance `1e-8 + 1e-6 |value|`: far above solver noise at rtol 1e-8 between builds
//! (~1e-10), far below any change of the model (a 1e-4 change in any parameter shows).

use maglaunch::output::{cart_row, CART_COLUMNS};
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

fn check_against_committed(preset: &str) {
    let run = load_simulation(preset, &[]).unwrap().run().unwrap();
    let rows: Vec<Vec<f64>> = run.samples.iter().step_by(50).map(|o| cart_row(o).to_vec()).collect();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/regress/{preset}.csv"));
    if std::env::var_os("MAGLAUNCH_BLESS").is_some() {
        let mut text = CART_COLUMNS.join(",") + "\n";
        for r in &rows {
            text += &(r.iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(",") + "\n");
        }
        std::fs::write(&path, text).unwrap();
    }
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    // Compared by name: columns added since the file was made are not in it; a column that
    // was removed or renamed fails here.
    let committed: Vec<&str> = lines.next().unwrap().split(',').collect();
    let index: Vec<usize> = committed
        .iter()
        .map(|c| CART_COLUMNS.iter().position(|k| k == c).unwrap_or_else(|| panic!("column {c} is gone")))
        .collect();
    let expected: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(expected.len(), rows.len());
    for (got, want) in rows.iter().zip(&expected) {
        for ((w, &k), name) in want.iter().zip(&index).zip(&committed) {
            let g = got[k];
            assert!((g - w).abs() <= 1e-8 + 1e-6 * w.abs(), "t = {}: {name} = {g}, committed {w}", got[0]);
        }
    }
}
