//! Robot descriptions. Every way of describing an arm (standard DH, modified DH, a joint list
//! built by hand, later URDF) compiles into one [`Chain`]; the algorithms see nothing else.

mod chain;
mod coupling;
mod dh;
mod dh_from_chain;
mod inertial;
mod joint_frame;
pub mod urdf;

#[cfg(test)]
pub(crate) use chain::quarter_turn_chain;
pub use chain::{check_limits, sample_range, Chain, Joint, JointKind};
pub use coupling::Coupling;
pub use dh::{chain_from_dh, Convention, DhRow};
pub use dh_from_chain::{dh_from_chain, DhTable, DH_EPS};
pub use inertial::{Body, Drive, LinkInertia, Mat3};
pub(crate) use joint_frame::DhFrame;
pub use joint_frame::JointToParent;

pub use crate::errors::ModelError;
