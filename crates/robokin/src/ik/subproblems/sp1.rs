use super::*;

/// SP1: `θ` with `R(k, θ) p1 = p2`; least squares (the angle between the projections of `p1`
/// and `p2` on the plane normal to `k`) when the two differ in length or height along `k`.
#[inline]
pub fn sp1(k: Vec3, p1: Vec3, p2: Vec3) -> Angle {
    sp1_terms(k, p1, p2).0
}

/// [`sp1`] with `(sin θ, cos θ)`, from the terms at hand: with `a`, `b` the projections of
/// `p1`, `p2` on the plane normal to `k`, `θ = atan2(k · (a × b), a · b)` and the two
/// arguments are `‖a‖ ‖b‖ (sin θ, cos θ)`, so one division gives both (the free angle: (0, 1)).
/// Always inlined: out of line, its result goes through memory.
#[inline(always)]
pub fn sp1_sin_cos(k: Vec3, p1: Vec3, p2: Vec3) -> (Angle, (f64, f64)) {
    let (angle, (y, x), r) = sp1_terms(k, p1, p2);
    let sc = if angle.free || r == 0.0 {
        (angle.theta.sin(), angle.theta.cos())
    } else {
        let inv = 1.0 / r;
        (y * inv, x * inv)
    };
    (angle, sc)
}

/// The SP1 of [`sp1`], the arguments of its `atan2` and `‖a‖ ‖b‖` (unused ones compile away).
#[inline(always)]
fn sp1_terms(k: Vec3, p1: Vec3, p2: Vec3) -> (Angle, (f64, f64), f64) {
    let (k1, k2) = (dot(k, p1), dot(k, p2));
    let a = sub(p1, scale(k, k1));
    let b = sub(p2, scale(k, k2));
    let (y, x) = (dot(k, cross(a, b)), dot(a, b));
    let (aa, bb) = (dot(a, a), dot(b, b));
    // ‖p‖² = ‖a‖² + (k·p)²: one square root for the larger length.
    let size = (aa + k1 * k1).max(bb + k2 * k2).sqrt();
    let (na, nb) = (aa.sqrt(), bb.sqrt());
    let residual = (na - nb).abs().max((k1 - k2).abs());
    let free = na <= FREE_TOL * size;
    let angle = Angle {
        theta: if free { 0.0 } else { atan2(y, x) },
        exact: residual <= EXACT_TOL * size,
        free,
        conditioned: residual <= CONDITIONED_TOL * size && na.min(nb) >= CONDITION_MIN * size,
    };
    (angle, (y, x), na * nb)
}

#[cfg(test)]
mod tests {
    use super::super::tests::*;
    use super::*;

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
    fn sp1_sine_and_cosine_are_those_of_the_angle() {
        let mut rng = Rng(21);
        for i in 0..1000 {
            let (k, th, p1) = (rng.unit(), rng.angle(), rng.vec());
            // Every other instance out of reach: a longer p2 (the least-squares angle).
            let p2 = scale(mat_vec(&rot(k, th), p1), if i % 2 == 0 { 1.0 } else { 1.7 });
            let (a, (s, c)) = sp1_sin_cos(k, p1, p2);
            assert_eq!(a, sp1(k, p1, p2));
            assert!((s - a.theta.sin()).abs() < 1e-14 && (c - a.theta.cos()).abs() < 1e-14);
        }
        let (a, sc) = sp1_sin_cos([0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]);
        assert!(a.free && sc == (0.0, 1.0));
    }

    #[test]
    fn sp1_flags_least_squares_and_free_angles() {
        let k = [0.0, 0.0, 1.0];
        let s = sp1(k, [1.0, 0.0, 0.0], [0.0, 2.0, 0.0]);
        assert!(!s.exact && (s.theta - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        let s = sp1(k, [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]);
        assert!(s.free && s.exact && s.theta == 0.0);
    }
}
