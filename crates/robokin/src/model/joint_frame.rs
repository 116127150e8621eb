//! A joint's moving frame in its parent's, as the dynamics apply it frame to frame: the DH
//! form `Rx(α) Rz(θ)` (α's turn exact for α ∈ {0, ±π/2, π}) or a general transform.

use crate::lanes::Real;
use crate::spatial::{with_turn, CosSin, FixedTurn, Transform, Turn, Vec3};

/// A joint's moving frame in its parent's (see [`Chain::joint_to_parent`]): after a DH step
/// `Tx(a) Rx(α) Tz(d)` the rotation is `Rx(α) Rz(θ)`, which turns a vector in 12 operations
/// instead of a general product's 15, in 6 for α ∈ {0, ±π/2, π}.
///
/// [`Chain::joint_to_parent`]: super::Chain::joint_to_parent
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointToParent<R = f64> {
    /// `R = Rx(α) Rz(θ)` with `c, s = cos θ, sin θ` and α the chain's (the same in every
    /// lane); origin `p`.
    Dh {
        c: R,
        s: R,
        alpha: FixedTurn,
        p: Vec3<R>,
    },
    General(Transform<R>),
}

impl<R: Real> Default for JointToParent<R> {
    fn default() -> Self {
        JointToParent::General(Transform::splat(&Transform::IDENTITY))
    }
}

impl<R: Real> JointToParent<R> {
    /// The frame's origin in the parent's coordinates.
    #[inline(always)]
    pub fn p(&self) -> Vec3<R> {
        match self {
            JointToParent::Dh { p, .. } => *p,
            JointToParent::General(t) => t.p,
        }
    }

    /// `R v`: a vector of this frame in the parent's coordinates.
    #[inline(always)]
    pub fn rotate(&self, v: Vec3<R>) -> Vec3<R> {
        match *self {
            JointToParent::Dh { c, s, alpha, p } => {
                with_turn!(alpha, |alpha| DhFrame { c, s, alpha, p }.rotate(v))
            }
            JointToParent::General(t) => t.rotate(v),
        }
    }

    /// `Rᵀ v`: a vector of the parent in this frame's coordinates.
    #[inline(always)]
    pub fn rotate_inv(&self, v: Vec3<R>) -> Vec3<R> {
        match *self {
            JointToParent::Dh { c, s, alpha, p } => {
                with_turn!(alpha, |alpha| DhFrame { c, s, alpha, p }.rotate_inv(v))
            }
            JointToParent::General(t) => t.rotate_inv(v),
        }
    }
}

/// The DH variant of [`JointToParent`] with α's turn as its own type `T`
/// ([`crate::spatial::Turn`]): the straight-line code of one variant, which the kernels run
/// after matching the variant once (matched per access, the vectoriser selected between the
/// variants' fields lane by lane).
#[derive(Clone, Copy, Debug)]
pub(crate) struct DhFrame<R, T> {
    /// `cos θ, sin θ`.
    pub c: R,
    pub s: R,
    /// The turn by α.
    pub alpha: T,
    /// The origin.
    pub p: Vec3<R>,
}

impl<R: Real, T: Turn<R>> DhFrame<R, T> {
    /// The turn by θ.
    #[inline(always)]
    pub fn theta(&self) -> CosSin<R> {
        CosSin {
            c: self.c,
            s: self.s,
        }
    }

    /// `R v = Rx(α) Rz(θ) v`.
    #[inline(always)]
    pub fn rotate(&self, v: Vec3<R>) -> Vec3<R> {
        let (x, y) = self.theta().turn(v[0], v[1]);
        let (y, z) = self.alpha.turn(y, v[2]);
        [x, y, z]
    }

    /// `Rᵀ v`: Rx(α) undone, then Rz(θ).
    #[inline(always)]
    pub fn rotate_inv(&self, v: Vec3<R>) -> Vec3<R> {
        let (y, z) = self.alpha.turn_inv(v[1], v[2]);
        let (x, y) = self.theta().turn_inv(v[0], y);
        [x, y, z]
    }
}
