//! Spatial inertias in a joint's own moving frame, and how they and forces move to the parent
//! joint's frame: the pieces of the CRBA done frame to frame ([`Dynamics::mass_matrix`]),
//! which, unlike rotating every link's inertia into the base, uses the DH structure of each
//! step (`R = Rx(α) Rz(θ)`: a rotation in a plane costs a third of a general one).
//!
//! [`Dynamics::mass_matrix`]: super::Dynamics::mass_matrix

use super::Force;
use crate::lanes::{splat, Real};
use crate::model::{Body, DhFrame, JointKind, JointToParent};
use crate::spatial::{add, cross, dot, scale, with_turn, Transform, Turn, Vec3};

/// A symmetric 3 × 3 matrix by its upper triangle `(xx, xy, xz, yy, yz, zz)`.
type Sym3<R> = [R; 6];

/// The entry `(a, b)` of a [`Sym3`] (`a, b < 3`).
#[inline(always)]
const fn at(a: usize, b: usize) -> usize {
    match (a, b) {
        (0, 0) => 0,
        (0, 1) | (1, 0) => 1,
        (0, 2) | (2, 0) => 2,
        (1, 1) => 3,
        (1, 2) | (2, 1) => 4,
        _ => 5,
    }
}

/// `G S Gᵀ` for `G` the turn `g` in the plane of axes `(a, b)`
/// (`(a', b') = g.turn(a, b)`, the third axis `k` fixed).
#[inline(always)]
fn rotate_in_plane<R: Real>(
    m: &Sym3<R>,
    (a, b, k): (usize, usize, usize),
    g: impl Turn<R>,
) -> Sym3<R> {
    let (aa, ab, bb) = (m[at(a, a)], m[at(a, b)], m[at(b, b)]);
    // The rows of G S in the plane, then their products with G's rows.
    let (u0, w0) = g.turn(aa, ab);
    let (u1, w1) = g.turn(ab, bb);
    let mut out = *m;
    (out[at(a, a)], out[at(a, b)]) = g.turn(u0, u1);
    out[at(b, b)] = g.turn(w0, w1).1;
    (out[at(a, k)], out[at(b, k)]) = g.turn(m[at(a, k)], m[at(b, k)]);
    out
}

/// A joint's frame in its parent's, `(R, p)`, as one variant of [`JointToParent`]: the
/// operations below match the variant once (`on_step!`), then run straight-line code of that
/// variant (matching per access let the vectoriser select between the variants' fields, lane
/// by lane, through scalar loads). `Rᵀ v` is each type's own `rotate_inv`.
trait Step<R: Real> {
    fn origin(&self) -> Vec3<R>;
    /// `R v`.
    fn rotate(&self, v: Vec3<R>) -> Vec3<R>;
    /// `R S Rᵀ`.
    fn rotate_sym(&self, m: &Sym3<R>) -> Sym3<R>;
}

/// The DH variant: `R = Rx(α) Rz(θ)`, α's turn `T` exact for α ∈ {0, ±π/2, π}.
impl<R: Real, T: Turn<R>> Step<R> for DhFrame<R, T> {
    #[inline(always)]
    fn origin(&self) -> Vec3<R> {
        self.p
    }

    #[inline(always)]
    fn rotate(&self, v: Vec3<R>) -> Vec3<R> {
        DhFrame::rotate(self, v)
    }

    #[inline(always)]
    fn rotate_sym(&self, m: &Sym3<R>) -> Sym3<R> {
        // About z first, then about x.
        let z = rotate_in_plane(m, (0, 1, 2), self.theta());
        rotate_in_plane(&z, (1, 2, 0), self.alpha)
    }
}

impl<R: Real> Step<R> for Transform<R> {
    #[inline(always)]
    fn origin(&self) -> Vec3<R> {
        self.p
    }

    #[inline(always)]
    fn rotate(&self, v: Vec3<R>) -> Vec3<R> {
        Transform::rotate(self, v)
    }

    #[inline(always)]
    fn rotate_sym(&self, m: &Sym3<R>) -> Sym3<R> {
        // R S, then its product with Rᵀ (symmetric: six entries).
        let e = |a: usize, b: usize| rotated_sym_entry(&self.r, m, a, b);
        [e(0, 0), e(0, 1), e(0, 2), e(1, 1), e(1, 2), e(2, 2)]
    }
}

/// Entry `(a, b)` of `R S Rᵀ`: row `a` of `R S`, times row `b` of `R`. A function, not a
/// closure, so that it is always inlined: out of line, the AVX2 copy's lane operations in it
/// would be calls (`crate::lanes::Avx4`).
#[inline(always)]
fn rotated_sym_entry<R: Real>(r: &[[R; 3]; 3], m: &Sym3<R>, a: usize, b: usize) -> R {
    let row = [
        product_entry(r, m, a, 0),
        product_entry(r, m, a, 1),
        product_entry(r, m, a, 2),
    ];
    dot(row, r[b])
}

/// Entry `(a, y)` of `R S`.
#[inline(always)]
fn product_entry<R: Real>(r: &[[R; 3]; 3], m: &Sym3<R>, a: usize, y: usize) -> R {
    r[a][0] * m[at(0, y)] + r[a][1] * m[at(1, y)] + r[a][2] * m[at(2, y)]
}

/// `body(x)` with `x` the variant of `step` (a [`JointToParent`]) as a [`Step`] (for a DH
/// step, a [`DhFrame`] of α's own turn type).
macro_rules! on_step {
    ($step:expr, |$x:ident| $body:expr) => {
        match $step {
            JointToParent::Dh { c, s, alpha, p } => with_turn!(*alpha, |alpha| {
                let $x = &DhFrame {
                    c: *c,
                    s: *s,
                    alpha,
                    p: *p,
                };
                $body
            }),
            JointToParent::General(t) => {
                let $x = t;
                $body
            }
        }
    };
}

/// A spatial inertia in a joint's moving frame, about its origin: mass `m`, first moment
/// `h = m c`, rotational inertia `i` (ten numbers, as Featherstone carries it).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct LocalInertia<R> {
    m: R,
    h: Vec3<R>,
    i: Sym3<R>,
}

impl<R: Real> LocalInertia<R> {
    /// Body `b` in its joint's frame.
    #[inline(always)]
    pub(super) fn of(b: &Body) -> LocalInertia<R> {
        let i = &b.inertia_at_joint;
        LocalInertia {
            m: R::splat(b.mass),
            h: splat(scale(b.com, b.mass)),
            i: splat([i[0][0], i[0][1], i[0][2], i[1][1], i[1][2], i[2][2]]),
        }
    }

    /// `self + o`.
    #[inline(always)]
    pub(super) fn add_assign(&mut self, o: &LocalInertia<R>) {
        self.m += o.m;
        self.h = add(self.h, o.h);
        for (x, y) in self.i.iter_mut().zip(&o.i) {
            *x += *y;
        }
    }

    /// `Xᵀ I X`, the same body in the frame of the parent, in which this frame is `x = (R, p)`:
    /// `h' = y + m p` with `y = R h`, and about the parent's origin
    /// `i' = R i Rᵀ + (p · (y + h')) 1 − y pᵀ − p h'ᵀ` (the parallel-axis theorem,
    /// `m ([c']×ᵀ[c']× − [R c]×ᵀ[R c]×)` with `c' = R c + p`, written with the moments).
    #[inline(always)]
    pub(super) fn in_parent(&self, x: &JointToParent<R>) -> LocalInertia<R> {
        on_step!(x, |x| self.in_parent_by(x))
    }

    #[inline(always)]
    fn in_parent_by(&self, x: &impl Step<R>) -> LocalInertia<R> {
        let p = x.origin();
        let y = x.rotate(self.h);
        let h = add(y, scale(p, self.m));
        let k = dot(p, add(y, h));
        let r = x.rotate_sym(&self.i);
        // Entry (a, b) of i'.
        let e = |a: usize, b: usize| r[at(a, b)] - (y[a] * p[b] + p[a] * h[b]);
        let i = [
            e(0, 0) + k,
            e(0, 1),
            e(0, 2),
            e(1, 1) + k,
            e(1, 2),
            e(2, 2) + k,
        ];
        LocalInertia { m: self.m, h, i }
    }

    /// `I S` for the joint's motion `S`, the unit z motion of its frame: `(i e_z, −h × e_z)`
    /// for a revolute joint, `(h × e_z, m e_z)` for a prismatic one.
    #[inline(always)]
    pub(super) fn along_axis(&self, kind: JointKind) -> Force<R> {
        let (h, z) = (self.h, R::zero());
        match kind {
            JointKind::Revolute => Force::new([self.i[2], self.i[4], self.i[5]], [-h[1], h[0], z]),
            JointKind::Prismatic => Force::new([h[1], -h[0], z], [z, z, self.m]),
        }
    }
}

/// `Sᵀ F` for the unit z motion `S` of a joint of `kind`.
#[inline(always)]
pub(super) fn axis_dot<R: Real>(kind: JointKind, f: &Force<R>) -> R {
    match kind {
        JointKind::Revolute => f.n()[2],
        JointKind::Prismatic => f.f()[2],
    }
}

/// `X* F`: a force of a joint's frame in its parent's, `(R n + p × R f, R f)` (the CRBA's
/// columns and the RNEA's backward pass: matched per access there, the AVX2 copy of
/// `rnea-lanes` counted 11 % more).
#[inline(always)]
pub(super) fn force_to_parent<R: Real>(x: &JointToParent<R>, f: &Force<R>) -> Force<R> {
    on_step!(x, |x| {
        let lin = x.rotate(f.f());
        Force::new(add(x.rotate(f.n()), cross(x.origin(), lin)), lin)
    })
}

/// `X m` for two motions `m = (ω, v)` of the parent's frame (the RNEA's velocity and
/// acceleration): `(Rᵀ ω, Rᵀ (v + ω × p))` in the joint's frame `x = (R, p)`, with the step's
/// variant matched once for both.
#[inline(always)]
pub(super) fn motions_to_child<R: Real>(
    x: &JointToParent<R>,
    [(w0, v0), (w1, v1)]: [(Vec3<R>, Vec3<R>); 2],
) -> [(Vec3<R>, Vec3<R>); 2] {
    on_step!(x, |x| {
        let p = x.origin();
        [
            (x.rotate_inv(w0), x.rotate_inv(add(v0, cross(w0, p)))),
            (x.rotate_inv(w1), x.rotate_inv(add(v1, cross(w1, p)))),
        ]
    })
}

/// `x`, built again from its variant's fields: stored into the workspace, a plain copy of
/// the enum moved all of its bytes (those of a general transform, 12 lane values) whatever
/// the variant, this writes only the fields of `x`'s.
#[inline(always)]
pub(super) fn variant_copy<R: Real>(x: &JointToParent<R>) -> JointToParent<R> {
    match *x {
        JointToParent::Dh { c, s, alpha, p } => JointToParent::Dh { c, s, alpha, p },
        JointToParent::General(t) => JointToParent::General(t),
    }
}
