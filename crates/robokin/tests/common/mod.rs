//! Chain builders shared by the integration tests (each test file is its own crate and uses
//! some of them, hence the `dead_code` allowance).
#![allow(dead_code)]

use robokin::spatial::Transform;
use robokin::{chain_from_dh, Chain, Convention, DhRow, JointKind};

pub const R: Option<JointKind> = Some(JointKind::Revolute);
pub const P: Option<JointKind> = Some(JointKind::Prismatic);

/// A DH row `(kind, θ, d, a, α)` without limits or name; kind `None` is a constant row.
pub fn row(kind: Option<JointKind>, theta: f64, d: f64, a: f64, alpha: f64) -> DhRow {
    DhRow {
        kind,
        theta,
        d,
        a,
        alpha,
        limits: None,
        name: String::new(),
    }
}

/// A standard-DH chain between `base` and `tool`.
pub fn chain(rows: &[DhRow], base: Transform, tool: Transform) -> Chain {
    chain_from_dh(rows, Convention::Standard, base, tool).unwrap()
}

/// A standard-DH chain with identity base and tool.
pub fn std_chain(rows: &[DhRow]) -> Chain {
    chain(rows, Transform::IDENTITY, Transform::IDENTITY)
}

/// The planar 2R arm with links `l1`, `l2`, without inertial data.
pub fn planar_2r(l1: f64, l2: f64) -> Chain {
    std_chain(&[row(R, 0.0, 0.0, l1, 0.0), row(R, 0.0, 0.0, l2, 0.0)])
}
