//! `summary.json`: scenario name, status, metrics, events and solver figures.

use super::Exporter;
use crate::analysis::metrics::CartMetrics;
use crate::launch::takeoff::Separation;
use crate::launch::{EventRecord, RunResult, RunStatus, SolverReport};
use serde::Serialize;
use std::io;

/// The contents of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary<'a> {
    pub scenario: &'a str,
    #[serde(flatten)]
    pub status: &'a RunStatus,
    pub metrics: CartMetrics,
    pub events: &'a [EventRecord],
    /// Takeoffs: the separation (time, speeds, distance, the UAV's acceleration on the cart
    /// and the comparison with a conventional catapult).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub separation: Option<&'a Separation>,
    pub solver: &'a SolverReport,
}

impl<'a> Summary<'a> {
    pub fn of(run: &'a RunResult) -> Self {
        Self {
            scenario: &run.name,
            status: &run.status,
            metrics: CartMetrics::of(run),
            events: &run.events,
            separation: run.separation.as_ref(),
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
