//! The canonical subproblems of inverse kinematics, in the geometric form of Elias & Wen,
//! "IK-Geo: Unified robot inverse kinematics using subproblem decomposition" (2022/2024).
//! Each finds the angles of one or two rotations `R(k, θ)` (unit axis `k`, right-handed)
//! from a geometric condition:
//!
//! - SP1: `R(k, θ) p1 = p2`, one angle.
//! - SP2: `R(k1, θ1) p1 = R(k2, θ2) p2`, two angles, up to two solutions.
//! - SP3: `‖R(k, θ) p1 − p2‖ = d`, up to two solutions.
//! - SP4: `hᵀ R(k, θ) p = d`, up to two solutions.
//!
//! Every solver returns the least-squares answer when no exact one exists (flagged
//! `exact = false`) and says when the angle is arbitrary (`free`: the condition holds for every
//! θ, e.g. `p1` on the axis in SP1); a free angle is returned as 0 and the caller picks it.
//! "Exact" and "free" are decided with [`EXACT_TOL`] and [`FREE_TOL`], relative to the
//! lengths of the vectors involved, so they do not depend on the units of the model.

use crate::spatial::{cross, dot, norm, scale, sin_cos, sub, Vec3};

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
    if !(ax > 0.0 && ay > 0.0 && ax.is_finite() && ay.is_finite()) {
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
#[inline]
pub fn rot(k: Vec3, theta: f64) -> Mat3 {
    let (s, c) = sin_cos(theta);
    let v = 1.0 - c;
    let [x, y, z] = k;
    [
        [c + v * x * x, v * x * y - s * z, v * x * z + s * y],
        [v * x * y + s * z, c + v * y * y, v * y * z - s * x],
        [v * x * z - s * y, v * y * z + s * x, c + v * z * z],
    ]
}

/// `R(k, θ) v` without forming the matrix: `v cos θ + (k × v) sin θ + k (k·v)(1 − cos θ)`.
#[inline]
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
}

/// SP1: `θ` with `R(k, θ) p1 = p2`; least squares (the angle between the projections of `p1`
/// and `p2` on the plane normal to `k`) when the two differ in length or height along `k`.
#[inline]
pub fn sp1(k: Vec3, p1: Vec3, p2: Vec3) -> Angle {
    let (k1, k2) = (dot(k, p1), dot(k, p2));
    let a = sub(p1, scale(k, k1));
    let b = sub(p2, scale(k, k2));
    let theta = atan2(dot(k, cross(a, b)), dot(a, b));
    let (aa, bb) = (dot(a, a), dot(b, b));
    // ‖p‖² = ‖a‖² + (k·p)²: one square root for the larger length.
    let size = (aa + k1 * k1).max(bb + k2 * k2).sqrt();
    let (na, nb) = (aa.sqrt(), bb.sqrt());
    let residual = (na - nb).abs().max((k1 - k2).abs());
    let free = na <= FREE_TOL * size;
    Angle {
        theta: if free { 0.0 } else { theta },
        exact: residual <= EXACT_TOL * size,
        free,
        conditioned: residual <= CONDITIONED_TOL * size && na.min(nb) >= CONDITION_MIN * size,
    }
}

/// SP4: `θ` with `hᵀ R(k, θ) p = d`. `hᵀ R p = C + A cos θ + B sin θ` with `C = (hᵀk)(kᵀp)`,
/// so `θ = atan2(B, A) ± acos((d − C) / √(A² + B²))`; beyond ±1 the nearest single angle.
#[inline]
pub fn sp4(h: Vec3, k: Vec3, p: Vec3, d: f64) -> Angles {
    Sp4::new(h, k, p).solve(d)
}

/// The terms of SP4 that do not depend on `d`: set up once where `h`, `k`, `p` are fixed
/// (constants of the arm), then [`Sp4::solve`] per target.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sp4 {
    c: f64,
    r: f64,
    phi: f64,
    /// sin φ, cos φ.
    sc_phi: (f64, f64),
    size: f64,
}

impl Sp4 {
    #[inline]
    pub fn new(h: Vec3, k: Vec3, p: Vec3) -> Sp4 {
        let a = dot(h, off_axis(k, p));
        let b = dot(h, cross(k, p));
        // Not hypot: the lengths of an arm are nowhere near overflow, and sqrt is much cheaper.
        let r = (a * a + b * b).sqrt();
        Sp4 {
            c: dot(h, k) * dot(k, p),
            r,
            phi: atan2(b, a),
            sc_phi: if r > 0.0 { (b / r, a / r) } else { (0.0, 1.0) },
            size: norm(h) * norm(p),
        }
    }

    #[inline]
    pub fn solve(&self, d: f64) -> Angles {
        self.solve_sin_cos(d).0
    }

    /// [`Sp4::solve`] with the sine and cosine of each angle, from the terms at hand (cheaper
    /// than `sin_cos` of the angle).
    #[inline]
    pub fn solve_sin_cos(&self, d: f64) -> (Angles, [(f64, f64); 2]) {
        let Sp4 {
            c,
            r,
            phi,
            sc_phi: (sp, cp),
            size,
        } = *self;
        let rhs = d - c;
        if r <= FREE_TOL * size {
            let angles = Angles {
                theta: [0.0; 2],
                count: 1,
                exact: rhs.abs() <= EXACT_TOL * size.max(d.abs()),
                free: true,
                conditioned: false,
            };
            return (angles, [(0.0, 1.0); 2]);
        }
        let x = rhs / r;
        if x.abs() >= 1.0 {
            // One (double or nearest) root: cos(θ − φ) = ±1.
            let (theta, sc) = if x > 0.0 {
                (phi, (sp, cp))
            } else {
                (phi + std::f64::consts::PI, (-sp, -cp))
            };
            let angles = Angles {
                theta: [theta, theta],
                count: 1,
                exact: rhs.abs() - r <= EXACT_TOL * size.max(d.abs()),
                free: false,
                conditioned: false,
            };
            return (angles, [sc; 2]);
        }
        let delta = x.acos();
        // sin δ = √(1 − x²), with (1 − x)(1 + x) keeping its digits near ±1.
        let sd = ((1.0 - x) * (1.0 + x)).sqrt();
        let angles = Angles {
            theta: [phi + delta, phi - delta],
            count: 2,
            exact: true,
            free: false,
            // The roots' sensitivity to rounding in x is 1 / sin δ.
            conditioned: sd >= CONDITION_MIN && r >= CONDITION_MIN * size,
        };
        let sc = [
            (sp * x + cp * sd, cp * x - sp * sd),
            (sp * x - cp * sd, cp * x + sp * sd),
        ];
        (angles, sc)
    }
}

/// SP3: `θ` with `‖R(k, θ) p1 − p2‖ = d`, as SP4: `p2ᵀ R p1 = (‖p1‖² + ‖p2‖² − d²) / 2`.
#[inline]
pub fn sp3(k: Vec3, p1: Vec3, p2: Vec3, d: f64) -> Angles {
    Sp3::new(k, p1, p2).solve(d)
}

/// SP3 set up for fixed `k`, `p1`, `p2` (as [`Sp4`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Sp3 {
    sp4: Sp4,
    /// `(‖p1‖² + ‖p2‖²) / 2`.
    half: f64,
}

impl Sp3 {
    #[inline]
    pub fn new(k: Vec3, p1: Vec3, p2: Vec3) -> Sp3 {
        Sp3 {
            sp4: Sp4::new(p2, k, p1),
            half: 0.5 * (dot(p1, p1) + dot(p2, p2)),
        }
    }

    #[inline]
    pub fn solve(&self, d: f64) -> Angles {
        self.solve_sin_cos(d).0
    }

    /// [`Sp4::solve_sin_cos`].
    #[inline]
    pub fn solve_sin_cos(&self, d: f64) -> (Angles, [(f64, f64); 2]) {
        self.sp4.solve_sin_cos(self.half - 0.5 * d * d)
    }
}

/// SP2: `θ1, θ2` with `R(k1, θ1) p1 = R(k2, θ2) p2` (`k1`, `k2` not parallel). Both sides
/// are the vector `v` on the two cones `k1ᵀv = k1ᵀp1`, `k2ᵀv = k2ᵀp2` of the common length;
/// `v = α k1 + β k2 + γ k1 × k2` with `γ = ±…`. Least squares (unit directions, `γ = 0`) when
/// the lengths differ or the cones do not meet.
pub fn sp2(k1: Vec3, p1: Vec3, k2: Vec3, p2: Vec3) -> AnglePairs {
    let (n1, n2) = (norm(p1), norm(p2));
    let size = n1.max(n2);
    if size == 0.0 {
        return AnglePairs {
            theta: [(0.0, 0.0); 2],
            count: 1,
            exact: true,
            free: (true, true),
        };
    }
    // A zero vector has no direction: any unit direction serves, the pair is free anyway.
    let unit = |p: Vec3, n: f64, k: Vec3| if n > 0.0 { scale(p, 1.0 / n) } else { k };
    let (u1, u2) = (unit(p1, n1, k1), unit(p2, n2, k2));
    let c = dot(k1, k2);
    let s2 = 1.0 - c * c;
    let (a, b) = (dot(k1, u1), dot(k2, u2));
    let alpha = (a - b * c) / s2;
    let beta = (b - a * c) / s2;
    let g2 = (1.0 - alpha * alpha - beta * beta - 2.0 * alpha * beta * c) / s2;
    let base = [
        alpha * k1[0] + beta * k2[0],
        alpha * k1[1] + beta * k2[1],
        alpha * k1[2] + beta * k2[2],
    ];
    let axis = cross(k1, k2);
    let mut exact = (n1 - n2).abs() <= EXACT_TOL * size;
    let gammas: [f64; 2] = if g2 > 0.0 {
        let g = g2.sqrt();
        [g, -g]
    } else {
        exact &= -g2 <= EXACT_TOL;
        [0.0, 0.0]
    };
    let count = if g2 > 0.0 { 2 } else { 1 };
    let mut theta = [(0.0, 0.0); 2];
    let mut free = (false, false);
    for (t, &g) in theta.iter_mut().zip(&gammas).take(count) {
        let v = [
            base[0] + g * axis[0],
            base[1] + g * axis[1],
            base[2] + g * axis[2],
        ];
        let s1 = sp1(k1, u1, v);
        let s2 = sp1(k2, u2, v);
        free = (s1.free, s2.free);
        *t = (s1.theta, s2.theta);
    }
    AnglePairs {
        theta,
        count,
        exact,
        free,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::add;

    /// splitmix64 uniforms in [−1, 1): reproducible random instances.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            2.0 * (((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64) - 1.0
        }
        fn vec(&mut self) -> Vec3 {
            [self.next(), self.next(), self.next()]
        }
        fn unit(&mut self) -> Vec3 {
            let v = self.vec();
            scale(v, 1.0 / norm(v))
        }
        fn angle(&mut self) -> f64 {
            std::f64::consts::PI * self.next()
        }
    }

    fn wrap(x: f64) -> f64 {
        let t = std::f64::consts::TAU;
        x - t * (x / t).round()
    }

    fn close(a: Vec3, b: Vec3, tol: f64) -> bool {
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
    fn sp1_recovers_the_angle() {
        let mut rng = Rng(2);
        for _ in 0..1000 {
            let (k, th, p1) = (rng.unit(), rng.angle(), rng.vec());
            let p2 = mat_vec(&rot(k, th), p1);
            let s = sp1(k, p1, p2);
            assert!(s.exact && !s.free);
            assert!(wrap(s.theta - th).abs() < 1e-11, "{} vs {th}", s.theta);
        }
    }

    #[test]
    fn sp1_flags_least_squares_and_free_angles() {
        let k = [0.0, 0.0, 1.0];
        let s = sp1(k, [1.0, 0.0, 0.0], [0.0, 2.0, 0.0]);
        assert!(!s.exact && (s.theta - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        let s = sp1(k, [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]);
        assert!(s.free && s.exact && s.theta == 0.0);
    }

    #[test]
    fn sp4_and_sp3_contain_the_angle() {
        let mut rng = Rng(3);
        for _ in 0..1000 {
            let (h, k, p, th) = (rng.vec(), rng.unit(), rng.vec(), rng.angle());
            let d = dot(h, mat_vec(&rot(k, th), p));
            let s = sp4(h, k, p, d);
            assert!(s.exact && !s.free);
            let best = s.theta[..s.count]
                .iter()
                .map(|t| wrap(t - th).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(best < 1e-8, "sp4 {:?} vs {th}", s.theta);
            for t in &s.theta[..s.count] {
                assert!((dot(h, mat_vec(&rot(k, *t), p)) - d).abs() < 1e-12);
            }
            let p2 = rng.vec();
            let d3 = norm(sub(mat_vec(&rot(k, th), p), p2));
            let s = sp3(k, p, p2, d3);
            assert!(s.exact && !s.free);
            for t in &s.theta[..s.count] {
                assert!((norm(sub(mat_vec(&rot(k, *t), p), p2)) - d3).abs() < 1e-10);
            }
            let best = s.theta[..s.count]
                .iter()
                .map(|t| wrap(t - th).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(best < 1e-6, "sp3 {:?} vs {th}", s.theta);
        }
    }

    #[test]
    fn sp3_out_of_reach_is_the_nearest_point() {
        // A unit circle about z seen from (3, 0, 0): distances 2 … 4; ask for 5.
        let s = sp3([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [3.0, 0.0, 0.0], 5.0);
        assert!(!s.exact && s.count == 1);
        assert!((wrap(s.theta[0]).abs() - std::f64::consts::PI).abs() < 1e-15);
        // Reachable at the boundary: a double root, exact.
        let s = sp3([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [3.0, 0.0, 0.0], 4.0);
        assert!(s.exact && s.count == 1);
    }

    #[test]
    fn sp2_contains_the_pair() {
        let mut rng = Rng(4);
        for _ in 0..1000 {
            let (k1, k2, p1) = (rng.unit(), rng.unit(), rng.vec());
            let (t1, t2) = (rng.angle(), rng.angle());
            // p2 such that R(k1, t1) p1 = R(k2, t2) p2.
            let v = mat_vec(&rot(k1, t1), p1);
            let p2 = mat_t_vec(&rot(k2, t2), v);
            let s = sp2(k1, p1, k2, p2);
            assert!(s.exact && s.count >= 1);
            for &(a, b) in &s.theta[..s.count] {
                let l = mat_vec(&rot(k1, a), p1);
                let r = mat_vec(&rot(k2, b), p2);
                assert!(close(l, r, 1e-9), "{l:?} {r:?}");
            }
            let best = s.theta[..s.count]
                .iter()
                .map(|&(a, b)| wrap(a - t1).abs().max(wrap(b - t2).abs()))
                .fold(f64::INFINITY, f64::min);
            assert!(best < 1e-6, "{:?} vs {t1} {t2}", s.theta);
        }
    }

    #[test]
    fn sp2_flags_lengths_that_differ() {
        let s = sp2(
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 2.0, 0.0],
        );
        assert!(!s.exact);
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
