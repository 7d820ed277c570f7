//! `maglaunch`: simulation of UAV launches from a superconducting magnetic-levitation
//! launcher (the GABRIEL launcher of Electronics 2023, 12, 2883).
//!
//! Architecture (`docs/architecture.md`; the physics in `docs/model.md`), bottom-up:
//! `numerics`, `problems` (validation's collector), `input` (size-capped reads), `wrench`,
//! `magnetics` (the rail's field and the support tables); `frames`, `body` (6-DOF rigid body, the paper's Eqs. 1-6); `models`
//! (one file per force model, the cart's one model list and its registry); `vehicle` (the
//! cart and the UAV); `launch` (rows, the phases of a run, the one loop that drives them, a
//! run's metrics); `control` (trims, linearisations, the stabiliser's LQR design);
//! `scenario` (load -> validate -> build, declared units); `output` (the channel table,
//! CSV, Parquet and JSON exporters, the columnar table, provenance); `batch` (sweeps, Monte
//! Carlo, shards, statistics); `analysis` (envelopes, the design search, modes, the paper's
//! claims), `identification` (fitting the levitation law). No import points up
//! (`tests/layers.rs`). One path for every run kind:
//! `Scenario::load(..)?.build()?.run()?`. The library prints nothing; the CLI owns the
//! terminal.

pub mod analysis;
pub mod batch;
pub mod body;
pub mod control;
pub mod frames;
pub mod identification;
pub mod input;
pub mod launch;
pub mod magnetics;
pub mod models;
pub mod numerics;
pub mod output;
pub mod problems;
pub mod scenario;
pub mod vehicle;
pub mod wrench;
