//! `maglaunch`: simulation of UAV launches from a superconducting magnetic-levitation
//! launcher (the GABRIEL launcher of Electronics 2023, 12, 2883).
//!
//! Architecture (see `docs/model.md`): `frames` and `body` (6-DOF rigid body, the paper's
//! Eqs. 1-6), `wrench` (force at a point -> force and moment), `models` (one file per force
//! model), `vehicle` (the cart), `launch` (the coupled system and its run loop), `scenario`
//! (file types, validation, presets), `output` (CSV and JSON exporters), `analysis`
//! (metrics, the paper's claims). The library prints nothing; the CLI owns the terminal.

pub mod analysis;
pub mod body;
pub mod frames;
pub mod identification;
pub mod launch;
pub mod magnetics;
pub mod models;
pub mod output;
pub mod scenario;
pub mod vehicle;
pub mod wrench;
