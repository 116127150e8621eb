//! Spatial inertias about the base origin, and the 3 × 3 products they are made of.

use std::ops::Mul;

use super::{add, cross, dot, scale, sub, Force, Motion, Transform, Vec3};
use crate::lanes::{splat, Real};
use crate::model::Body;

/// A 3 × 3 matrix (of lanes).
pub(crate) type Mat3<R> = [[R; 3]; 3];

/// `A x` for a 3 × 3 matrix.
#[inline(always)]
pub(crate) fn mat3_apply<R: Real>(a: &Mat3<R>, x: Vec3<R>) -> Vec3<R> {
    [dot(a[0], x), dot(a[1], x), dot(a[2], x)]
}

/// `Aᵀ x` for a 3 × 3 matrix.
#[inline(always)]
pub(crate) fn mat3_apply_t<R: Real>(a: &Mat3<R>, x: Vec3<R>) -> Vec3<R> {
    let col = |k: usize| a[0][k] * x[0] + a[1][k] * x[1] + a[2][k] * x[2];
    [col(0), col(1), col(2)]
}

/// `(R I_c Rᵀ)_xy − m c_x c_y`, from `ri = R I_c`. A function, not a closure, so that it is
/// always inlined: out of line, the AVX2 copy's lane operations in it would be calls
/// (`crate::lanes::Avx4`).
#[inline(always)]
fn about_origin_entry<R: Real>(
    ri: &Mat3<R>,
    r: &Mat3<R>,
    c: Vec3<R>,
    m: f64,
    x: usize,
    y: usize,
) -> R {
    dot(ri[x], r[y]) - c[x] * m * c[y]
}

/// A spatial inertia about the base origin: mass `m`, first moment `h = m c`, rotational
/// inertia `i` about the origin. Times a motion it gives the momentum
/// `(i ω + h × v, m v − h × ω)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Inertia<R = f64> {
    pub(crate) m: R,
    pub(crate) h: Vec3<R>,
    pub(crate) i: Mat3<R>,
}

impl<R: Real> Inertia<R> {
    /// Body `b`, whose moving frame is `(r, p)` in the base: `i = R I_c Rᵀ − m [c]×²` with
    /// `c` the centre of mass in the base.
    #[inline(always)]
    pub(crate) fn of(b: &Body, t: &Transform<R>) -> Inertia<R> {
        let c = add(t.rotate(splat(b.com)), t.p);
        let (r, ic, m) = (&t.r, &b.inertia, b.mass);
        // R I_c, then its product with Rᵀ, which is symmetric: six entries.
        let mut ri = [[R::zero(); 3]; 3];
        for (row, rx) in ri.iter_mut().zip(r) {
            for (y, v) in row.iter_mut().enumerate() {
                *v = rx[0] * ic[0][y] + rx[1] * ic[1][y] + rx[2] * ic[2][y];
            }
        }
        let e = |x: usize, y: usize| about_origin_entry(&ri, r, c, m, x, y);
        let cc = dot(c, c) * m;
        let (xy, xz, yz) = (e(0, 1), e(0, 2), e(1, 2));
        Inertia {
            m: R::splat(m),
            h: scale(c, R::splat(m)),
            i: [
                [e(0, 0) + cc, xy, xz],
                [xy, e(1, 1) + cc, yz],
                [xz, yz, e(2, 2) + cc],
            ],
        }
    }

    #[inline(always)]
    pub(crate) fn add_assign(&mut self, o: &Inertia<R>) {
        self.m += o.m;
        self.h = add(self.h, o.h);
        for (a, b) in self.i.iter_mut().zip(&o.i) {
            for (x, y) in a.iter_mut().zip(b) {
                *x += *y;
            }
        }
    }
}

/// `I m`: the momentum of a body of inertia `I` moving with `m`,
/// `(i ω + h × v, m v − h × ω)`.
impl<R: Real> Mul<&Motion<R>> for &Inertia<R> {
    type Output = Force<R>;
    #[inline(always)]
    fn mul(self, x: &Motion<R>) -> Force<R> {
        let (w, v) = (x.w(), x.v());
        let i = &self.i;
        let iw = [
            i[0][0] * w[0] + i[0][1] * w[1] + i[0][2] * w[2],
            i[1][0] * w[0] + i[1][1] * w[1] + i[1][2] * w[2],
            i[2][0] * w[0] + i[2][1] * w[1] + i[2][2] * w[2],
        ];
        Force::new(
            add(iw, cross(self.h, v)),
            sub(scale(v, self.m), cross(self.h, w)),
        )
    }
}
