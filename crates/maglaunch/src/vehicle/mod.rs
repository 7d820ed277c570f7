//! Vehicles: the launcher cart and the UAV.

pub mod cart;
pub mod uav;
