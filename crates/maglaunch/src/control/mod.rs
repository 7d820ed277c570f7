//! Control-oriented tools of the models: trims, linearisations (`linear`), the lateral
//! stabiliser's LQR design (`lqr`) and the margins of a loop broken at one point
//! (`margins`). They use the launch layer only, so that both the scenario
//! builder (which designs an LQR law) and the analyses (`maglaunch modes`) stand on them.

pub mod linear;
pub mod lqr;
pub mod margins;
