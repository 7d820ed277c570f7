//! `maglaunch`: simulation of UAV launches from a superconducting magnetic-levitation
//! launcher (the GABRIEL launcher of Electronics 2023, 12, 2883).
//!
//! Architecture (see `docs/model.md`): `frames` and `body` (6-DOF rigid body, the paper's
//! Eqs. 1-6), `wrench` (force at a point -> force and moment), `models` (one file per force
//! model, cart and UAV on one context type), `vehicle` (the cart and the UAV), `magnetics`
//! (the rail's field and the support tables), `launch` (the phases of a run and the one loop
//! that drives them), `control` (trims, linearisations, the stabiliser's LQR design), `scenario` (load -> validate -> build), `output` (the channel table,
//! CSV and JSON exporters, provenance), `analysis` (metrics, envelopes, the paper's claims),
//! `identification` (fitting the levitation law). One path for every run kind:
//! `Scenario::load(..)?.build()?.run()?`. The library prints nothing; the CLI owns the
//! terminal.

pub mod analysis;
pub mod batch;
pub mod body;
pub mod control;
pub mod frames;
pub mod identification;
pub mod launch;
pub mod magnetics;
pub mod models;
pub mod numerics;
pub mod output;
pub mod problems;
pub mod scenario;
pub mod vehicle;
pub mod wrench;
