//! Vehicles: the launcher cart (the UAV joins in a later issue).

pub mod cart;
