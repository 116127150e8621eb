//! Inverse kinematics: which joint values reach a pose.

pub mod numeric;
