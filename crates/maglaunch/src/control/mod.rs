//! Control-oriented tools of the models: trims, linearisations (`linear`) and the lateral
//! stabiliser's LQR design (`lqr`). They use the launch layer only, so that both the scenario
//! builder (which designs an LQR law) and the analyses (`maglaunch modes`) stand on them.

pub mod linear;
pub mod lqr;
