//! The `maglaunch` binary as a user runs it: outputs, messages and exit codes
//! (0 ok, 1 failure event, 2 bad input or error, 130 interrupted).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn maglaunch(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_maglaunch")).args(args).output().unwrap()
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("maglaunch-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn regress_run_writes_timeseries_and_summary() {
    let out = temp_dir("run");
    let o = maglaunch(&["run", "paper-longitudinal", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("t_s,cart_x_m,cart_y_m,cart_h_m,cart_vx_m_s,cart_vy_m_s,cart_vh_m_s,cart_ax_m_s2,cart_ah_m_s2,cart_roll_rad,cart_pitch_rad,cart_yaw_rad,cart_p_rad_s,cart_q_rad_s,cart_r_rad_s,gap_fl_m,gap_fr_m,gap_rl_m,gap_rr_m,lev_force_n,thrust_n"));
    // 1 kHz over 2 s: 2001 rows plus the header.
    assert_eq!(csv.lines().count(), 2002);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["scenario"], "paper-longitudinal");
    assert_eq!(summary["status"], "completed");
    for key in ["method", "rtol", "atol", "rhs_evals", "steps_accepted", "steps_rejected"] {
        assert!(!summary["solver"][key].is_null(), "solver.{key}");
    }
    assert!(summary["solver"]["wall_s"].is_null(), "the wall time is provenance, not data");
    assert!(summary["events"].is_array());
    assert_eq!(summary["phases"][0]["phase"], "cart");
    let provenance: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("provenance.json")).unwrap()).unwrap();
    for key in ["version", "commit", "command", "scenario_origin", "overrides", "created_utc", "wall_s"] {
        assert!(!provenance[key].is_null(), "provenance.{key}: {provenance}");
    }
    assert!(out.join("scenario.toml").exists());
    let parent = out.parent().unwrap();
    let leftovers: Vec<_> = std::fs::read_dir(parent)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("maglaunch-cli-run") && (n.contains(".partial") || n.contains(".old")))
        .collect();
    assert!(leftovers.is_empty(), "staging directories left: {leftovers:?}");
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn regress_failure_event_exits_1() {
    let out = temp_dir("fail");
    let o = maglaunch(&[
        "run",
        "paper-longitudinal",
        "--set",
        "cart.mass_kg=11.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("rail_contact"));
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"failed\""), "{summary}");
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn regress_lateral_offset_of_7_mm_derails_with_exit_1() {
    let out = temp_dir("derail");
    let o = maglaunch(&[
        "run",
        "paper-lateral",
        "--set",
        "initial.lateral_offset_m=0.007",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("derail"));
    let again =
        ["run", "paper-lateral", "--set", "initial.lateral_offset_m=0.004", "--out", out.to_str().unwrap()];
    let o = maglaunch(&again);
    assert_eq!(o.status.code(), Some(2), "a full directory is not overwritten silently");
    assert!(text(&o.stderr).contains("--force"), "{}", text(&o.stderr));
    let o = maglaunch(&[&again[..], &["--force"]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn regress_envelope_writes_the_limit_beside_the_papers() {
    let out = temp_dir("envelope");
    let o = maglaunch(&["envelope", "paper-lateral", "--tol", "1e-4", "--out", out.to_str().unwrap()]);
    assert!(
        text(&o.stdout).contains("changes of outcome found by a scan every 0.000500"),
        "{}",
        text(&o.stdout)
    );
    assert!(text(&o.stdout).contains("runs of 2 s"), "{}", text(&o.stdout));
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let stdout = text(&o.stdout);
    assert!(
        stdout.contains("initial.lateral_offset_m: limit") && stdout.contains("paper: 0.0054"),
        "{stdout}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("envelope.json")).unwrap()).unwrap();
    assert_eq!(json["param"], "initial.lateral_offset_m");
    assert!(json["limit"].as_f64().unwrap() > 0.005 && json["runs"].as_array().unwrap().len() > 5);
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn xval_fit_levitation_on_the_shipped_synthetic_measurements() {
    // reference/synthetic-levitation: F0 = 28.42 N, lambda = 3.131 mm, z0 = 5.2 mm (+ noise).
    let out = temp_dir("fit");
    let csv =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../reference/synthetic-levitation/measurements.csv");
    let o = maglaunch(&["fit", "levitation", csv.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let fit: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fit.json")).unwrap()).unwrap();
    let covers = |e: &serde_json::Value, truth: f64| {
        (e["value"].as_f64().unwrap() - truth).abs() <= e["ci95"].as_f64().unwrap()
    };
    assert!(covers(&fit["zfc"]["f0_n"], 28.42) && covers(&fit["zfc"]["decay_length_m"], 3.131e-3), "{fit}");
    assert!(covers(&fit["fc"][0]["image_distance_m"], 5.2e-3), "{fit}");
    assert!(std::fs::read_to_string(out.join("support-model.toml")).unwrap().contains("[levitation]"));
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn regress_plot_draws_the_standard_figures_and_overlays() {
    let (a, b) = (temp_dir("plot-a"), temp_dir("plot-b"));
    assert_eq!(
        maglaunch(&["run", "paper-longitudinal", "--out", a.to_str().unwrap()]).status.code(),
        Some(0)
    );
    let set = ["run", "paper-longitudinal", "--set", "cart.com.x_m=0.15", "--out", b.to_str().unwrap()];
    assert_eq!(maglaunch(&set).status.code(), Some(0));
    let o = maglaunch(&["plot", a.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    for f in ["trajectory", "speeds", "accelerations", "attitude", "gaps", "forces"] {
        assert!(a.join(format!("{f}.png")).exists(), "{f}");
    }
    let svg = a.join("overlay.svg");
    let o = maglaunch(&[
        "plot",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--figure",
        "gaps",
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    // An overlay never replaces a run's own figures: it is named after the other runs.
    let own = std::fs::read(a.join("gaps.png")).unwrap();
    let o = maglaunch(&["plot", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let b_name = b.file_name().unwrap().to_string_lossy().into_owned();
    assert!(a.join(format!("gaps_vs_{b_name}.png")).exists(), "{}", text(&o.stdout));
    assert_eq!(std::fs::read(a.join("gaps.png")).unwrap(), own, "the overlay overwrote a's gaps.png");
    let o = maglaunch(&[
        "plot",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--diff",
        "--label",
        "base",
        "--label",
        "aft",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(a.join("speeds_diff_vs_aft.png").exists() && a.join("trajectory_diff_vs_aft.png").exists());
    let o = maglaunch(&["plot", a.to_str().unwrap(), "--figure", "nonsense"]);
    assert_eq!(o.status.code(), Some(2));
    // Refused by the argument parser, which lists the plot crate's figures.
    assert!(
        text(&o.stderr).contains("invalid value 'nonsense' for '--figure <FIGURE>'")
            && text(&o.stderr).contains("possible values: trajectory, speeds, accelerations"),
        "{}",
        text(&o.stderr)
    );
    let o = maglaunch(&["plot", a.to_str().unwrap(), b.to_str().unwrap(), "--label", "one"]);
    assert_eq!(o.status.code(), Some(2), "one label for two runs");
    let o = maglaunch(&[
        "plot",
        a.to_str().unwrap(),
        "--figure",
        "attitude",
        "--degrees",
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(std::fs::read_to_string(&svg).unwrap().contains("roll [deg]"));
    std::fs::remove_dir_all(&a).unwrap();
    std::fs::remove_dir_all(&b).unwrap();
}

#[test]
fn regress_modes_prints_the_trim_and_the_modes_and_refuses_what_it_cannot_do() {
    let o = maglaunch(&["modes", "paper-longitudinal", "--at", "2.5"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("pitch -0.00") && out.contains("heave") && out.contains("zeta"), "{out}");
    let o =
        maglaunch(&["modes", "paper-lateral", "--json", "--set", "levitation.field.lateral_pinning=full"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&text(&o.stdout)).unwrap();
    let sway = v["modes"].as_array().unwrap().iter().find(|m| m["dominant"][0][0] == "sway").unwrap();
    assert!((sway["frequency_hz"].as_f64().unwrap() - 8.46).abs() < 0.05, "{sway}");
    assert_eq!(v["a_matrix"].as_array().unwrap().len(), 12);
    let o = maglaunch(&["modes", "free-flight-glide"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    for name in ["steady glide", "short_period", "phugoid", "dutch_roll", "roll_subsidence", "spiral"] {
        assert!(out.contains(name), "{name}: {out}");
    }
    // A takeoff before the release: the cart carrying the UAV. Closed-form law
    // F = f0 exp(-h / d) per support: the assembly (2.80 + 1.27 kg) floats at
    // h = d ln(4 f0 / (M g)), and heaves at sqrt(g / d) / 2 pi, damped by zeta = 0.061.
    let o = maglaunch(&["modes", "paper-takeoff-calm", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&text(&o.stdout)).unwrap();
    let (f0, d, m, g, zeta): (f64, f64, f64, f64, f64) = (28.42, 0.003131, 2.80 + 1.27, 9.80665, 0.061);
    let height = d * (4.0 * f0 / (m * g)).ln();
    let trim_h = v["trim"]["height_m"].as_f64().unwrap();
    assert!((trim_h - height).abs() < 2e-6, "trim height {trim_h} m, the law's {height} m");
    let heave = v["modes"].as_array().unwrap().iter().find(|m| m["dominant"][0][0] == "heave").unwrap();
    let f = (g / d).sqrt() / (2.0 * std::f64::consts::PI) * (1.0 - zeta * zeta).sqrt();
    let got = heave["frequency_hz"].as_f64().unwrap();
    assert!((got / f - 1.0).abs() < 2e-3, "heave {got} Hz, the law's {f} Hz");
    let o = maglaunch(&["modes", "paper-lateral", "--at=-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("--at -1 is out of range"), "{}", text(&o.stderr));
}

#[test]
fn regress_a_closed_output_pipe_ends_the_program_quietly() {
    // `maglaunch modes ... | head -1`: the reader is gone before the output is written.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_maglaunch"))
        .args(["modes", "free-flight-glide"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let stderr = text(&o.stderr);
    assert!(!stderr.contains("panicked") && !stderr.contains("Broken pipe"), "{stderr}");
    // A reader that left is not an error of ours: the program ends as Unix tools do (by
    // SIGPIPE, as `yes | head` does) or with 0, silently: no panic (101), no error (2).
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        assert!(o.status.signal() == Some(13) || o.status.code() == Some(0), "{:?}: {stderr}", o.status);
    }
    assert!(stderr.trim().is_empty(), "{stderr}");
}

#[test]
fn regress_view_writes_one_self_contained_replay_page() {
    let run = temp_dir("view");
    assert_eq!(
        maglaunch(&["run", "paper-gust-headwind", "--out", run.to_str().unwrap()]).status.code(),
        Some(0)
    );
    let o = maglaunch(&["view", run.to_str().unwrap(), "--exaggeration", "20"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let page = std::fs::read_to_string(run.join("replay.html")).unwrap();
    // The libraries and the data are inlined: scripts without src, no stylesheet links.
    assert!(page.contains("window.THREE={") && page.contains("var uPlot="), "three.js and uPlot inlined");
    assert!(!page.contains("<script src") && !page.contains("<link"), "nothing loaded from elsewhere");
    let data = &page[page.find("id=\"run-data\"").unwrap()..];
    let data = &data[data.find('>').unwrap() + 1..data.find("</script>").unwrap()];
    let v: serde_json::Value = serde_json::from_str(data).unwrap();
    assert_eq!(v["exaggeration"], 20.0);
    assert!((v["separation_t_s"].as_f64().unwrap() - 2.17).abs() < 0.05);
    assert_eq!(v["geometry"]["track_length_m"], 100.0);
    let wind = v["columns"]["wind_x_m_s"].as_array().unwrap();
    assert_eq!(wind.len(), v["columns"]["t_s"].as_array().unwrap().len());
    assert!(wind.iter().any(|w| w.as_f64().unwrap() < -4.9), "the gust's wind is in the data");
    let o = maglaunch(&["view", run.to_str().unwrap(), "--exaggeration", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("--exaggeration 0 is out of range"), "{}", text(&o.stderr));
    let o = maglaunch(&["view", run.join("timeseries.csv").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "a file is not a run directory");
    std::fs::remove_dir_all(&run).unwrap();
}

#[test]
fn regress_plot_refuses_an_empty_run_and_a_directory_that_is_not_a_run() {
    let (empty, not_run) = (temp_dir("plot-empty"), temp_dir("plot-not-a-run"));
    std::fs::create_dir_all(&not_run).unwrap();
    std::fs::write(not_run.join("notes.txt"), "hello").unwrap();
    let o = maglaunch(&["plot", not_run.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("is not a run directory"), "{}", text(&o.stderr));
    assert!(!not_run.join("trajectory.png").exists());
    assert_eq!(
        maglaunch(&["run", "paper-longitudinal", "--out", empty.to_str().unwrap()]).status.code(),
        Some(0)
    );
    let csv = std::fs::read_to_string(empty.join("timeseries.csv")).unwrap();
    std::fs::write(empty.join("timeseries.csv"), csv.lines().next().unwrap()).unwrap();
    std::fs::remove_file(empty.join("trajectory.png")).ok();
    let o = maglaunch(&["plot", empty.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stdout));
    assert!(text(&o.stderr).contains("has no rows"), "{}", text(&o.stderr));
    assert!(!empty.join("trajectory.png").exists(), "no empty figure");
    std::fs::remove_dir_all(&empty).unwrap();
    std::fs::remove_dir_all(&not_run).unwrap();
}

#[test]
fn regress_free_flight_runs_alone_and_ground_contact_exits_1() {
    let out = temp_dir("free");
    let o = maglaunch(&["run", "free-flight-glide", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(csv.lines().next().unwrap().starts_with("t_s,attached,uav_x_m"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    // The trimmed glide: flight-path angle -atan(CD/CL) = -0.134 rad.
    assert!(
        (summary["uav_metrics"]["final_flight_path_angle_rad"].as_f64().unwrap() + 0.134).abs() < 0.005,
        "{summary}"
    );
    let o = maglaunch(&[
        "run",
        "free-flight-glide",
        "--set",
        "free_flight.height_m=3",
        "--out",
        out.to_str().unwrap(),
        "--force",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stdout));
    let o = maglaunch(&["validate", "free-flight-glide", "--set", "free_flight.height_m=-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("free_flight.height_m = -1"), "{}", text(&o.stderr));
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn regress_bad_input_exits_2_with_every_problem() {
    let bad = Path::new(env!("CARGO_MANIFEST_DIR")).join("../maglaunch/tests/data/bad/many-problems.toml");
    let o = maglaunch(&["validate", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    for field in
        ["cart.mass_kg = -1.408", "cart.inertia_kg_m2", "simulation.t_end_s = -1", "solver.rtol = 0.5"]
    {
        assert!(err.contains(field), "missing {field} in:\n{err}");
    }
    let o =
        maglaunch(&["run", "paper-longitudinal", "--set", "solver.rtol=nan", "--out", "/nonexistent/never"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("solver.rtol = NaN"), "{}", text(&o.stderr));
    let o = maglaunch(&["run", "no-such-preset"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("no preset or file `no-such-preset`"));
}

#[test]
fn regress_validate_accepts_shipped_scenarios_and_presets_lists_them() {
    // `presets` lists every built-in scenario once, with its summary, in the library's order;
    // `validate` accepts each shipped file by path and names it valid.
    let o = maglaunch(&["presets"]);
    assert_eq!(o.status.code(), Some(0));
    let listed: Vec<String> =
        text(&o.stdout).lines().map(|l| l.split_whitespace().next().unwrap().into()).collect();
    let presets = maglaunch::scenario::presets::PRESETS;
    assert_eq!(listed, presets.iter().map(|p| p.name).collect::<Vec<_>>());
    for (line, p) in text(&o.stdout).lines().zip(presets) {
        assert!(line.ends_with(p.summary), "{line}");
        let file =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(format!("{}.toml", p.name));
        let o = maglaunch(&["validate", file.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{}: {}", p.name, text(&o.stderr));
        assert!(text(&o.stdout).contains(&format!("valid (scenario `{}`)", p.name)), "{}", text(&o.stdout));
    }
    // And refuses an invalid one (exit 2), so that exit 0 above means something.
    let o = maglaunch(&["validate", "paper-longitudinal", "--set", "cart.mass_kg=-1"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stdout));
}

#[test]
fn xval_paper_command_prints_claims_and_unreproducible_ones() {
    let out = temp_dir("paper");
    let o = maglaunch(&["paper", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let stdout = text(&o.stdout);
    assert!(stdout.contains("distance travelled after 2 s"));
    assert!(
        stdout.contains("lateral oscillation period") && stdout.contains("separation time, calm air"),
        "{stdout}"
    );
    // The headline counts predicted claims only: at least the 14 of 15 reproduced today.
    let line = stdout
        .lines()
        .find(|l| l.contains(" predicted claims reproduced"))
        .unwrap_or_else(|| panic!("{stdout}"));
    let words: Vec<&str> = line.split_whitespace().collect();
    let (reproduced, total): (usize, usize) = (words[0].parse().unwrap(), words[2].parse().unwrap());
    assert!(total >= 15 && reproduced >= 14, "{line}");
    assert!(line.contains("fit targets") && line.contains("inputs"), "{line}");
    // claims.json: each claim's kind and verdict; the verdict is the tolerance's.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("claims.json")).unwrap()).unwrap();
    let claims = json["claims"].as_array().unwrap();
    assert!(claims.len() >= 32);
    for c in claims {
        let kind = c["kind"].as_str().unwrap();
        assert!(["input", "fitted", "predicted"].contains(&kind), "{c}");
        if !c["sign_only"].as_bool().unwrap() {
            let (p, o, t) =
                (c["paper"].as_f64().unwrap(), c["ours"].as_f64().unwrap(), c["tolerance"].as_f64().unwrap());
            assert_eq!(c["reproduced"].as_bool().unwrap(), (o - p).abs() <= t, "{c}");
        }
    }
    let predicted = claims.iter().filter(|c| c["kind"] == "predicted").count();
    assert_eq!(predicted, total, "the headline counts exactly the predicted claims");
    let kind_of = |needle: &str| {
        claims.iter().find(|c| c["claim"].as_str().unwrap().contains(needle)).unwrap()["kind"].clone()
    };
    assert_eq!(kind_of("maximum height"), "fitted", "the damping ratio is fitted to 7.16 mm");
    assert_eq!(kind_of("lateral amplitude"), "input", "the run starts 2 mm off centre");
    assert_eq!(kind_of("distance travelled after 2 s"), "predicted");
    // The roll phase is one claim (read in words), not also an unreproducible one.
    let roll: Vec<&serde_json::Value> =
        claims.iter().filter(|c| c["claim"].as_str().unwrap().contains("antiphase")).collect();
    assert_eq!(roll.len(), 1);
    assert!(roll[0]["claim"].as_str().unwrap().contains("the side the cart moves toward"));
    assert!(json["unreproducible"]
        .as_array()
        .unwrap()
        .iter()
        .all(|u| !u["claim"].as_str().unwrap().contains("antiphase")));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("with \\|y\\|") && !md.contains("with |y|"), "`|y|` escaped in the table");
    assert!(md.contains("| tolerance | kind |") && md.contains("+-0.05 (2.3 %)"), "tolerances shown");
    assert!(!stdout.contains("Not simulated yet"), "every section is simulated");
    assert!(stdout.contains("17.3 mm") && stdout.contains("16 cm"));
    assert!(out.join("claims.json").exists() && out.join("paper-longitudinal/summary.json").exists());
    for f in [
        "report.md",
        "report.html",
        "fig07_position_velocity.png",
        "fig13_lateral_motion.png",
        "fig13_lateral_motion.svg",
        "fig17_gust.svg",
        "paper-lateral/lateral.png",
        "paper-lateral/lateral.svg",
    ] {
        assert!(out.join(f).exists(), "missing {f}");
    }
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn regress_a_run_directory_reproduces_itself_byte_for_byte() {
    let (a, b) = (temp_dir("repro-a"), temp_dir("repro-b"));
    let first = [
        "run",
        "paper-takeoff-calm",
        "--set",
        "uav.mount.incidence_deg=2.3",
        "--set",
        "wind.constant_m_s=[-1.0, 0.0, 0.0]",
    ];
    let o = maglaunch(&[&first[..], &["--out", a.to_str().unwrap()]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let resolved = a.join("scenario.toml");
    let o = maglaunch(&["run", resolved.to_str().unwrap(), "--out", b.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    for f in ["timeseries.csv", "summary.json", "scenario.toml"] {
        let (x, y) = (std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap());
        assert!(x == y, "{f} differs between the run and its reproduction");
    }
    // The override is in the resolved file and in the provenance, with every default.
    let toml = std::fs::read_to_string(&resolved).unwrap();
    assert!(toml.contains("incidence_deg = 2.3") && toml.contains("length_m = 100.0"), "{toml}");
    let p: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("provenance.json")).unwrap()).unwrap();
    assert_eq!(p["overrides"][0], "uav.mount.incidence_deg=2.3");
    std::fs::remove_dir_all(&a).unwrap();
    std::fs::remove_dir_all(&b).unwrap();
}

#[test]
fn regress_without_out_variants_of_a_scenario_get_directories_of_their_own() {
    let cwd = temp_dir("default-out");
    std::fs::create_dir_all(&cwd).unwrap();
    let run = |sets: &[&str]| {
        let mut args = vec!["run", "paper-longitudinal"];
        sets.iter().for_each(|s| args.extend(["--set", s]));
        let o = Command::new(env!("CARGO_BIN_EXE_maglaunch")).args(&args).current_dir(&cwd).output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o.stderr));
        // The directory it chose, from its `wrote DIR/summary.json` line.
        let stdout = text(&o.stdout);
        let line = stdout.lines().find(|l| l.trim().starts_with("wrote ") && l.ends_with("summary.json"));
        let path =
            line.unwrap_or_else(|| panic!("no wrote line: {stdout}")).trim().trim_start_matches("wrote ");
        Path::new(path).parent().unwrap().to_str().unwrap().to_owned()
    };
    let plain = run(&["simulation.output_rate_hz=10"][..0]);
    assert_eq!(plain, "out/paper-longitudinal");
    let short = run(&["simulation.t_end_s=0.1"]);
    let shorter = run(&["simulation.t_end_s=0.05"]);
    let two = run(&["simulation.t_end_s=0.1", "cart.mass_kg=1.5"]);
    for dir in [&short, &shorter, &two] {
        assert!(dir.starts_with("out/paper-longitudinal-") && dir.len() == plain.len() + 9, "{dir}");
        assert!(cwd.join(dir).join("timeseries.csv").exists(), "{dir}");
    }
    assert!(short != shorter && short != two && shorter != two, "{short} {shorter} {two}");
    // The same variant again finds its own directory (and refuses to overwrite it).
    let again = Command::new(env!("CARGO_BIN_EXE_maglaunch"))
        .args(["run", "paper-longitudinal", "--set", "simulation.t_end_s=0.1"])
        .current_dir(&cwd)
        .output()
        .unwrap();
    assert_eq!(again.status.code(), Some(2));
    assert!(text(&again.stderr).contains(&short), "{}", text(&again.stderr));
    std::fs::remove_dir_all(&cwd).unwrap();
}

#[test]
fn regress_plot_draws_a_free_flight() {
    let out = temp_dir("plot-free");
    let o = maglaunch(&["run", "free-flight-glide", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let o = maglaunch(&["plot", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(out.join("takeoff.png").exists(), "the UAV's figure");
    assert!(!out.join("trajectory.png").exists(), "no cart figure without a cart");
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn regress_sweep_writes_one_row_per_grid_point_with_inputs_then_metrics() {
    let out = temp_dir("sweep");
    let o = maglaunch(&[
        "sweep",
        "paper-longitudinal",
        "--grid",
        "cart.com.x_m=0:0.3:4",
        "--grid",
        "motor.thrust_profile.0.thrust_n=15:25:2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("run,cart.com.x_m,motor.thrust_profile.0.thrust_n,status,failure,"),
        "{header}"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 8);
    // 0.3 m forward is beyond the CoM limit: the rear supports lift off; failures are rows.
    assert!(rows[6].starts_with("6,0.3,15,failed,lift_off,"), "{}", rows[6]);
    assert!(rows[0].starts_with("0,0,15,completed,,"), "{}", rows[0]);
    for f in ["runs.parquet", "sweep.json", "report.md", "scenario.toml", "provenance.json"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(stats["runs"], 8);
    assert_eq!(stats["failures"][0]["kind"], "lift_off");
    assert_eq!(stats["failures"][0]["count"], 2);
    // A path that is not the scenario's is refused before any run, naming it.
    let bad = maglaunch(&[
        "sweep",
        "paper-longitudinal",
        "--grid",
        "cart.com.xx_m=0:1:2",
        "--out",
        out.to_str().unwrap(),
        "--force",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad.stderr).contains("cart.com.xx_m"), "{}", text(&bad.stderr));
}

#[test]
fn regress_mc_shards_resume_and_merge_to_the_unsharded_files() {
    let dir = temp_dir("mc");
    let config = dir.with_extension("toml");
    std::fs::write(
        &config,
        "[montecarlo]\nruns = 9\nseed = 5\n[[montecarlo.dispersion]]\npath = \"cart.com.x_m\"\nuniform = { lo = 0.0, hi = 0.2 }\n",
    )
    .unwrap();
    let cfg = config.to_str().unwrap();
    let shards = dir.join("shards");
    for i in 0..3 {
        let shard = format!("{i}/3");
        let o = maglaunch(&[
            "mc",
            "paper-longitudinal",
            "--config",
            cfg,
            "--shard",
            &shard,
            "--out",
            shards.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    }
    // A finished shard is not run again.
    let again = maglaunch(&[
        "mc",
        "paper-longitudinal",
        "--config",
        cfg,
        "--shard",
        "1/3",
        "--out",
        shards.to_str().unwrap(),
    ]);
    assert!(text(&again.stdout).contains("already complete"), "{}", text(&again.stdout));
    // Too few runs expected: refused.
    let wrong = maglaunch(&["merge", shards.to_str().unwrap(), "--expect", "10"]);
    assert_eq!(wrong.status.code(), Some(2), "{}", text(&wrong.stdout));
    let merged = maglaunch(&["merge", shards.to_str().unwrap(), "--expect", "9"]);
    assert_eq!(merged.status.code(), Some(0), "{}", text(&merged.stderr));
    let whole = dir.join("whole");
    let o = maglaunch(&[
        "mc",
        "paper-longitudinal",
        "--config",
        cfg,
        "--threads",
        "1",
        "--out",
        whole.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    for f in ["runs.parquet", "runs.csv", "mc.json", "report.md"] {
        assert_eq!(std::fs::read(shards.join(f)).unwrap(), std::fs::read(whole.join(f)).unwrap(), "{f}");
    }
    let csv = std::fs::read_to_string(whole.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 10);
    // A scenario without [montecarlo] and no --config: a clear error.
    let none = maglaunch(&["mc", "paper-longitudinal", "--out", dir.join("none").to_str().unwrap()]);
    assert_eq!(none.status.code(), Some(2));
    assert!(text(&none.stderr).contains("[montecarlo]"), "{}", text(&none.stderr));
    let _ = std::fs::remove_file(&config);
}

#[test]
fn regress_mc_plan_writes_a_job_array_and_an_afterok_merge() {
    let dir = temp_dir("plan");
    let o = maglaunch(&[
        "mc",
        "plan",
        "mc-takeoff-dispersions",
        "--shards",
        "8",
        "--slurm",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let array = std::fs::read_to_string(dir.join("slurm/shards.sbatch")).unwrap();
    assert!(array.contains("#SBATCH --array=0-7"), "{array}");
    assert!(array.contains("--shard \"${SLURM_ARRAY_TASK_ID}/8\""), "{array}");
    let submit = std::fs::read_to_string(dir.join("slurm/submit.sh")).unwrap();
    assert!(submit.contains("--dependency=afterok:"), "{submit}");
    let merge = std::fs::read_to_string(dir.join("slurm/merge.sbatch")).unwrap();
    assert!(merge.contains("merge") && merge.contains("--expect 1000"), "{merge}");
    // The resolved scenario every task runs keeps its [montecarlo] table.
    let scenario = std::fs::read_to_string(dir.join("scenario.toml")).unwrap();
    assert!(scenario.contains("[montecarlo]") && scenario.contains("runs = 1000"), "{scenario}");
}

#[test]
fn regress_design_writes_a_scenario_that_run_accepts() {
    let out = temp_dir("design");
    let o = maglaunch(&["design", "paper-takeoff-calm", "--calm-only", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}{}", text(&o.stdout), text(&o.stderr));
    let stdout = text(&o.stdout);
    assert!(stdout.contains("safe in every case") && stdout.contains("active constraints"), "{stdout}");
    let design: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("design.json")).unwrap()).unwrap();
    let thrust = design["optimum"][0].as_f64().unwrap();
    assert!((20.0..80.0).contains(&thrust), "{thrust}");
    let run = out.join("run");
    let r = maglaunch(&["run", out.join("design.toml").to_str().unwrap(), "--out", run.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(0), "{}", text(&r.stderr));
    let scenario = std::fs::read_to_string(out.join("design.toml")).unwrap();
    assert!(scenario.contains(&format!("thrust_n = {thrust}")), "the design's thrust is in design.toml");
}

/// `maglaunch ARGS` started in the background (stderr kept for the assertions).
fn spawn(args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_maglaunch"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

/// The names of the entries of `dir`.
fn names_in(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect()
}

/// Waits (up to 60 s) until `dir` holds a staging directory `.PREFIX.partial*`; whether it does.
fn staging_appears(dir: &Path, prefix: &str) -> bool {
    let has = || names_in(dir).iter().any(|n| n.starts_with(&format!(".{prefix}.partial")));
    let waited = std::time::Instant::now();
    while !has() && waited.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    has()
}

/// Whether the staging directory `DIR/.PREFIX.partial*` holds an entry (a run's outputs
/// published into it): waits up to 60 s.
fn staging_has_files(dir: &Path, prefix: &str) -> bool {
    let has = || {
        names_in(dir)
            .iter()
            .filter(|n| n.starts_with(&format!(".{prefix}.partial")))
            .any(|n| std::fs::read_dir(dir.join(n)).is_ok_and(|mut d| d.next().is_some()))
    };
    let waited = std::time::Instant::now();
    while !has() && waited.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    has()
}

/// Whether the running `child` has used `cpu_s` seconds of CPU (user + system, from
/// `/proc/PID/stat`) while still running: a handshake on its work, not on wall time, so a
/// loaded machine only makes it wait longer. Waits up to 60 s.
fn at_work(child: &std::process::Child, cpu_s: f64) -> bool {
    let tick_hz: f64 = Command::new("getconf")
        .arg("CLK_TCK")
        .output()
        .ok()
        .and_then(|o| String::from_utf8_lossy(&o.stdout).trim().parse().ok())
        .unwrap_or(100.0);
    let cpu = || -> Option<f64> {
        let stat = std::fs::read_to_string(format!("/proc/{}/stat", child.id())).ok()?;
        // Fields after the command name (which may hold spaces) in parentheses: state is the
        // 3rd field, utime and stime the 14th and 15th.
        let rest: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
        if rest.first() == Some(&"Z") {
            return None; // exited
        }
        let ticks: f64 = rest.get(11)?.parse::<f64>().ok()? + rest.get(12)?.parse::<f64>().ok()?;
        Some(ticks / tick_hz)
    };
    let waited = std::time::Instant::now();
    while waited.elapsed().as_secs() < 60 {
        match cpu() {
            Some(t) if t >= cpu_s => return true,
            Some(_) => std::thread::sleep(std::time::Duration::from_millis(5)),
            None => return false,
        }
    }
    false
}

/// A directory `DIR/NAME` holding one earlier file, for a command to replace with --force.
fn earlier_output(dir: &Path, name: &str) -> PathBuf {
    let out = dir.join(name);
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("earlier.txt"), "the earlier output").unwrap();
    out
}

/// Sends SIG`signal` to `child`; then it must exit 130 and leave `out` (in `dir`) as it was,
/// with nothing beside it.
fn assert_interrupted_leaving(child: std::process::Child, signal: &str, dir: &Path, out: &Path, what: &str) {
    let kill = Command::new("kill").args([format!("-{signal}"), child.id().to_string()]).status().unwrap();
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{what} SIG{signal} (still running?): {}", text(&o.stderr));
    assert!(text(&o.stderr).contains("interrupted"), "{}", text(&o.stderr));
    let name = out.file_name().unwrap().to_string_lossy().into_owned();
    let mut left = names_in(dir);
    if what == "sweep" {
        // A batch keeps its finished blocks (none if it was stopped in its first) and says how
        // to continue.
        left.retain(|n| *n != format!(".{name}.blocks"));
        assert!(text(&o.stderr).contains("the same command with --resume continues"), "{}", text(&o.stderr));
    }
    assert_eq!(left, [name], "{what} SIG{signal}: only the earlier output is left");
    assert_eq!(names_in(out), ["earlier.txt"], "{what} SIG{signal}: the earlier output is untouched");
}

#[test]
fn regress_an_interrupted_paper_leaves_its_output_directory_as_it_was() {
    // SIGINT (Ctrl-C) and SIGTERM (a scheduler's kill) in the middle of `paper`, which works
    // in a staging directory for its whole run: exit 130, the earlier output untouched, no
    // staging directory left behind.
    for signal in ["INT", "TERM"] {
        let dir = temp_dir(&format!("interrupt-{signal}"));
        let out = earlier_output(&dir, "paper");
        let child = spawn(&["paper", "--out", out.to_str().unwrap(), "--force"]);
        assert!(staging_appears(&dir, "paper"), "SIG{signal}: paper never started writing");
        // Mid-work: the first run's files are in the staging directory.
        assert!(staging_has_files(&dir, "paper"), "SIG{signal}: paper never wrote a run");
        assert_interrupted_leaving(child, signal, &dir, &out, "paper");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
#[cfg(target_os = "linux")]
fn regress_what_a_sigkilled_paper_left_is_removed_by_the_next_run() {
    // SIGKILL gives no chance to clean up: the staging directory stays until the next
    // command that writes the same output sees that its writer is gone and removes it.
    let dir = temp_dir("sigkill");
    let out = dir.join("paper");
    std::fs::create_dir_all(&dir).unwrap();
    let mut child = spawn(&["paper", "--out", out.to_str().unwrap()]);
    assert!(staging_appears(&dir, "paper"), "paper never started writing");
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    assert!(
        staging_appears(&dir, "paper"),
        "a SIGKILLed writer leaves its staging directory (the case this test needs)"
    );
    let o = maglaunch(&["run", "paper-longitudinal", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(names_in(&dir), ["paper"], "the dead writer's staging directory is gone");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn regress_an_interrupted_batch_or_envelope_leaves_its_output_directory_as_it_was() {
    // SIGINT and SIGTERM 0.15 s into a sweep and an envelope (each needs about a second or
    // more, even on a release build): exit 130, the earlier output untouched, nothing
    // half-written beside it.
    let sweep: &[&str] =
        &["sweep", "paper-takeoff-calm", "--grid", "cart.com.x_m=-0.02:0.02:400", "--threads", "1"];
    let envelope: &[&str] = &[
        "envelope",
        "paper-takeoff-calm",
        "--param",
        "uav.mass_kg",
        // The nominal 1.27 kg (a 1 kg UAV fails its climb-out at once: the envelope would end
        // before the signal, in 0.1 s, and the test with it).
        "--lo",
        "1.27",
        "--hi",
        "8",
        "--tol",
        "3e-8",
        "--set",
        "solver.rtol=1e-12",
        "--set",
        "solver.atol=1e-14",
    ];
    for ((name, args), signal) in [("sweep", sweep), ("envelope", envelope)].into_iter().zip(["INT", "TERM"])
    {
        let dir = temp_dir(&format!("interrupt-{name}"));
        let out = earlier_output(&dir, "out");
        let child = spawn(&[args, &["--out", out.to_str().unwrap(), "--force"]].concat());
        // Mid-work: the command has spent 0.1 s of CPU (parsed, built, its handlers set),
        // however loaded the machine is; the work takes seconds more.
        assert!(at_work(&child, 0.1), "{name} ended or never started working");
        assert_interrupted_leaving(child, signal, &dir, &out, name);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

/// Starts `n` copies of `args` at once (each waits on a barrier of threads, then spawns) and
/// returns their exit codes and error texts.
fn race(n: usize, args: &[String]) -> Vec<(Option<i32>, String)> {
    let barrier = std::sync::Arc::new(std::sync::Barrier::new(n));
    let handles: Vec<_> = (0..n)
        .map(|_| {
            let (barrier, args) = (barrier.clone(), args.to_vec());
            std::thread::spawn(move || {
                barrier.wait();
                let o = Command::new(env!("CARGO_BIN_EXE_maglaunch")).args(&args).output().unwrap();
                (o.status.code(), text(&o.stderr))
            })
        })
        .collect();
    handles.into_iter().map(|h| h.join().unwrap()).collect()
}

#[test]
fn regress_concurrent_writers_of_one_output_exactly_one_wins_and_its_output_is_whole() {
    // Before the output lock, 20 of 20 races of `run` ended with every writer exiting 0 and
    // printing "wrote" while only one output survived. Now one writer wins each race, the
    // others exit 2 (the output is claimed by the winner, or already written), and the
    // directory holds the winner's files whole.
    let dir = temp_dir("race");
    let cases: [(&str, Vec<&str>, usize, &[&str]); 3] = [
        (
            "run",
            vec!["run", "paper-longitudinal"],
            20,
            &["summary.json", "timeseries.csv", "scenario.toml", "provenance.json"],
        ),
        (
            "mc",
            vec![
                "mc",
                "mc-takeoff-dispersions",
                "--set",
                "montecarlo.runs=8",
                "--set",
                "simulation.t_end_s=0.5",
                "--threads",
                "1",
            ],
            5,
            &["runs.parquet", "runs.csv", "mc.json", "report.md", "provenance.json"],
        ),
        (
            "sweep",
            vec!["sweep", "paper-longitudinal", "--grid", "cart.com.x_m=0:0.01:4", "--threads", "1"],
            5,
            &["runs.parquet", "runs.csv", "sweep.json", "report.md", "provenance.json"],
        ),
    ];
    for (name, args, repeats, files) in cases {
        for k in 0..repeats {
            let out = dir.join(format!("{name}-{k}"));
            let mut full: Vec<String> = args.iter().map(|s| s.to_string()).collect();
            full.extend(["--out".into(), out.display().to_string()]);
            let results = race(8, &full);
            let winners = results.iter().filter(|(c, _)| *c == Some(0)).count();
            assert_eq!(winners, 1, "{name} race {k}: {results:?}");
            for (code, err) in results.iter().filter(|(c, _)| *c != Some(0)) {
                assert_eq!(*code, Some(2), "{name} race {k}: {err}");
                assert!(
                    err.contains("is being written by another maglaunch (process ")
                        || err.contains("is not empty"),
                    "{name} race {k}: {err}"
                );
            }
            for f in files {
                let len = std::fs::metadata(out.join(f)).map(|m| m.len()).unwrap_or(0);
                assert!(len > 0, "{name} race {k}: {f} missing or empty");
            }
            let left: Vec<String> = std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .filter(|n| n.starts_with('.'))
                .collect();
            assert!(left.is_empty(), "{name} race {k}: left beside the output: {left:?}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn regress_a_symlinked_out_is_followed_not_replaced() {
    let dir = temp_dir("symlink");
    let (target, link) = (dir.join("target"), dir.join("link"));
    std::fs::create_dir_all(&target).unwrap();
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let o = maglaunch(&["run", "paper-longitudinal", "--out", link.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link is still a link");
    assert!(target.join("summary.json").is_file(), "the output went where the link points");
    let dangling = dir.join("dangling");
    std::os::unix::fs::symlink(dir.join("nowhere"), &dangling).unwrap();
    let o = maglaunch(&["run", "paper-longitudinal", "--out", dangling.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("is a symbolic link to nothing"), "{}", text(&o.stderr));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The files of a batch's output that must not depend on how it was run.
const BATCH_FILES: [&str; 5] = ["runs.parquet", "runs.csv", "mc.json", "report.md", "figures/histograms.png"];

#[test]
fn regress_a_sigkilled_mc_resumes_to_the_uninterrupted_result_bit_for_bit() {
    // Before blocks, a killed `mc` kept nothing and had to start again. Now each block of 256
    // runs is kept as it finishes; `--resume` reads them and runs the rest. Ten kills at
    // moments spread over the work (by the child's CPU time, whatever the machine's load,
    // with a pseudo-random jitter), each resumed and compared with an uninterrupted run.
    let dir = temp_dir("resume");
    std::fs::create_dir_all(&dir).unwrap();
    let config = dir.join("mc.toml");
    std::fs::write(
        &config,
        "[montecarlo]\nruns = 2000\nseed = 5\n[[montecarlo.dispersion]]\npath = \"uav.mass_kg\"\nnormal = { sd = 0.02 }\n\
         [[montecarlo.dispersion]]\npath = \"motor.thrust_profile.0.thrust_n\"\nuniform = { lo = 45.0, hi = 55.0 }\n",
    )
    .unwrap();
    let args = |out: &Path| -> Vec<String> {
        [
            "mc",
            "paper-takeoff-calm",
            "--config",
            config.to_str().unwrap(),
            "--threads",
            "2",
            "--out",
            out.to_str().unwrap(),
        ]
        .map(str::to_owned)
        .to_vec()
    };
    let full = dir.join("full");
    let o = maglaunch(&args(&full).iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let mut seed = u64::from(std::process::id());
    let mut interrupted = 0;
    for k in 0..10 {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let jitter = (seed >> 33) as f64 / (1u64 << 31) as f64; // in [0, 1)
        let cpu_s = 0.1 + 0.25 * (k as f64 + jitter);
        let out = dir.join(format!("part-{k}"));
        let a = args(&out);
        let child = spawn(&a.iter().map(String::as_str).collect::<Vec<_>>());
        let mut child = child;
        if !at_work(&child, cpu_s) {
            let _ = child.wait();
            continue; // finished before the moment came: nothing to resume
        }
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        interrupted += 1;
        let mut resumed = a.clone();
        resumed.push("--resume".into());
        let o = maglaunch(&resumed.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(o.status.code(), Some(0), "kill {k} at {cpu_s:.2} s CPU: {}", text(&o.stderr));
        let said = text(&o.stdout);
        assert!(said.contains("resumed: ") && said.contains(" of 2000 runs kept"), "{said}");
        for f in BATCH_FILES {
            let (a, b) = (std::fs::read(full.join(f)).unwrap(), std::fs::read(out.join(f)).unwrap());
            assert!(a == b, "kill {k} at {cpu_s:.2} s CPU: {f} differs from the uninterrupted run's");
        }
        let left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with('.'))
            .collect();
        assert!(left.is_empty(), "kill {k}: left beside the outputs after the resume: {left:?}");
    }
    assert!(interrupted >= 8, "only {interrupted} of 10 kills came while the batch was running");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn regress_a_resume_refuses_the_kept_runs_of_another_batch() {
    let dir = temp_dir("resume-foreign");
    let out = dir.join("out");
    let blocks = dir.join(".out.blocks");
    // A batch's kept blocks, as an interrupted one leaves them (its output never published).
    let o = maglaunch(&[
        "mc",
        "plan",
        "mc-takeoff-dispersions",
        "--shards",
        "1",
        "--set",
        "montecarlo.runs=4",
        "--set",
        "simulation.t_end_s=0.3",
        "--out",
        blocks.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let scenario = blocks.join("scenario.toml");
    let o =
        maglaunch(&["mc", scenario.to_str().unwrap(), "--shard", "0/1", "--out", blocks.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    // Resumed with another seed: refused, naming the field, and nothing is published.
    let o = maglaunch(&[
        "mc",
        scenario.to_str().unwrap(),
        "--set",
        "montecarlo.seed=9",
        "--out",
        out.to_str().unwrap(),
        "--resume",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("come from another batch: the montecarlo differs at montecarlo.seed"),
        "{}",
        text(&o.stderr)
    );
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn regress_init_writes_a_commented_starter_that_validates_and_runs_as_its_preset() {
    let dir = temp_dir("init");
    std::fs::create_dir_all(&dir).unwrap();
    let d = dir.to_str().unwrap();
    let o = maglaunch(&["init", "my-cart", "--dir", d]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let starter = std::fs::read_to_string(dir.join("my-cart.toml")).unwrap();
    assert!(starter.starts_with("#:schema ./maglaunch.schema.json\n"), "{starter}");
    assert!(starter.contains("name = \"my-cart\""));
    assert!(starter.contains("# Mass of the cart"), "keys commented from the reference");
    assert!(starter.contains("[kg]"), "units in the comments");
    assert!(starter.contains("# [F] 4.07 kg in all with the UAV"), "the preset's provenance kept");
    let schema: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("maglaunch.schema.json")).unwrap()).unwrap();
    assert!(schema["oneOf"].is_array());
    let file = dir.join("my-cart.toml");
    let o = maglaunch(&["validate", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    // It runs, and as the preset it started from (the name and description aside).
    let (a, b) = (dir.join("a"), dir.join("b"));
    assert_eq!(
        maglaunch(&["run", file.to_str().unwrap(), "--out", a.to_str().unwrap()]).status.code(),
        Some(0)
    );
    assert_eq!(
        maglaunch(&["run", "paper-takeoff-calm", "--out", b.to_str().unwrap()]).status.code(),
        Some(0)
    );
    let series = |d: &Path| std::fs::read_to_string(d.join("timeseries.csv")).unwrap();
    assert_eq!(series(&a), series(&b), "the starter runs differently from its preset");
    // A second init does not overwrite the user's file.
    let again = maglaunch(&["init", "my-cart", "--dir", d]);
    assert_eq!(again.status.code(), Some(2));
    assert!(text(&again.stderr).contains("exists; --force replaces it"), "{}", text(&again.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn regress_validate_lists_every_missing_required_key_in_one_run() {
    let dir = temp_dir("missing");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("empty.toml");
    std::fs::write(&file, "description = \"a scenario with every required key left out\"\n").unwrap();
    let o = maglaunch(&["validate", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    for key in [
        "name",
        "cart.mass_kg",
        "cart.com",
        "cart.inertia_kg_m2.xx",
        "cart.inertia_kg_m2.yy",
        "cart.inertia_kg_m2.zz",
        "cart.half_wheelbase_m",
        "cart.half_gauge_m",
        "levitation",
        "simulation.t_end_s",
    ] {
        assert!(err.contains(&format!("  - {key}: missing")), "{key} not listed:\n{err}");
    }
    assert!(err.contains("10 problems"), "{err}");
    assert!(err.contains("cart.mass_kg: missing (required: number in kg, e.g. 1.408"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn regress_show_prints_the_resolved_scenario_commented() {
    let o = maglaunch(&["show", "paper-longitudinal", "--set", "cart.mass_kg=1.5"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let shown = text(&o.stdout);
    let table: toml::Table = shown.parse().expect("show prints TOML");
    assert_eq!(table["cart"]["mass_kg"].as_float(), Some(1.5), "the override applied");
    assert_eq!(table["simulation"]["max_rows"].as_integer(), Some(1_000_000), "defaults written out");
    assert!(shown.contains("decay_length_m = 0.003131  # [D]"), "the preset's tags kept");
    assert!(shown.contains("Allowed: finite and in [1e-3, 1e5] kg."), "ranges from the validator");
    let o = maglaunch(&["schema", "--markdown"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(text(&o.stdout).contains("- **`cart.mass_kg`**: number, in kg, **required**."));
}

/// The subcommands `maglaunch [PARENT] --help` lists.
fn subcommands(parent: &[&str]) -> Vec<String> {
    let mut args = parent.to_vec();
    args.push("--help");
    let help = text(&maglaunch(&args).stdout);
    let Some(section) = help.split("Commands:\n").nth(1) else { return Vec::new() };
    section
        .lines()
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(str::to_owned)
        .collect()
}

#[test]
fn regress_every_command_and_argument_has_a_help_text() {
    let top = text(&maglaunch(&["--help"]).stdout);
    assert!(top.contains("magnetic-levitation launcher"), "the top level says what the tool is:\n{top}");
    for first in ["maglaunch paper", "maglaunch run paper-takeoff-calm", "maglaunch init my-cart"] {
        assert!(top.contains(first), "the first steps name `{first}`:\n{top}");
    }
    let mut commands: Vec<Vec<String>> = Vec::new();
    for sub in subcommands(&[]) {
        let nested = subcommands(&[&sub]);
        commands.push(vec![sub.clone()]);
        commands.extend(nested.into_iter().map(|n| vec![sub.clone(), n]));
    }
    assert!(commands.len() >= 18, "{commands:?}");
    let mut undocumented = Vec::new();
    for command in &commands {
        let mut args: Vec<&str> = command.iter().map(String::as_str).collect();
        args.push("-h");
        let help = text(&maglaunch(&args).stdout);
        let about = help.lines().next().unwrap_or_default();
        if about.trim().is_empty() || about.starts_with("Usage") {
            undocumented.push(format!("{}: no description", command.join(" ")));
        }
        let lines: Vec<&str> = help.lines().collect();
        let indent = |l: &str| l.len() - l.trim_start().len();
        for (i, line) in lines.iter().enumerate() {
            let entry = line.trim_start();
            let is_entry = (2..=6).contains(&indent(line)) && entry.starts_with(['-', '<', '[']);
            // An entry's description follows its flags after two spaces or more, or (clap's
            // layout when descriptions are long) on the next line, indented deeper.
            let same_line = entry.split_once("  ").is_some_and(|(_, d)| !d.trim().is_empty());
            let next_line = lines.get(i + 1).is_some_and(|n| indent(n) >= 8 && !n.trim().is_empty());
            if is_entry && !same_line && !next_line {
                undocumented.push(format!("{}: {}", command.join(" "), entry.trim()));
            }
        }
    }
    assert!(undocumented.is_empty(), "without a help text:\n{}", undocumented.join("\n"));
}

#[test]
fn regress_batch_reports_are_self_contained_pages_of_what_a_reader_asks() {
    let dir = temp_dir("batch-report");
    let mc = dir.join("mc");
    let o = maglaunch(&[
        "mc",
        "mc-takeoff-dispersions",
        "--set",
        "montecarlo.runs=40",
        "--set",
        "wind.turbulence.w20_m_s=8",
        "--out",
        mc.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let page = std::fs::read_to_string(mc.join("report.html")).unwrap();
    for section in [
        "Outcome",
        "What separates failures from successes",
        "The inputs as drawn",
        "Convergence",
        "Key metrics",
    ] {
        assert!(page.contains(&format!("<h2>{section}")), "no section {section}");
    }
    // Self-contained: no script, no external reference (the SVG namespace aside).
    assert!(!page.contains("<script") && !page.contains(" src=") && !page.contains("href="));
    assert_eq!(page.matches("http").count(), page.matches("http://www.w3.org/2000/svg").count());
    // The seed is an identifier, not a quantity; lengths in mm and angles in degrees.
    assert!(page.contains("<code>wind.turbulence.seed</code>: whole numbers with more than 20 values"));
    assert!(page.contains("<code>wind.turbulence.seed</code>: 40 distinct whole numbers"));
    assert!(page.contains("smallest support gap [mm]"), "the gap not in mm");
    assert!(
        !page.contains("[m]<") && page.contains("uav.mount.position.x_m [mm]"),
        "a short length not in mm"
    );
    // The failures (in 8 m/s turbulence some runs fail) by kind, with the inputs' AUC.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(mc.join("mc.json")).unwrap()).unwrap();
    let failures = summary["failures"].as_array().unwrap();
    for f in failures {
        assert!(page.contains(f["kind"].as_str().unwrap()), "failure kind {} not in the page", f["kind"]);
    }
    if !failures.is_empty() {
        assert!(page.contains("AUC, all failures"));
    }
    // A 2-D sweep: a heat map per quantity, one cell per run.
    let sweep = dir.join("sweep");
    let o = maglaunch(&[
        "sweep",
        "paper-takeoff-calm",
        "--grid",
        "cart.com.x_m=-0.05:0.05:3",
        "--grid",
        "motor.thrust_profile.0.thrust_n=40:60:4",
        "--out",
        sweep.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let page = std::fs::read_to_string(sweep.join("report.html")).unwrap();
    let grid = page.split("<h2>Over the grid</h2>").nth(1).expect("a 2-D sweep has heat maps");
    let first = grid.split("</figure>").next().unwrap();
    // 12 cells and the frame.
    assert_eq!(first.matches("<rect").count(), 12 + 1, "{first}");
    let _ = std::fs::remove_dir_all(&dir);
}
