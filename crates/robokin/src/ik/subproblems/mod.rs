//! The canonical subproblems of inverse kinematics, in the geometric form of Elias & Wen,
//! "IK-Geo: Unified robot inverse kinematics using subproblem decomposition" (2022/2024).
//! Each finds the angles of one or two rotations `R(k, θ)` (unit axis `k`, right-handed)
//! from a geometric condition:
//!
//! - SP1: `R(k, θ) p1 = p2`, one angle.
//! - SP2: `R(k1, θ1) p1 = R(k2, θ2) p2`, two angles, up to two solutions.
//! - SP3: `‖R(k, θ) p1 − p2‖ = d`, up to two solutions.
//! - SP4: `hᵀ R(k, θ) p = d`, up to two solutions.
//! - SP5: `p0 + R(k1, θ1) p1 = p2 + R(k2, θ2)(p3 + R(k3, θ3) p4)`, three angles, up to four.
//! - SP6: `h1ᵀ R(k1, θ1) p1 + h2ᵀ R(k2, θ2) p2 = d1`, `h3ᵀ R(k3, θ1) p3 + h4ᵀ R(k4, θ2) p4 = d2`,
//!   two angles, up to four.
//!
//! SP5 and SP6 both come down to two equations linear in `(cos θa, sin θa, cos θb, sin θb)`
//! (see [`circles`]), whose one remaining condition is a trigonometric polynomial of degree 2
//! in one angle, a quartic in the tangent of its half angle ([`quartic_roots`]).
//!
//! Every solver returns the least-squares answer when no exact one exists (flagged
//! `exact = false`) and says when the angle is arbitrary (`free`: the condition holds for every
//! θ, e.g. `p1` on the axis in SP1); a free angle is returned as 0 and the caller picks it.
//! "Exact" and "free" are decided with [`EXACT_TOL`] and [`FREE_TOL`], relative to the
//! lengths of the vectors involved, so they do not depend on the units of the model.
//!
//! Files: one per subproblem (`sp1` … `sp6`); `circles` solves the two linear equations in
//! two unit vectors that SP5 and SP6 reduce to, `polynomial` the trigonometric and quartic
//! roots behind them; this file has the rotations, the matrix helpers and the result types
//! the subproblems share.

mod circles;
mod polynomial;
mod sp1;
mod sp2;
mod sp3;
mod sp4;
mod sp5;
mod sp6;

pub use circles::*;
pub use polynomial::*;
pub use sp1::*;
pub use sp2::*;
pub use sp3::*;
pub use sp4::*;
pub use sp5::*;
pub use sp6::*;

pub use crate::errors::NoUniqueSolution;
use crate::spatial::{add, cross, dot, norm, scale, sin_cos, sub, Vec3};

/// A 3 × 3 rotation matrix, row-major.
pub type Mat3 = [[f64; 3]; 3];

/// A subproblem equation counts as solved exactly when its residual is at most this fraction of
/// the lengths involved (e.g. `|‖R p1 − p2‖ − d| ≤ EXACT_TOL · (‖p1‖ + ‖p2‖)` for SP3).
pub const EXACT_TOL: f64 = 1e-10;

/// An angle counts as free when the component that would fix it is at most this fraction of
/// its vector (SP1: the part of `p1` off the axis; SP4: the amplitude of `hᵀ R(k, θ) p`).
pub const FREE_TOL: f64 = 1e-10;

/// A subproblem is well conditioned when its vectors are at least this fraction of their
/// length off the axis and (SP3, SP4) the two roots at least this far apart in sine: its
/// angles then keep nearly every digit, so a solution built only from such subproblems needs
/// no check against the pose.
pub const CONDITION_MIN: f64 = 1e-3;

/// A well-conditioned SP1's residual is at most this fraction of its lengths (rounding only).
const CONDITIONED_TOL: f64 = 1e-12;

/// `atan2(y, x)` within 2 ε of the library function, without its special-case paths: the
/// ratio of the smaller to the larger magnitude reduced about 0.5, 1 or 1.5 and the odd
/// polynomial of fdlibm's `atan` (its coefficients and its split values of atan(0.5), atan(1),
/// atan(1.5), π/2), then the octant restored. Zeros, infinities and NaN take the library path.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    const HI: [f64; 4] = [
        4.636_476_090_008_061e-1,
        std::f64::consts::FRAC_PI_4,
        9.827_937_232_473_29e-1,
        std::f64::consts::FRAC_PI_2,
    ];
    const LO: [f64; 4] = [
        2.269_877_745_296_168_7e-17,
        3.061_616_997_868_383e-17,
        1.390_331_103_123_099_8e-17,
        6.123_233_995_736_766e-17,
    ];
    const PI_LO: f64 = 1.224_646_799_147_353_2e-16;
    let (ax, ay) = (x.abs(), y.abs());
    // Both in (0, ∞) when their product is within (1e-300, 1e300) (NaN fails every
    // comparison; tiny or huge products send finite arguments to the library too, which is
    // only slower): one product and two comparisons. Bounds at 0 and ∞ are compiled into
    // tests of the bits (a floating-point class), four times the instructions.
    let both = ax * ay;
    if !(both > 1e-300 && both < 1e300) {
        return y.atan2(x);
    }
    // atan(ay / ax) in [0, π/2], as fdlibm's atan of a non-negative argument.
    let t = ay / ax;
    let (id, r) = if t < 0.4375 {
        (usize::MAX, t)
    } else if t < 0.6875 {
        (0, (2.0 * t - 1.0) / (2.0 + t))
    } else if t < 1.1875 {
        (1, (t - 1.0) / (t + 1.0))
    } else if t < 2.4375 {
        (2, (t - 1.5) / (1.0 + 1.5 * t))
    } else {
        (3, -1.0 / t)
    };
    let z = r * r;
    let w = z * z;
    let s1 = z
        * (3.333_333_333_333_293e-1
            + w * (1.428_571_427_250_346_6e-1
                + w * (9.090_887_133_436_507e-2
                    + w * (6.661_073_137_387_531e-2
                        + w * (4.976_877_994_615_932_4e-2 + w * 1.628_582_011_536_578_2e-2)))));
    let s2 = w
        * (-1.999_999_999_987_648_3e-1
            + w * (-1.111_111_040_546_235_6e-1
                + w * (-7.691_876_205_044_83e-2
                    + w * (-5.833_570_133_790_573_5e-2 + w * -3.653_157_274_421_691_6e-2))));
    let a = if id == usize::MAX {
        r - r * (s1 + s2)
    } else {
        HI[id] - ((r * (s1 + s2) - LO[id]) - r)
    };
    // Back to the octant of (x, y).
    let a = if x > 0.0 {
        a
    } else {
        std::f64::consts::PI - (a - PI_LO)
    };
    if y < 0.0 {
        -a
    } else {
        a
    }
}

/// The rotation `R(k, θ) = I + sin θ K + (1 − cos θ) K²` (Rodrigues), `k` a unit vector.
#[inline(always)]
pub fn rot(k: Vec3, theta: f64) -> Mat3 {
    rot_sin_cos(k, sin_cos(theta))
}

/// [`rot`] by the angle of sine and cosine `(s, c)` (a subproblem's, without a new `sin_cos`).
#[inline(always)]
pub fn rot_sin_cos(k: Vec3, (s, c): (f64, f64)) -> Mat3 {
    let v = 1.0 - c;
    let [x, y, z] = k;
    [
        [c + v * x * x, v * x * y - s * z, v * x * z + s * y],
        [v * x * y + s * z, c + v * y * y, v * y * z - s * x],
        [v * x * z - s * y, v * y * z + s * x, c + v * z * z],
    ]
}

/// `R(k, θ) v` without forming the matrix: `v cos θ + (k × v) sin θ + k (k·v)(1 − cos θ)`.
/// Always inlined, as `rot`: the solvers call both in their innermost loops.
#[inline(always)]
pub fn rotate(k: Vec3, theta: f64, v: Vec3) -> Vec3 {
    let (s, c) = sin_cos(theta);
    rotate_sin_cos(k, (s, c), v)
}

/// [`rotate`] by the angle of sine and cosine `(s, c)`.
#[inline]
pub fn rotate_sin_cos(k: Vec3, (s, c): (f64, f64), v: Vec3) -> Vec3 {
    let kv = dot(k, v) * (1.0 - c);
    let kxv = cross(k, v);
    std::array::from_fn(|i| v[i] * c + kxv[i] * s + k[i] * kv)
}

/// A fixed vector `v` turned about a fixed unit axis `k`, its parts set up once (constants
/// of an arm): with `e = k (k·v)` (along the axis), `a = v − e`, `b = k × v`, Rodrigues'
/// `R(k, θ) v = a cos θ + b sin θ + e`, and `hᵀ R(k, θ) v` has the [`trig_terms`]
/// `[hᵀe, hᵀa, hᵀb]`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Turned {
    a: Vec3,
    b: Vec3,
    e: Vec3,
}

impl Turned {
    pub fn new(k: Vec3, v: Vec3) -> Turned {
        let e = scale(k, dot(k, v));
        Turned {
            a: sub(v, e),
            b: cross(k, v),
            e,
        }
    }

    /// `R(k, θ) v` for `(sin θ, cos θ) = (s, c)`.
    #[inline(always)]
    pub fn at(&self, (s, c): (f64, f64)) -> Vec3 {
        std::array::from_fn(|i| self.a[i] * c + self.b[i] * s + self.e[i])
    }

    /// `[C, A, B]` of `hᵀ R(k, θ) v = C + A cos θ + B sin θ`, as [`trig_terms`]`(h, k, v)`.
    #[inline(always)]
    pub fn terms(&self, h: Vec3) -> [f64; 3] {
        [dot(h, self.e), dot(h, self.a), dot(h, self.b)]
    }
}

#[inline]
pub fn mat_vec(a: &Mat3, v: Vec3) -> Vec3 {
    [dot(a[0], v), dot(a[1], v), dot(a[2], v)]
}

/// `aᵀ v`.
#[inline]
pub fn mat_t_vec(a: &Mat3, v: Vec3) -> Vec3 {
    std::array::from_fn(|j| a[0][j] * v[0] + a[1][j] * v[1] + a[2][j] * v[2])
}

#[inline]
pub fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

/// `aᵀ b`.
#[inline]
pub fn mat_t_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| a[0][i] * b[0][j] + a[1][i] * b[1][j] + a[2][i] * b[2][j])
    })
}

/// `a bᵀ`.
#[inline]
pub fn mat_mul_t(a: &Mat3, b: &Mat3) -> Mat3 {
    std::array::from_fn(|i| std::array::from_fn(|j| dot(a[i], b[j])))
}

/// `v` without its component along the unit vector `k`.
#[inline]
fn off_axis(k: Vec3, v: Vec3) -> Vec3 {
    sub(v, scale(k, dot(k, v)))
}

/// One angle of a subproblem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Angle {
    pub theta: f64,
    pub exact: bool,
    pub free: bool,
    /// Exact to rounding and far from degenerate (see [`CONDITION_MIN`]).
    pub conditioned: bool,
}

/// Up to two angles (SP3, SP4), `count` of them valid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Angles {
    pub theta: [f64; 2],
    pub count: usize,
    pub exact: bool,
    pub free: bool,
    /// Two distinct exact roots, far from degenerate (see [`CONDITION_MIN`]).
    pub conditioned: bool,
}

/// Up to two angle pairs (SP2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnglePairs {
    pub theta: [(f64, f64); 2],
    pub count: usize,
    pub exact: bool,
    /// Whether `θ1`, `θ2` are free (the vector lies on its axis).
    pub free: (bool, bool),
    /// Two distinct exact pairs, far from degenerate (see [`sp2`] and [`CONDITION_MIN`]).
    pub conditioned: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// splitmix64 uniforms in [−1, 1): reproducible random instances.
    pub(super) struct Rng(pub(super) u64);
    impl Rng {
        pub(super) fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            2.0 * (((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64) - 1.0
        }
        pub(super) fn vec(&mut self) -> Vec3 {
            [self.next(), self.next(), self.next()]
        }
        pub(super) fn unit(&mut self) -> Vec3 {
            let v = self.vec();
            scale(v, 1.0 / norm(v))
        }
        pub(super) fn angle(&mut self) -> f64 {
            std::f64::consts::PI * self.next()
        }
    }

    pub(super) fn wrap(x: f64) -> f64 {
        let t = std::f64::consts::TAU;
        x - t * (x / t).round()
    }

    pub(super) fn close(a: Vec3, b: Vec3, tol: f64) -> bool {
        norm(sub(a, b)) <= tol
    }

    #[test]
    fn fast_atan2_matches_the_library() {
        let mut rng = Rng(9);
        let mut worst = 0.0f64;
        for k in 0..200_000 {
            // Magnitudes over many decades, and exact ratios at the split points.
            let scale = 10f64.powi(k % 13 - 6);
            let (y, x) = (rng.next() * scale, rng.next());
            let (y, x) = if k % 7 == 0 { (x * 0.4375, x) } else { (y, x) };
            worst = worst.max((atan2(y, x) - y.atan2(x)).abs());
        }
        assert!(worst <= 2.0 * f64::EPSILON, "worst error {worst:e}");
        // Arguments whose product underflows or overflows (the library's path) and ratios
        // that do (the fast path, with an infinite or subnormal ratio), in every quadrant.
        for (y, x) in [
            (1e-200, 1e-200),
            (1e200, 1e200),
            (1e300, 1e-300),
            (1e-300, 1e300),
            (1e-160, 1e-160),
            (3e-310, 0.5),
        ] {
            for (sy, sx) in [(1.0f64, 1.0f64), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
                let (y, x) = (sy * y, sx * x);
                let want = y.atan2(x);
                assert!((atan2(y, x) - want).abs() <= 2.0 * f64::EPSILON * want.abs().max(1e-300));
            }
        }
        for (y, x) in [
            (0.0, 1.0),
            (-0.0, -1.0),
            (1.0, 0.0),
            (f64::INFINITY, 1.0),
            (1.0, -1.0),
        ] {
            assert_eq!(atan2(y, x), y.atan2(x));
        }
        assert!(atan2(f64::NAN, 1.0).is_nan());
    }

    #[test]
    fn rotation_is_rodrigues() {
        let mut rng = Rng(1);
        for _ in 0..100 {
            let (k, th, v) = (rng.unit(), rng.angle(), rng.vec());
            let (s, c) = th.sin_cos();
            // v cos θ + (k × v) sin θ + k (k·v)(1 − cos θ)
            let want = add(
                add(scale(v, c), scale(cross(k, v), s)),
                scale(k, dot(k, v) * (1.0 - c)),
            );
            assert!(close(mat_vec(&rot(k, th), v), want, 1e-14));
            assert!(close(rotate(k, th, v), want, 1e-14));
        }
    }

    #[test]
    fn turned_parts_are_rodrigues_and_the_sp4_terms() {
        let mut rng = Rng(17);
        for _ in 0..1000 {
            let (k, v, h, th) = (rng.unit(), rng.vec(), rng.vec(), rng.angle());
            let turned = Turned::new(k, v);
            let sc = th.sin_cos();
            assert!(close(turned.at(sc), rotate(k, th, v), 1e-14));
            let [c, a, b] = turned.terms(h);
            let want = trig_terms(h, k, v);
            assert!(
                (c - want[0])
                    .abs()
                    .max((a - want[1]).abs())
                    .max((b - want[2]).abs())
                    < 1e-14
            );
            // hᵀ R(k, θ) v = C + A cos θ + B sin θ.
            let hv = dot(h, rotate(k, th, v));
            assert!((c + a * sc.1 + b * sc.0 - hv).abs() < 1e-14);
            // The SP4 of those terms is that of the vectors.
            let d = hv;
            let (x, y) = (
                Sp4::from_terms([c, a, b], norm(h) * norm(v)),
                Sp4::new(h, k, v),
            );
            let (sx, sy) = (x.solve(d), y.solve(d));
            assert_eq!((sx.count, sx.exact, sx.free), (sy.count, sy.exact, sy.free));
            for (tx, ty) in sx.theta.iter().zip(&sy.theta) {
                assert!((tx - ty).abs() < 1e-9, "{tx} vs {ty}");
            }
        }
    }

    #[test]
    fn matrix_helpers_agree() {
        let mut rng = Rng(5);
        let a = rot(rng.unit(), rng.angle());
        let b = rot(rng.unit(), rng.angle());
        let v = rng.vec();
        let ab = mat_mul(&a, &b);
        assert!(close(mat_vec(&ab, v), mat_vec(&a, mat_vec(&b, v)), 1e-14));
        let atb = mat_t_mul(&a, &b);
        assert!(close(
            mat_vec(&atb, v),
            mat_t_vec(&a, mat_vec(&b, v)),
            1e-14
        ));
        let abt = mat_mul_t(&a, &b);
        assert!(close(
            mat_vec(&abt, v),
            mat_vec(&a, mat_t_vec(&b, v)),
            1e-14
        ));
    }
}
