//! The logarithm of a rotation matrix: [`rotation_log`], and [`rotation_log_series`], the
//! same map near the identity without its `atan2` (for a search whose last iterations are
//! there).

use super::*;

/// `vee(R − Rᵀ) / 2 = sin θ · k`, the skew part of the rotation `r` (axis `k`, angle `θ`).
#[inline(always)]
fn skew_part(r: &[[f64; 3]; 3]) -> Vec3 {
    [
        0.5 * (r[2][1] - r[1][2]),
        0.5 * (r[0][2] - r[2][0]),
        0.5 * (r[1][0] - r[0][1]),
    ]
}

/// The rotation vector `θ k` (axis `k`, angle `θ ∈ [0, π]`) of the rotation matrix `r`: the
/// logarithm map of SO(3). The angle comes from `atan2(‖vee(R − Rᵀ)‖ / 2, (tr R − 1) / 2)`,
/// accurate at every angle; the axis from the skew part below π/2 and, nearer a half turn
/// where the skew part vanishes, from the symmetric part `(R + Rᵀ)/2 = cos θ I + (1 − cos θ) k kᵀ`.
pub fn rotation_log(r: &[[f64; 3]; 3]) -> Vec3 {
    let w = skew_part(r);
    let s = norm(w);
    let c = 0.5 * (r[0][0] + r[1][1] + r[2][2] - 1.0);
    let theta = s.atan2(c);
    if c >= 0.0 {
        // θ ≤ π/2: θ / sin θ is well conditioned (→ 1 as θ → 0).
        return if s == 0.0 { w } else { scale(w, theta / s) };
    }
    // The column of k kᵀ with the largest diagonal entry gives the axis up to sign.
    let one_c = 1.0 - c;
    let i = (0..3)
        .max_by(|&a, &b| r[a][a].total_cmp(&r[b][b]))
        .unwrap_or(0);
    let ki = ((r[i][i] - c) / one_c).max(0.0).sqrt();
    let mut k = [0.0; 3];
    for (j, kj) in k.iter_mut().enumerate() {
        let sym = 0.5 * (r[j][i] + r[i][j]) - if i == j { c } else { 0.0 };
        *kj = sym / (one_c * ki);
    }
    // The skew part is sin θ · k: it fixes the sign (when it is not lost in rounding).
    if dot(k, w) < 0.0 {
        k = scale(k, -1.0);
    }
    scale(k, theta / norm(k))
}

/// Below this `sin² θ = ‖vee(R − Rᵀ)‖² / 4` (θ < 0.1 rad), [`rotation_log_series`] takes the
/// angle from the series of `asin` instead of `atan2`.
const SERIES_SIN2: f64 = 1e-2;

/// The coefficients `c_k = (2k)! / (4ᵏ (k!)² (2k + 1))` of `asin(s) / s = Σ c_k s²ᵏ`,
/// k = 0 to 7.
const ASIN_SERIES: [f64; 8] = [
    1.0,
    1.0 / 6.0,
    3.0 / 40.0,
    5.0 / 112.0,
    35.0 / 1152.0,
    63.0 / 2816.0,
    231.0 / 13312.0,
    143.0 / 10240.0,
];

/// [`rotation_log`] of `r`, near the identity (θ < 0.1 rad) without its `atan2`: there
/// `θ / sin θ = asin(s) / s` by its series ([`ASIN_SERIES`]; `s = sin θ`, the norm of the
/// skew part `vee(R − Rᵀ)/2 = s k`), whose first omitted term, `c_8 s¹⁶ < 1.2·10⁻¹⁸` for
/// `s² < 10⁻²`, is under the rounding of the result; elsewhere [`rotation_log`] itself. The
/// two agree to a few units in the last place: the error of a numeric IK search, whose last
/// iterations are near the identity, takes this one.
///
/// # Examples
///
/// ```
/// use robokin::spatial::{rotation_log_series, Transform};
///
/// let w = rotation_log_series(&Transform::rot_x(0.01).r);
/// assert!((w[0] - 0.01).abs() < 1e-17 && w[1] == 0.0 && w[2] == 0.0);
/// ```
#[inline]
pub fn rotation_log_series(r: &[[f64; 3]; 3]) -> Vec3 {
    let w = skew_part(r);
    let s2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    // cos θ > 0: the small angle, not a near half turn (whose skew part is small too).
    if s2 < SERIES_SIN2 && r[0][0] + r[1][1] + r[2][2] > 1.0 {
        let k = ASIN_SERIES.iter().rev().fold(0.0, |k, &c| c + s2 * k);
        return scale(w, k);
    }
    rotation_log(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rodrigues' formula, the exponential map, as an independent inverse of `rotation_log`.
    fn exp_so3(v: Vec3) -> [[f64; 3]; 3] {
        let theta = norm(v);
        let mut r = Transform::IDENTITY.r;
        if theta == 0.0 {
            return r;
        }
        let k = scale(v, 1.0 / theta);
        let kk = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
        for i in 0..3 {
            for j in 0..3 {
                let k2: f64 = (0..3).map(|m| kk[i][m] * kk[m][j]).sum();
                r[i][j] += theta.sin() * kk[i][j] + (1.0 - theta.cos()) * k2;
            }
        }
        r
    }

    #[test]
    fn rotation_log_inverts_rodrigues_at_every_angle() {
        let axes = [
            [1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.3, -0.5, 0.81],
            [-0.6, 0.1, -0.2],
        ];
        let angles = [
            0.0,
            1e-9,
            1e-4,
            0.7,
            1.5,
            2.5,
            3.1,
            std::f64::consts::PI - 3e-6,
            std::f64::consts::PI - 1e-9,
        ];
        for axis in axes {
            let k = scale(axis, 1.0 / norm(axis));
            for theta in angles {
                let v = scale(k, theta);
                let back = rotation_log(&exp_so3(v));
                assert!(
                    norm(sub(back, v)) <= 1e-13,
                    "axis {axis:?} θ {theta}: {back:?} vs {v:?}"
                );
            }
        }
        let half = rotation_log(&Transform::rot_x(std::f64::consts::PI).r);
        assert!((norm(half) - std::f64::consts::PI).abs() < 1e-15 && half[1] == 0.0);
    }

    /// Below and above the series' threshold (θ = 0.1), and beside a half turn, where the
    /// skew part is small too: the angle and axis of Rodrigues' rotation, and the bits of
    /// `rotation_log` up to a few units in the last place.
    #[test]
    fn the_series_is_the_log_near_the_identity_and_elsewhere() {
        let k = scale([0.3, -0.5, 0.81], 1.0 / norm([0.3, -0.5, 0.81]));
        for theta in [
            0.0,
            1e-12,
            1e-7,
            1e-4,
            3e-3,
            0.03,
            0.0999,
            0.1,
            0.1001,
            0.3,
            2.0,
            3.1,
            std::f64::consts::PI - 1e-4,
        ] {
            let m = exp_so3(scale(k, theta));
            let (ours, log) = (rotation_log_series(&m), rotation_log(&m));
            for i in 0..3 {
                let ulps = 4.0 * f64::EPSILON * theta;
                assert!(
                    (ours[i] - log[i]).abs() <= ulps,
                    "θ {theta}: {ours:?} {log:?}"
                );
                assert!(
                    (ours[i] - theta * k[i]).abs() <= 1e-14 * theta.max(1e-300) + 1e-300,
                    "θ {theta}: {ours:?}"
                );
            }
        }
    }
}
