use super::*;

pub(super) fn parallel(a: Vec3, b: Vec3) -> bool {
    norm(cross(a, b)) <= PARALLEL_TOL
}

/// The point where two lines `(p, h)` meet, if they do (to `tol`).
pub(crate) fn intersection(pa: Vec3, ha: Vec3, pb: Vec3, hb: Vec3, tol: f64) -> Option<Vec3> {
    let nn = cross(ha, hb);
    let s = norm(nn);
    if s <= PARALLEL_TOL {
        // Coincident lines have no single meeting point either.
        return None;
    }
    if dot(sub(pb, pa), nn).abs() / s > tol {
        return None;
    }
    Some(closest_point(pa, ha, pb, hb))
}

/// The point of line a nearest to line b (the lines not parallel).
pub(super) fn closest_point(pa: Vec3, ha: Vec3, pb: Vec3, hb: Vec3) -> Vec3 {
    let nn = cross(ha, hb);
    let w = sub(pb, pa);
    // pa + t ha closest to line b: t = ((w × hb) · nn) / |nn|².
    let t = dot(cross(w, hb), nn) / dot(nn, nn);
    add(pa, scale(ha, t))
}

pub(crate) fn distance_to_line(x: Vec3, p: Vec3, h: Vec3) -> f64 {
    norm(cross(sub(x, p), h))
}

pub(crate) fn unit_normal(h: Vec3) -> Vec3 {
    // The axis least aligned with h, crossed with it.
    let a = h.map(f64::abs);
    let e = if a[0] <= a[1] && a[0] <= a[2] {
        [1.0, 0.0, 0.0]
    } else if a[1] <= a[2] {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let v = cross(h, e);
    scale(v, 1.0 / norm(v))
}

pub(crate) fn apply(t: &Transform, x: Vec3) -> Vec3 {
    add(t.rotate(x), t.p)
}

/// `x − 2π k` with `k` the nearest whole number of turns. Rounded by adding and removing
/// 1.5 · 2^52 (as in `sin_cos`): `f64::round` is a library call without SSE4.1.
#[inline]
pub(super) fn minus_turns(x: f64) -> f64 {
    const SHIFTER: f64 = 6_755_399_441_055_744.0;
    if x.abs() >= 1e9 {
        return x.rem_euclid(TAU);
    }
    x - TAU * ((x * (1.0 / TAU) + SHIFTER) - SHIFTER)
}

/// Angle to (−π, π] (also the numeric solver's answers and null-space steps).
#[inline]
pub(crate) fn wrap(x: f64) -> f64 {
    // Most angles come from atan2 already in range: then the rounding would return them as
    // they are, so it is skipped.
    if x > -PI && x <= PI {
        return x;
    }
    // A sum or difference of two such angles is at most a turn off: one shift, as
    // `minus_turns` would make it.
    let r = if x > PI && x <= 3.0 * PI {
        x - TAU
    } else if x <= -PI && x > -3.0 * PI {
        x + TAU
    } else {
        minus_turns(x)
    };
    if r <= -PI {
        r + TAU
    } else if r > PI {
        r - TAU
    } else {
        r
    }
}

/// The rotation vector (axis × angle) of a rotation matrix.
pub(super) fn rotation_vector(e: &Mat3) -> Vec3 {
    let vee = [
        0.5 * (e[2][1] - e[1][2]),
        0.5 * (e[0][2] - e[2][0]),
        0.5 * (e[1][0] - e[0][1]),
    ];
    let s = norm(vee);
    let c = 0.5 * (e[0][0] + e[1][1] + e[2][2] - 1.0);
    let angle = atan2(s, c);
    if c > 0.0 || s > 1e-6 {
        return if s == 0.0 {
            [0.0; 3]
        } else {
            scale(vee, angle / s)
        };
    }
    // Near a half turn: (E + Eᵀ)/2 − cos θ I = (1 − cos θ) a aᵀ; its largest column gives a.
    let j = (0..3)
        .max_by(|&i, &k| e[i][i].total_cmp(&e[k][k]))
        .unwrap_or(0);
    let col: Vec3 =
        std::array::from_fn(|i| 0.5 * (e[i][j] + e[j][i]) - if i == j { c } else { 0.0 });
    scale(col, angle / norm(col))
}

/// The sine and cosine of the angle `j` that [`Analytic::pick`] took from `a`: the subproblem's
/// `sc`, or that of the representative `q` of a free angle.
#[inline]
pub(super) fn sin_cos_of(a: &Angles, sc: &[(f64, f64); 2], j: usize, q: f64) -> (f64, f64) {
    if a.free {
        free_sin_cos(q)
    } else {
        sc[j]
    }
}

/// `sin_cos` of a free angle's representative, out of line: inlined, the optimiser computes
/// it (and the library's `sincos`, its fallback) on every call, free or not.
#[cold]
#[inline(never)]
fn free_sin_cos(q: f64) -> (f64, f64) {
    sin_cos(q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_lands_in_the_half_open_interval() {
        for k in -40..=40 {
            for base in [-PI, -3.0, -1e-17, 0.0, 0.5, 3.0, PI] {
                let x = base + f64::from(k) * TAU;
                let w = wrap(x);
                assert!(w > -PI && w <= PI, "{x} -> {w}");
                assert!(minus_turns(w - x).abs() < 1e-12, "{x} -> {w}");
            }
        }
        assert_eq!(wrap(-PI), PI);
        assert!(minus_turns(wrap(1e12) - 1e12f64.rem_euclid(TAU)).abs() < 1e-3);
    }

    #[test]
    fn rotation_vector_inverts_rodrigues_up_to_a_half_turn() {
        let axis = [2.0f64, -1.0, 0.5];
        let axis = scale(axis, 1.0 / norm(axis));
        for angle in [0.0, 1e-9, 0.3, 2.0, PI - 1e-7, PI - 1e-12, PI] {
            let w = rotation_vector(&rot(axis, angle));
            // At a half turn the sign of the axis is arbitrary.
            let d = norm(sub(w, scale(axis, angle))).min(norm(add(w, scale(axis, angle))));
            assert!(d < 1e-9, "angle {angle}: {w:?}");
        }
    }
}
