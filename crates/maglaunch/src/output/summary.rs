//! `summary.json`: scenario name, status, the cart's and the UAV's metrics (each where the run
//! has that body), events, phases, the separation and the climb-out verdict of a takeoff and
//! solver figures. Everything
//! in it is deterministic (the wall time is in `provenance.json`).

use super::Exporter;
use crate::launch::free_flight::ClimbOutReport;
use crate::launch::landing::TouchdownReport;
use crate::launch::metrics::{CartMetrics, UavMetrics};
use crate::launch::takeoff::Separation;
use crate::launch::touchdown::LandingReport;
use crate::launch::{EventRecord, PhaseRecord, RunResult, RunStatus, SolverReport};
use serde::Serialize;
use std::io;

/// The contents of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary<'a> {
    pub scenario: &'a str,
    #[serde(flatten)]
    pub status: &'a RunStatus,
    /// The cart's metrics (cart runs and takeoffs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metrics: Option<CartMetrics>,
    /// The UAV's metrics (takeoffs and free flights).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub uav_metrics: Option<UavMetrics>,
    pub events: &'a [EventRecord],
    /// The phases the run went through, with the event that ended each.
    pub phases: &'a [PhaseRecord],
    /// Takeoffs: the separation (time, speeds, distance, the UAV's acceleration on the cart
    /// and the comparison with a conventional catapult).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub separation: Option<&'a Separation>,
    /// Takeoffs: the climb-out verdict (the launch's success) and its margins.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub climb_out: Option<&'a ClimbOutReport>,
    /// Landings: the touchdown's relative state (offsets, speeds, attitude) on the mount.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub touchdown: Option<&'a TouchdownReport>,
    /// Landings on the mount: the capture, the peak loads on the UAV, the cart's least gap,
    /// the stop.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub landing: Option<&'a LandingReport>,
    pub solver: &'a SolverReport,
}

impl<'a> Summary<'a> {
    pub fn of(run: &'a RunResult) -> Self {
        Self {
            scenario: &run.name,
            status: &run.status,
            metrics: CartMetrics::of(run),
            uav_metrics: UavMetrics::of(run),
            events: &run.events,
            phases: &run.phases,
            separation: run.separation.as_ref(),
            climb_out: run.climb_out.as_ref(),
            touchdown: run.touchdown.as_ref(),
            landing: run.landing.as_ref(),
            solver: &run.solver,
        }
    }
}

pub struct SummaryJson;

impl Exporter for SummaryJson {
    fn file_name(&self) -> &'static str {
        "summary.json"
    }

    fn write(&self, run: &RunResult, out: &mut dyn io::Write) -> io::Result<()> {
        serde_json::to_writer_pretty(&mut *out, &Summary::of(run))?;
        out.write_all(b"\n")
    }
}
