//! quadfmu: the PPASMC quadrotor flight controller of Li et al. (2026), its ASMC and APID
//! baselines and the 6-DOF plant with input saturation, as plain Rust (`core`) and as FMI 2.0
//! Co-Simulation FMUs (`fmi`) and a C API for direct linking (`capi`): the only two modules with
//! `extern "C"` and `unsafe`.
#![deny(unsafe_op_in_unsafe_fn)]

pub mod capi;
pub mod core;
pub mod fmi;
