//! Rigid transforms and the few vector operations the kinematics needs.
//!
//! A [`Transform`] is a rotation `r` (row-major 3×3) and a translation `p`; it maps a point
//! `x` of its child frame to `r x + p` in its parent frame. Composition `a.compose(&b)` is the
//! matrix product `A B` of the homogeneous 4×4 forms.
//!
//! Files: `vec3` (3-vector operations), `trig` (sine and cosine together), `rotation` (the
//! rotation logarithm), `turn` (rotations in a coordinate plane, the fixed quarter turns of DH
//! steps exact), `transform` ([`Transform`]), `pose` (user poses checked to their precision, or
//! projected onto the nearest rigid transform), `motion` (spatial motions and forces, `Motion`
//! and `Force`, and the 6-array [`Vec6`]) and `inertia` (spatial inertias).

mod inertia;
mod motion;
mod pose;
mod rotation;
mod transform;
mod trig;
mod turn;
mod vec3;

pub(crate) use inertia::*;
pub use motion::Vec6;
pub(crate) use motion::*;
pub use pose::*;
pub use rotation::*;
pub use transform::*;
pub use trig::*;
pub(crate) use turn::with_turn;
pub use turn::{CosSin, FixedTurn, HalfTurn, NoTurn, QuarterTurn, QuarterTurnBack, Turn};
pub use vec3::*;
