//! Inverse kinematics.

pub mod analytic;
pub mod subproblems;
