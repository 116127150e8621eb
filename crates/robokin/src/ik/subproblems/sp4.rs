use super::*;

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
        Sp4::from_terms(trig_terms(h, k, p), norm(h) * norm(p))
    }

    /// The SP4 of `C + A cos θ + B sin θ = d` from `[C, A, B]` (see [`trig_terms`]; a caller
    /// with fixed `k`, `p` has them as three dot products of `h`) and `size = ‖h‖ ‖p‖`.
    #[inline]
    pub fn from_terms([c, a, b]: [f64; 3], size: f64) -> Sp4 {
        // Not hypot: the lengths of an arm are nowhere near overflow, and sqrt is much cheaper.
        let r = (a * a + b * b).sqrt();
        Sp4 {
            c,
            r,
            phi: atan2(b, a),
            sc_phi: if r > 0.0 { (b / r, a / r) } else { (0.0, 1.0) },
            size,
        }
    }

    #[inline]
    pub fn solve(&self, d: f64) -> Angles {
        self.solve_sin_cos(d).0
    }

    /// [`Sp4::solve`] with the sine and cosine of each angle, from the terms at hand (cheaper
    /// than `sin_cos` of the angle). Always inlined: out of line, its result goes through
    /// memory.
    #[inline(always)]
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
        // sin δ = √(1 − x²), with (1 − x)(1 + x) keeping its digits near ±1; δ = acos x as
        // the angle of (x, sin δ), which keeps them too (both are exact to a few ulps) and
        // costs an inlined atan2 instead of the library's acos.
        let sd = ((1.0 - x) * (1.0 + x)).sqrt();
        let delta = atan2(sd, x);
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

impl Sp4 {
    /// [`Sp4::solve`] for `d = hᵀ t`, `h`, `p` and `t` unit vectors (the Sp4 set up from the
    /// same `h`, `k`, `p`), keeping the roots' digits near the double root.
    ///
    /// There `d` is within rounding of an extreme `C ± r` of `hᵀ R(k, θ) p` and
    /// `sin δ = √((1 − x)(1 + x))` has only half the digits of `x = (d − C) / r`: a root
    /// `θ = φ ± 10⁻⁸` comes out as anything within about `±10⁻⁸` of `φ`, or as the single
    /// root `φ` (a wrist one step from alignment loses its two solutions). The distances of
    /// `d` from the extremes are computed from angles instead: with `β = ∠(h, t)` and
    /// `β₊ = ∠(h, R(k, φ) p)`, `β₋ = ∠(h, R(k, φ + π) p)` (each as `atan2(‖a × b‖, a · b)`,
    /// accurate to rounding in absolute terms),
    /// `d_max − d = cos β₊ − cos β = 2 sin((β + β₊)/2) sin((β − β₊)/2)` and
    /// `d − d_min = 2 sin((β + β₋)/2) sin((β₋ − β)/2)`, so that
    /// `1 ∓ x` and `sin δ = √((d_max − d)(d − d_min)) / r` keep their relative digits.
    /// Only called where [`Sp4::solve`] was not well conditioned: the angles cost three
    /// `atan2`.
    #[inline]
    pub fn solve_toward(&self, h: Vec3, k: Vec3, p: Vec3, t: Vec3) -> Angles {
        self.solve_toward_sin_cos(h, k, p, t).0
    }

    /// [`Sp4::solve_toward`] with the sine and cosine of each angle (as
    /// [`Sp4::solve_sin_cos`]; near the double root those of the angles found there).
    #[inline(always)]
    pub fn solve_toward_sin_cos(
        &self,
        h: Vec3,
        k: Vec3,
        p: Vec3,
        t: Vec3,
    ) -> (Angles, [(f64, f64); 2]) {
        let plain = self.solve_sin_cos(dot(h, t));
        if plain.0.conditioned || plain.0.free {
            return plain;
        }
        self.near_double(&[h, k, p, t], plain)
    }

    /// The roots of [`Sp4::solve_toward`] near the double root (`plain`: those of
    /// [`Sp4::solve`]), kept out of line: the common well-conditioned call stays small.
    #[cold]
    #[inline(never)]
    fn near_double(
        &self,
        &[h, k, p, t]: &[Vec3; 4],
        plain: (Angles, [(f64, f64); 2]),
    ) -> (Angles, [(f64, f64); 2]) {
        let angle = |a: Vec3, b: Vec3| atan2(norm(cross(a, b)), dot(a, b));
        let (sp, cp) = self.sc_phi;
        let beta = angle(h, t);
        let beta_hi = angle(h, rotate_sin_cos(k, (sp, cp), p));
        let beta_lo = angle(h, rotate_sin_cos(k, (-sp, -cp), p));
        let up = 2.0 * (0.5 * (beta + beta_hi)).sin() * (0.5 * (beta - beta_hi)).sin();
        let down = 2.0 * (0.5 * (beta + beta_lo)).sin() * (0.5 * (beta_lo - beta)).sin();
        if up < 0.0 || down < 0.0 {
            // Beyond an extreme: the nearest single root, as `solve` has it.
            return plain;
        }
        let r = self.r;
        let x = if up <= down {
            1.0 - up / r
        } else {
            down / r - 1.0
        };
        let delta = atan2((up * down).sqrt() / r, x);
        let theta = [self.phi + delta, self.phi - delta];
        let angles = Angles {
            theta,
            count: 2,
            exact: true,
            free: false,
            conditioned: false,
        };
        (angles, theta.map(sin_cos))
    }
}

/// [`sp4`] for `d = hᵀ t` with unit `h`, `p`, `t`: see [`Sp4::solve_toward`].
#[inline]
pub fn sp4_toward(h: Vec3, k: Vec3, p: Vec3, t: Vec3) -> Angles {
    Sp4::new(h, k, p).solve_toward(h, k, p, t)
}

#[cfg(test)]
mod tests {
    use super::super::tests::*;
    use super::*;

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
}
