//! Integration tests of the weldscan workspace (one binary, one module per
//! concern). Tests on the real recording find it through `WELDSCAN_DATA`.

mod boards_sim;
mod camera_real;
mod cli_bad_input;
mod closed_loop_rendered;
mod common;
mod fillet_scene;
mod groove_real;
mod groove_scene;
mod groove_sim;
mod groove_sweep;
mod handeye_real;
mod interop;
mod interop_report;
mod kr16_robot;
mod laser_real;
mod never_panics;
mod parallel;
mod passes;
mod pipeline;
mod profile_real;
mod recording;
mod reference_2019;
mod session;
mod session_sweep;
mod sim_chain;
mod sim_real;
