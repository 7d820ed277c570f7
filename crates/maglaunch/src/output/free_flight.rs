//! Outputs of a free flight: `timeseries.csv` (`t_s` and the UAV columns) and `summary.json`.

use super::channels::{uav_row, UAV_COLUMNS};
use super::write_atomically;
use crate::launch::free_flight::FreeFlightRun;
use crate::launch::UavRow;
use crate::scenario::free_flight::FreeFlightSimulation;
use std::io;
use std::path::{Path, PathBuf};

/// Writes the run's files into `dir`; returns their paths.
pub fn write_free_flight(
    dir: &Path,
    sim: &FreeFlightSimulation,
    run: &FreeFlightRun,
) -> io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let csv_path = dir.join("timeseries.csv");
    write_atomically(&csv_path, |out| {
        let mut w = csv::Writer::from_writer(out);
        let mut header = vec!["t_s"];
        header.extend(UAV_COLUMNS);
        w.write_record(&header)?;
        for o in &run.samples {
            let row = UavRow { obs: o.clone(), attached: false, mount_normal_force_n: 0.0, ax_m_s2: 0.0 };
            let mut rec = vec![o.t_s.to_string()];
            rec.extend(uav_row(&row).iter().map(|v| (v + 0.0).to_string()));
            w.write_record(&rec)?;
        }
        w.flush()
    })?;
    let summary_path = dir.join("summary.json");
    let fold = |f: &dyn Fn(&crate::launch::free_flight::UavObservation) -> f64, max: bool| {
        run.samples.iter().map(f).fold(if max { f64::NEG_INFINITY } else { f64::INFINITY }, |a, b| {
            if max {
                a.max(b)
            } else {
                a.min(b)
            }
        })
    };
    let ground = run.events.iter().find(|(n, _)| *n == "ground_contact");
    let json = serde_json::json!({
        "scenario": sim.name,
        "status": if ground.is_some() { "failed" } else { "completed" },
        "event": ground.map(|(n, _)| *n),
        "t_s": ground.map(|(_, t)| *t),
        "metrics": {
            "duration_s": run.samples.last().map_or(0.0, |o| o.t_s),
            "max_height_m": fold(&|o| -o.state.position_t_m.z, true),
            "min_height_m": fold(&|o| -o.state.position_t_m.z, false),
            "min_airspeed_m_s": fold(&|o| o.aero.airspeed_m_s, false),
            "max_alpha_rad": fold(&|o| o.aero.alpha_rad, true),
            "max_load_factor": fold(&|o| o.load_factor, true),
            "final_flight_path_angle_rad": run.samples.last().map_or(f64::NAN, |o| o.gamma_rad),
        },
        "events": run.events.iter().map(|(n, t)| serde_json::json!({ "name": n, "t_s": t })).collect::<Vec<_>>(),
        "solver": {
            "method": sim.solver.method.name(),
            "rtol": sim.solver.rtol,
            "atol": sim.solver.atol,
            "rhs_evals": run.stats.rhs_evals,
            "steps_accepted": run.stats.steps_accepted,
            "steps_rejected": run.stats.steps_rejected,
            "wall_s": run.integrating.as_secs_f64(),
        },
    });
    write_atomically(&summary_path, |w| {
        serde_json::to_writer_pretty(&mut *w, &json)?;
        w.write_all(b"\n")
    })?;
    Ok(vec![csv_path, summary_path])
}
