//! robokin: kinematics of robot manipulators.
//!
//! Every model compiles into one [`model::Chain`]: per joint a fixed placement then a motion
//! about or along the local z axis, and a fixed tool transform. [`kinematics`] computes poses
//! and Jacobians on it, [`singularity`] analyses rank, [`batch`] runs many configurations in
//! parallel.

pub mod batch;
pub mod ik;
pub mod kinematics;
pub mod linalg;
pub mod model;
pub mod singularity;
pub mod spatial;

pub use kinematics::Frame;
pub use model::{chain_from_dh, Chain, Convention, DhRow, Joint, JointKind, ModelError};
pub use spatial::Transform;
