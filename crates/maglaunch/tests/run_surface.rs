//! The one run surface: every run kind through the same phases, events and status rules,
//! and the takeoff faults it removed (each test fails on the code before the phase machine).

use maglaunch::launch::metrics::CartMetrics;
use maglaunch::launch::{Event, PhaseKind, Plan, RunError, RunResult, RunStatus};
use maglaunch::magnetics::field_map::FieldMap;
use maglaunch::magnetics::support_table::SupportFieldTable;
use maglaunch::models::SUPPORT_COUNT;
use maglaunch::output::{channels_of, Exporter, TimeseriesCsv};
use maglaunch::scenario::{support_table_of, table_inputs, Resources, Scenario};
use std::sync::Arc;

mod support;
use support::{cart_mass_kg, run};

fn failed_with(r: &RunResult) -> Option<&'static str> {
    match r.status {
        RunStatus::Completed => None,
        RunStatus::Failed { event, .. } => Some(event.name()),
    }
}

#[test]
fn regress_takeoff_thrust_segments_are_those_applied() {
    // 50 N until separation, then the default brake (-20 N) until the cart stops: never the
    // profile's 50 N for the whole 6 s.
    let r = run("paper-takeoff-calm", &[]);
    let sep = r.separation.as_ref().unwrap();
    let segs = CartMetrics::of(&r).unwrap().thrust_segments;
    assert_eq!(segs.len(), 2, "{segs:?}");
    assert_eq!((segs[0].start_s, segs[0].end_s, segs[0].thrust_n), (0.0, sep.t_s, 50.0));
    assert_eq!((segs[1].start_s, segs[1].thrust_n), (sep.t_s, -20.0));
    // Braking from the separation speed with the empty cart's mass takes v m / F without
    // drag; the drag (CdA 0.036 m^2) shortens it.
    let no_drag = sep.t_s + sep.ground_speed_m_s * 2.80 / 20.0;
    assert!(
        segs[1].end_s < no_drag && segs[1].end_s > sep.t_s + 0.5 * (no_drag - sep.t_s),
        "{}",
        segs[1].end_s
    );
    assert!(segs[1].mean_accel_m_s2.unwrap() < -20.0 / 2.80, "braking harder than the motor alone: drag");
    // The acceleration while attached is the assembly's: under 50 N over 4.07 kg (drag).
    let a = segs[0].mean_accel_m_s2.unwrap();
    assert!(a < 50.0 / 4.07 && a > 0.85 * 50.0 / 4.07, "{a}");
    let cut = run("paper-takeoff-calm", &["uav.separation.cart_thrust_after=\"cut\""]);
    let segs = CartMetrics::of(&cut).unwrap().thrust_segments;
    assert_eq!(segs.len(), 1, "cut: thrust ends at separation");
    assert_eq!(segs[0].end_s, cut.separation.as_ref().unwrap().t_s);
}

#[test]
fn regress_the_cart_brakes_and_stops_on_its_track() {
    let r = run("paper-takeoff-calm", &[]);
    let last = r.cart.last().unwrap();
    assert!(last.state.position_t_m.x < 100.0, "stays on the 100 m track: {}", last.state.position_t_m.x);
    assert!(last.velocity_t_m_s.x.abs() < 1e-3, "stopped: {} m/s", last.velocity_t_m_s.x);
    assert!(
        last.thrust_n.abs() < 1.0,
        "the brake holds the stopped cart with little force: {}",
        last.thrust_n
    );
    assert_eq!(r.status, RunStatus::Completed);
}

#[test]
fn regress_track_end_is_a_failure_and_the_uav_flies_on() {
    // Thrust cut at separation, no brake: the cart coasts into the end of a 40 m track.
    let r = run("paper-takeoff-calm", &["track.length_m=40", "uav.separation.cart_thrust_after=\"cut\""]);
    assert_eq!(failed_with(&r), Some("track_end"));
    let RunStatus::Failed { t_s: t_end_track, .. } = r.status else { unreachable!() };
    let x_at_end = r.cart.last().unwrap().state.position_t_m.x;
    assert!((x_at_end - 40.0).abs() < 1e-6, "the cart's record ends at the track end: {x_at_end}");
    assert_eq!(r.cart.last().unwrap().t_s, t_end_track);
    // The UAV's record goes on to the end time, in its own phase.
    assert_eq!(r.uav.last().unwrap().obs.t_s, 6.0);
    let kinds: Vec<PhaseKind> = r.phases.iter().map(|p| p.phase).collect();
    assert_eq!(kinds, [PhaseKind::Attached, PhaseKind::Separated, PhaseKind::UavAlone]);
    assert_eq!(r.phases[1].ended_by, Some(Event::TrackEnd));
    assert!(r.uav.len() > r.cart.len() + 3000, "{} UAV rows, {} cart rows", r.uav.len(), r.cart.len());
    // The UAV's flight is its own phase, with its own steps: bit for bit the flight it makes
    // with the cart still running, but for its extra row at the cart's `track_end` instant.
    let free = run("paper-takeoff-calm", &["uav.separation.cart_thrust_after=\"cut\""]);
    let without_extra: Vec<_> = r.uav.iter().filter(|u| u.obs.t_s != t_end_track).cloned().collect();
    assert_eq!(without_extra.len() + 1, r.uav.len(), "one extra UAV row, at the cart's event");
    assert!(without_extra == free.uav, "the UAV's rows do not depend on the cart after separation");
}

/// Cart and UAV rows share one time grid: row `i` of each is the same instant (bit for bit),
/// and every event with a root has a row in each body whose phase covers it.
fn assert_one_row_grid(r: &RunResult) {
    assert!(!r.cart.is_empty() && r.uav.len() >= r.cart.len(), "{}", r.name);
    for (i, (c, u)) in r.cart.iter().zip(&r.uav).enumerate() {
        assert_eq!(
            c.t_s.to_bits(),
            u.obs.t_s.to_bits(),
            "{}: row {i}: cart {} s, UAV {} s",
            r.name,
            c.t_s,
            u.obs.t_s
        );
    }
    let cart_end = r.cart.last().unwrap().t_s;
    for e in r.events.iter().filter(|e| e.event != Event::ThrustChange) {
        assert!(r.uav.iter().any(|u| u.obs.t_s == e.t_s), "{}: no UAV row at {:?}", r.name, e);
        if e.t_s <= cart_end {
            assert!(r.cart.iter().any(|c| c.t_s == e.t_s), "{}: no cart row at {:?}", r.name, e);
        }
    }
}

#[test]
fn regress_separated_cart_and_uav_keep_one_row_grid() {
    // A UAV stall (non-terminal) and the cart's track end (terminal) after separation.
    let stall = run("paper-takeoff-calm", &["uav.elevator_deg=-15"]);
    let names: Vec<&str> = stall.events.iter().map(|e| e.event.name()).collect();
    assert_eq!(names, ["separation", "climb_out_failed", "stall", "track_end"], "the case this test needs");
    assert_one_row_grid(&stall);
    // The UAV's ground contact ends the run: the cart's phase ends at the same instant.
    let fall =
        run("paper-takeoff-calm", &["uav.separation.on_lift=false", "uav.separation.track_length_m=4"]);
    // Released at 4 m, far below 1.2 times the stall speed: the climb-out fails at release,
    // and the UAV falls to the ground.
    assert_eq!(failed_with(&fall), Some("climb_out_failed"));
    assert_eq!(fall.events.last().unwrap().event.name(), "ground_contact");
    assert_one_row_grid(&fall);
    let ground = fall.events.last().unwrap().t_s;
    assert_eq!(fall.cart.last().unwrap().t_s, ground);
    assert_eq!(fall.uav.last().unwrap().obs.t_s, ground);
    assert_eq!(fall.cart.len(), fall.uav.len());
    let cart_phase = fall.phases.iter().find(|p| p.phase == PhaseKind::Separated).unwrap();
    assert_eq!((cart_phase.end_s, cart_phase.ended_by), (ground, None), "ended with the run");
    for preset in ["paper-takeoff-calm", "paper-gust-headwind", "paper-takeoff-tailwind"] {
        assert_one_row_grid(&run(preset, &[]));
    }
}

#[test]
fn regress_the_same_event_means_the_same_status_for_every_kind() {
    // Rail contact, stop model: a failure for the cart alone and for a takeoff.
    let cart = run("paper-longitudinal", &["cart.com.x_m=0.1", "track.contact_clearance_m=0.0055"]);
    let takeoff = run("paper-takeoff-calm", &["cart.com.x_m=0.1", "track.contact_clearance_m=0.003"]);
    assert_eq!(failed_with(&cart), Some("rail_contact"));
    assert_eq!(failed_with(&takeoff), Some("rail_contact"));
    // The penalty model: contacts are recorded, and neither run fails.
    let penalty = "track.on_contact=\"penalty\"";
    let cart = run("paper-longitudinal", &["cart.com.x_m=0.1", "track.contact_clearance_m=0.0055", penalty]);
    let takeoff =
        run("paper-takeoff-calm", &["cart.com.x_m=0.1", "track.contact_clearance_m=0.003", penalty]);
    for r in [&cart, &takeoff] {
        assert_eq!(r.status, RunStatus::Completed, "{}", r.name);
        assert!(r.events.iter().any(|e| matches!(e.event, Event::RailContact { .. })), "{}", r.name);
    }
    assert!(takeoff.separation.is_some(), "the penalty takeoff separates and flies on");
}

#[test]
fn regress_takeoffs_check_their_events_at_the_start() {
    // The lift-off gap below the starting height: the supports are off the rails at t = 0.
    for preset in ["paper-longitudinal", "paper-takeoff-calm"] {
        let r = run(preset, &["track.lift_off_gap_m=0.003", "initial.height_m=0.00328"]);
        assert_eq!(failed_with(&r), Some("lift_off"), "{preset}");
        assert_eq!(r.events[0].t_s, 0.0, "{preset}");
        assert_eq!(r.len(), 1, "{preset}: only the initial row");
    }
}

#[test]
fn regress_a_takeoff_leaving_the_field_table_is_an_error_as_for_the_cart() {
    let set: Vec<String> =
        ["levitation.model=\"field\"", "levitation.field.table_g_max_m=0.0045"].map(String::from).to_vec();
    let sim = Scenario::load("paper-takeoff-calm", &set).unwrap().build().unwrap();
    let err = sim.run().unwrap_err();
    assert!(matches!(err, RunError::OutsideFieldModel { .. }), "{err}");
}

/// Per-support damping ratio of the closed-form law for the mass `m_kg` on four supports.
fn damping_ratio(sim: &maglaunch::launch::Simulation, m_kg: f64) -> f64 {
    let cart = sim.cart().unwrap();
    let lev = cart.models.levitation.closed_form().unwrap();
    let quarter = m_kg * cart.models.gravity.g_m_s2 / SUPPORT_COUNT as f64;
    let k = lev.law.stiffness_n_m(lev.law.equilibrium_gap_m(quarter).unwrap());
    lev.damping_n_s_m / (k * m_kg).sqrt()
}

#[test]
fn regress_takeoff_damping_ratio_is_that_of_the_loaded_assembly() {
    // docs/parameters.md: zeta = 0.061 for the takeoff configuration (cart 2.80 kg + UAV 1.27 kg).
    let sim = Scenario::load("paper-takeoff-calm", &[]).unwrap().build().unwrap();
    let Plan::Takeoff(tk) = &sim.plan else { panic!("a takeoff") };
    assert_eq!(tk.assembly().cart.mass.mass_kg, 4.07);
    assert!((damping_ratio(&sim, 4.07) - 0.061).abs() < 1e-9, "{}", damping_ratio(&sim, 4.07));
    // The cart alone keeps its ratio as before.
    let lon = Scenario::load("paper-longitudinal", &[]).unwrap().build().unwrap();
    let m = lon.cart().unwrap().cart.mass.mass_kg;
    assert!((damping_ratio(&lon, m) - 0.061).abs() < 1e-9);
}

/// A field map CSV of a uniform-gradient field scaled by `scale`.
fn map_csv(scale: f64) -> String {
    let mut csv = String::from("y_m,z_m,by_t,bz_t\n");
    for j in 0..=120 {
        for i in -120..=120 {
            let (y, z) = (f64::from(i) * 0.25e-3, 1e-3 + f64::from(j) * 0.25e-3);
            let (by, bz) = (scale * y * 20.0, scale * (0.5 - 10.0 * z));
            csv += &format!("{y},{z},{by},{bz}\n");
        }
    }
    csv
}

#[test]
fn regress_the_table_cache_is_keyed_by_content_not_address() {
    let loaded = Scenario::load("paper-lateral", &[]).unwrap();
    let mut cfg = loaded.launch().unwrap().clone();
    cfg.levitation.field.map_file = Some("rail.csv".into());
    cfg.levitation.field.table_g_max_m = 10e-3;
    cfg.levitation.field.table_u_max_m = 10e-3;
    let (geometry, range) = table_inputs(&cfg.levitation.field);
    let probe = |t: &SupportFieldTable| t.eval(1e-3, 5e-3).unwrap().bw_t;
    // Map A, its table cached; then map B (other values, same size) put into A's very
    // allocation: the same address for certain. B must get B's table, not A's.
    let mut shared = Arc::new(FieldMap::from_csv(&map_csv(1.0), "a").unwrap());
    let address_a = Arc::as_ptr(&shared);
    let table_a = support_table_of(&cfg, &Resources { field_map: Some(shared.clone()) }).unwrap();
    let value_a = probe(&table_a);
    drop(table_a);
    *Arc::get_mut(&mut shared).expect("neither the table nor its cache keeps the map") =
        FieldMap::from_csv(&map_csv(2.0), "b").unwrap();
    assert_eq!(Arc::as_ptr(&shared), address_a, "the case this test needs: B at A's address");
    let fresh_b = probe(&SupportFieldTable::build(&*shared, geometry, range).unwrap());
    let table_b = support_table_of(&cfg, &Resources { field_map: Some(shared.clone()) }).unwrap();
    assert_eq!(probe(&table_b), fresh_b, "B's own table at A's address");
    assert!((fresh_b / value_a - 2.0).abs() < 1e-9, "the two maps differ: {value_a} {fresh_b}");
    // The same content from another allocation is served from the cache.
    let c = Arc::new(FieldMap::from_csv(&map_csv(2.0), "c").unwrap());
    let table_c = support_table_of(&cfg, &Resources { field_map: Some(c) }).unwrap();
    assert!(Arc::ptr_eq(&table_b, &table_c), "equal content shares one table");
}

/// A whole column at once is the channel's value row by row, NaN where its body has none:
/// here the cart's rows end at the track's end while the UAV's go on (and a column appended
/// after another starts where that one ended).
#[test]
fn regress_a_column_is_its_values_row_by_row() {
    let r = run("paper-takeoff-calm", &["track.length_m=40", "uav.separation.cart_thrust_after=\"cut\""]);
    assert!(r.cart.len() + 1000 < r.uav.len(), "the case this test needs: the cart's rows end early");
    let mut column = vec![-1.0];
    for c in channels_of(&r) {
        column.truncate(1);
        c.extend_column(&r, &mut column);
        assert_eq!(column.len(), 1 + r.len(), "{}", c.name);
        for (i, v) in column[1..].iter().enumerate() {
            assert_eq!(v.to_bits(), c.value(&r, i).unwrap_or(f64::NAN).to_bits(), "{} row {i}", c.name);
        }
    }
    assert_eq!(column[0], -1.0, "appended, not overwritten");
}

#[test]
fn regress_csv_values_read_back_bit_identical_to_the_run_in_memory() {
    for preset in ["paper-takeoff-calm", "free-flight-glide", "paper-lateral"] {
        let r = run(preset, &[]);
        let mut bytes = Vec::new();
        TimeseriesCsv.write(&r, &mut bytes).unwrap();
        let text = String::from_utf8(bytes).unwrap();
        let mut lines = text.lines();
        let channels = channels_of(&r);
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header, channels.iter().map(|c| c.name).collect::<Vec<_>>());
        let mut n = 0;
        for (i, line) in lines.enumerate() {
            for (c, cell) in channels.iter().zip(line.split(',')) {
                let want = c.value(&r, i).map(|v| (v + 0.0).to_bits());
                let got = (!cell.is_empty()).then(|| cell.parse::<f64>().unwrap().to_bits());
                assert_eq!(got, want, "{preset} row {i} {}: `{cell}`", c.name);
                n += 1;
            }
        }
        assert_eq!(n, r.len() * channels.len(), "{preset}: every cell checked");
    }
}

#[test]
fn analytic_thrust_lag_follows_the_first_order_step_response() {
    // paper-longitudinal: +20 N for 1 s, then -20 N. With a 50 ms lag the applied thrust is
    // T(t) = 20 (1 - e^(-t/tau)), then -20 + (T(1) + 20) e^(-(t - 1)/tau): the model's own state,
    // integrated with the body states (14 in all).
    let tau = 0.05;
    let r = run("paper-longitudinal", &["motor.thrust_lag_s=0.05"]);
    assert_eq!(r.status, RunStatus::Completed);
    let at_switch = 20.0 * (1.0 - (-1.0_f64 / tau).exp());
    let expected = |t: f64| {
        if t < 1.0 {
            20.0 * (1.0 - (-t / tau).exp())
        } else {
            -20.0 + (at_switch + 20.0) * (-(t - 1.0) / tau).exp()
        }
    };
    let mut checked = 0;
    for o in r.cart.iter().filter(|o| o.t_s > 0.0) {
        assert!(
            (o.thrust_n - expected(o.t_s)).abs() < 1e-6,
            "t = {}: {} vs {}",
            o.t_s,
            o.thrust_n,
            expected(o.t_s)
        );
        checked += 1;
    }
    assert!(checked > 1900, "{checked} rows");
    // The lag costs speed: about F tau / m less at the end of the driven second.
    let plain = run("paper-longitudinal", &[]);
    let v_at = |r: &RunResult, t: f64| r.cart.iter().find(|o| o.t_s >= t).unwrap().velocity_t_m_s.x;
    let deficit = v_at(&plain, 1.0) - v_at(&r, 1.0);
    let m = cart_mass_kg("paper-longitudinal");
    assert!((deficit / (20.0 * tau / m) - 1.0).abs() < 0.02, "speed deficit {deficit} m/s");
    // A takeoff with the lag runs through all its phases with the extra state.
    let tk = run("paper-takeoff-calm", &["motor.thrust_lag_s=0.05"]);
    assert!(tk.separation.is_some() && tk.status == RunStatus::Completed);
    assert!(
        tk.separation.as_ref().unwrap().t_s > run("paper-takeoff-calm", &[]).separation.as_ref().unwrap().t_s
    );
}

#[test]
fn regress_the_last_row_is_the_state_at_the_end_time_between_output_instants() {
    // 0.1005 s at 1 kHz: the grid ends at 0.100 s; the state at 0.1005 s is a row of its own.
    let r = run("paper-longitudinal", &["simulation.t_end_s=0.1005"]);
    let times: Vec<f64> = r.cart.iter().map(|o| o.t_s).collect();
    assert_eq!(*times.last().unwrap(), 0.1005);
    assert!((times[times.len() - 2] - 0.1).abs() < 1e-12, "{:?}", &times[times.len() - 3..]);
    // On the grid, no extra row: 2 s at 1 kHz is 2001 rows.
    assert_eq!(run("paper-longitudinal", &[]).cart.len(), 2001);
}

#[test]
fn regress_overrides_reach_one_key_of_a_defaulted_table_and_an_array_element() {
    // The calm takeoff's file leaves uav.inertia_kg_m2 and initial.velocity_m_s at their
    // defaults: --set changes one key of them and keeps the rest.
    let s = Scenario::load("paper-takeoff-calm", &["uav.inertia_kg_m2.xx=0.07".into()]).unwrap();
    let u = s.launch().unwrap().uav.as_ref().unwrap();
    assert_eq!(u.inertia_kg_m2.xx, 0.07);
    assert_eq!(
        u.inertia_kg_m2.yy,
        Scenario::load("paper-takeoff-calm", &[])
            .unwrap()
            .launch()
            .unwrap()
            .uav
            .as_ref()
            .unwrap()
            .inertia_kg_m2
            .yy
    );
    let s = Scenario::load("paper-longitudinal", &["initial.velocity_m_s.0=2.0".into()]).unwrap();
    assert_eq!(s.launch().unwrap().initial.velocity_m_s, [2.0, 0.0, 0.0]);
    // A table given as an array is refused, not read positionally.
    let e = Scenario::load("paper-longitudinal", &["cart.com=[0.1]".into()]).unwrap_err().to_string();
    assert!(e.contains("cart.com: expected a table"), "{e}");
}

#[test]
fn regress_a_run_recorded_into_the_previous_runs_rows_is_that_run() {
    // A batch records each run into the row vectors of its thread's previous run. The rows
    // must be the run's own (none left over from the run before), recorded into the very
    // memory handed over (the point of handing it over).
    let build = |set: &[&str]| {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        Scenario::load("paper-takeoff-calm", &set).unwrap().build().unwrap()
    };
    let first = build(&[]).run().unwrap();
    let (cart_ptr, uav_ptr) = (first.cart.as_ptr(), first.uav.as_ptr());
    // A shorter run (its cart stops on a track end) into the longer run's vectors.
    let short = build(&["track.length_m=40", "uav.separation.cart_thrust_after=\"cut\""]);
    let fresh = short.run().unwrap();
    let reused = short.run_in(first.into_row_buffers()).unwrap();
    assert!(reused.cart.len() < 6001, "the case this test needs: {} cart rows", reused.cart.len());
    assert!(reused.cart == fresh.cart && reused.uav == fresh.uav, "the same rows");
    assert_eq!(reused.events, fresh.events);
    assert_eq!(reused.phases, fresh.phases);
    assert_eq!((reused.cart.as_ptr(), reused.uav.as_ptr()), (cart_ptr, uav_ptr), "the same memory");
}
