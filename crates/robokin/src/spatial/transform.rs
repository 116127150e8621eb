//! Rigid transforms: a rotation and a translation, on `f64` or on lanes.

use super::*;
use crate::errors::TransformError;
use crate::lanes::{splat, Real};

/// A rigid-body transform: rotation `r` (row-major) then translation `p`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform<R = f64> {
    pub r: [[R; 3]; 3],
    pub p: Vec3<R>,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

/// How far from orthonormal a user-given rotation (a base, a tool, a joint origin, a target
/// pose) may be, entry by entry of `RᵀR − I`: round-off, not a typed-in approximation.
pub const RIGID_TOL: f64 = 1e-9;

impl Transform {
    pub const IDENTITY: Transform = Transform {
        r: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        p: [0.0, 0.0, 0.0],
    };

    /// Rotation about x by `angle`.
    pub fn rot_x(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Transform {
            r: [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
            p: [0.0; 3],
        }
    }

    /// Rotation about z by `angle`.
    ///
    /// # Examples
    ///
    /// ```
    /// use robokin::Transform;
    ///
    /// // A quarter turn about z takes x to y; composed with a translation along x, the origin
    /// // of the child frame lands at (0, 1, 0).
    /// let t = Transform::rot_z(std::f64::consts::FRAC_PI_2).compose(&Transform::translation([1.0, 0.0, 0.0]));
    /// assert!(t.p[0].abs() < 1e-12 && (t.p[1] - 1.0).abs() < 1e-12);
    /// assert!((t.r[1][0] - 1.0).abs() < 1e-12);
    /// let back = t.compose(&t.inverse());
    /// assert!(back.p.iter().all(|x| x.abs() < 1e-12));
    /// ```
    pub fn rot_z(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Transform {
            r: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
            p: [0.0; 3],
        }
    }

    /// Pure translation.
    pub fn translation(p: Vec3) -> Self {
        Transform {
            r: Self::IDENTITY.r,
            p,
        }
    }

    /// Reads a row-major homogeneous 4×4 matrix. The bottom row is not checked here;
    /// [`Transform::check_rigid`] validates a user-given matrix.
    pub fn from_rows(m: &[f64; 16]) -> Self {
        Transform {
            r: [[m[0], m[1], m[2]], [m[4], m[5], m[6]], [m[8], m[9], m[10]]],
            p: [m[3], m[7], m[11]],
        }
    }

    /// The inverse transform.
    pub fn inverse(&self) -> Transform {
        let r = &self.r;
        let rt = [
            [r[0][0], r[1][0], r[2][0]],
            [r[0][1], r[1][1], r[2][1]],
            [r[0][2], r[1][2], r[2][2]],
        ];
        let t = Transform { r: rt, p: [0.0; 3] };
        let p = t.rotate(self.p);
        Transform {
            r: rt,
            p: scale(p, -1.0),
        }
    }

    /// A rotation that takes the z axis onto the unit vector `axis` (the shortest arc;
    /// a half turn about x when `axis` is −z).
    pub fn align_z_to(axis: Vec3) -> Transform {
        let z = [0.0, 0.0, 1.0];
        let c = dot(z, axis);
        let k = cross(z, axis);
        let s = norm(k);
        if s < 1e-12 {
            return if c > 0.0 {
                Transform::IDENTITY
            } else {
                Transform::rot_x(std::f64::consts::PI)
            };
        }
        let k = scale(k, 1.0 / s);
        // Rodrigues: R = I + sin θ K + (1 − cos θ) K².
        let kk = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
        let mut r = Transform::IDENTITY.r;
        for i in 0..3 {
            for j in 0..3 {
                let k2: f64 = (0..3).map(|m| kk[i][m] * kk[m][j]).sum();
                r[i][j] += s * kk[i][j] + (1.0 - c) * k2;
            }
        }
        Transform { r, p: [0.0; 3] }
    }

    /// Checks that every entry is finite and `r` is a rotation (orthonormal, det +1) to `tol`:
    /// every entry of `RᵀR − I` within `tol` (see [`Transform::orthonormality`]).
    pub fn check_rigid(&self, tol: f64) -> Result<(), TransformError> {
        self.check_finite()?;
        let (deviation, det) = self.orthonormality();
        if deviation > tol {
            return Err(TransformError::NotOrthonormal {
                deviation,
                tol,
                det,
            });
        }
        if det < 0.0 {
            return Err(TransformError::Reflection { det });
        }
        Ok(())
    }

    /// `Err(NotFinite)` if an entry is NaN or infinite.
    pub fn check_finite(&self) -> Result<(), TransformError> {
        let entries = self.r.iter().flatten().chain(self.p.iter());
        match entries.copied().all(f64::is_finite) {
            true => Ok(()),
            false => Err(TransformError::NotFinite),
        }
    }

    /// `(max |RᵀR − I|, det R)`: how far the rotation part is from a rotation.
    pub fn orthonormality(&self) -> (f64, f64) {
        let r = &self.r;
        let mut deviation = 0.0f64;
        for i in 0..3 {
            for j in 0..3 {
                let d: f64 = (0..3).map(|k| r[k][i] * r[k][j]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                deviation = deviation.max((d - want).abs());
            }
        }
        let det = dot(
            [r[0][0], r[1][0], r[2][0]],
            cross([r[0][1], r[1][1], r[2][1]], [r[0][2], r[1][2], r[2][2]]),
        );
        (deviation, det)
    }
}

/// The operations the kernels apply to frames, also lane by lane.
impl<R: Real> Transform<R> {
    /// `t` in every lane.
    #[inline(always)]
    pub fn splat(t: &Transform) -> Transform<R> {
        Transform {
            r: [splat(t.r[0]), splat(t.r[1]), splat(t.r[2])],
            p: splat(t.p),
        }
    }

    /// Writes the row-major homogeneous 4×4 matrix into `out[..16]`.
    #[inline(always)]
    pub fn write_rows(&self, out: &mut [R]) {
        let r = &self.r;
        let (zero, one) = (R::zero(), R::splat(1.0));
        out[..16].copy_from_slice(&[
            r[0][0], r[0][1], r[0][2], self.p[0], //
            r[1][0], r[1][1], r[1][2], self.p[1], //
            r[2][0], r[2][1], r[2][2], self.p[2], //
            zero, zero, zero, one,
        ]);
    }

    /// `self · other`.
    #[inline(always)]
    pub fn compose(&self, o: &Transform<R>) -> Transform<R> {
        let (a, b) = (&self.r, &o.r);
        let mut t = *o;
        for (i, (row, p)) in t.r.iter_mut().zip(&mut t.p).enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
            }
            *p = a[i][0] * o.p[0] + a[i][1] * o.p[1] + a[i][2] * o.p[2] + self.p[i];
        }
        t
    }

    /// `self · Rz(angle)`, cheaper than a full product: only the first two columns change.
    #[inline(always)]
    pub fn then_rot_z(&self, angle: R) -> Transform<R> {
        let (s, c) = Real::sin_cos(angle);
        self.then_turn_z(CosSin { c, s })
    }

    /// `self · Rz(θ)` with `turn` the turn by θ ([`Transform::then_rot_z`] after its
    /// `sin_cos`).
    #[inline(always)]
    pub fn then_turn_z(&self, turn: CosSin<R>) -> Transform<R> {
        let mut r = self.r;
        for row in r.iter_mut() {
            (row[0], row[1]) = turn.turn_inv(row[0], row[1]);
        }
        Transform { r, p: self.p }
    }

    /// `self · Tx(a) Rx(α) Tz(d)` with `alpha` the turn by α: the DH step, without a full
    /// product (columns 1 and 2 turn about column 0, the origin moves along columns 0 and 2);
    /// for α ∈ {0, ±π/2, π} ([`super::QuarterTurn`] etc.) the columns are only permuted, with
    /// a sign.
    #[inline(always)]
    pub fn then_dh(&self, a: f64, alpha: impl Turn<R>, d: f64) -> Transform<R> {
        let mut r = self.r;
        let mut p = self.p;
        for (row, pk) in r.iter_mut().zip(p.iter_mut()) {
            let x = row[0];
            (row[1], row[2]) = alpha.turn_inv(row[1], row[2]);
            *pk += x * a + row[2] * d;
        }
        Transform { r, p }
    }

    /// `self · Tz(d)`: the origin moves along the frame's own z axis.
    #[inline(always)]
    pub fn then_trans_z(&self, d: R) -> Transform<R> {
        let z = self.z_axis();
        Transform {
            r: self.r,
            p: add(self.p, scale(z, d)),
        }
    }

    /// `r v`.
    #[inline(always)]
    pub fn rotate(&self, v: Vec3<R>) -> Vec3<R> {
        let r = &self.r;
        [
            r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
            r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
            r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2],
        ]
    }

    /// `rᵀ v`: a base-frame vector in this frame's coordinates.
    #[inline(always)]
    pub fn rotate_inv(&self, v: Vec3<R>) -> Vec3<R> {
        let r = &self.r;
        [
            r[0][0] * v[0] + r[1][0] * v[1] + r[2][0] * v[2],
            r[0][1] * v[0] + r[1][1] * v[1] + r[2][1] * v[2],
            r[0][2] * v[0] + r[1][2] * v[1] + r[2][2] * v[2],
        ]
    }

    /// The frame's z axis in parent coordinates (third column of `r`).
    #[inline(always)]
    pub fn z_axis(&self) -> Vec3<R> {
        [self.r[0][2], self.r[1][2], self.r[2][2]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Transform, b: &Transform) -> bool {
        let mut x = [0.0; 16];
        let mut y = [0.0; 16];
        a.write_rows(&mut x);
        b.write_rows(&mut y);
        x.iter().zip(y.iter()).all(|(u, v)| (u - v).abs() < 1e-14)
    }

    #[test]
    fn fast_products_match_full_products() {
        let t = Transform::rot_x(0.3).compose(&Transform::translation([1.0, 2.0, 3.0]));
        assert!(close(
            &t.then_rot_z(0.7),
            &t.compose(&Transform::rot_z(0.7))
        ));
        assert!(close(
            &t.then_trans_z(0.4),
            &t.compose(&Transform::translation([0.0, 0.0, 0.4]))
        ));
    }

    #[test]
    fn dh_step_matches_full_products() {
        let t = Transform::rot_z(0.4).compose(&Transform::translation([1.0, -2.0, 0.5]));
        let (a, alpha, d) = (0.3, -1.1, 0.7);
        let full = t
            .compose(&Transform::translation([a, 0.0, 0.0]))
            .compose(&Transform::rot_x(alpha))
            .compose(&Transform::translation([0.0, 0.0, d]));
        let turn = CosSin {
            c: alpha.cos(),
            s: alpha.sin(),
        };
        assert!(close(&t.then_dh(a, turn, d), &full));
        // The exact turns against the full product at α ∈ {0, ±π/2, π}.
        for (alpha, fixed) in [
            (0.0, FixedTurn::Zero),
            (std::f64::consts::FRAC_PI_2, FixedTurn::Quarter),
            (-std::f64::consts::FRAC_PI_2, FixedTurn::QuarterBack),
            (std::f64::consts::PI, FixedTurn::Half),
        ] {
            let full = t
                .compose(&Transform::translation([a, 0.0, 0.0]))
                .compose(&Transform::rot_x(alpha))
                .compose(&Transform::translation([0.0, 0.0, d]));
            let fast: Transform = with_turn!(fixed, |turn| t.then_dh(a, turn, d));
            assert!(close(&fast, &full), "{fixed:?}");
        }
    }

    #[test]
    fn inverse_undoes() {
        let t = Transform::rot_z(1.1)
            .compose(&Transform::translation([0.5, -2.0, 0.25]))
            .compose(&Transform::rot_x(-0.4));
        assert!(close(&t.compose(&t.inverse()), &Transform::IDENTITY));
    }

    #[test]
    fn align_z() {
        for axis in [
            [1.0, 0.0, 0.0],
            [0.0, 0.0, -1.0],
            [0.0, 0.0, 1.0],
            [0.6, 0.0, 0.8],
        ] {
            let r = Transform::align_z_to(axis);
            let z = r.z_axis();
            assert!(norm(sub(z, axis)) < 1e-14, "{axis:?} -> {z:?}");
            assert!(r.check_rigid(1e-12).is_ok());
        }
    }

    #[test]
    fn rigid_check_rejects_bad_matrices() {
        let mut t = Transform::IDENTITY;
        t.r[0][0] = 2.0;
        assert!(t.check_rigid(1e-9).is_err());
        let e = t.check_rigid(1e-9).unwrap_err();
        assert_eq!(
            e,
            TransformError::NotOrthonormal {
                deviation: 3.0,
                tol: 1e-9,
                det: 2.0
            }
        );
        assert!(e.to_string().contains("3.0e0"), "{e}");
        let mut t = Transform::IDENTITY;
        t.r[2][2] = -1.0;
        assert_eq!(
            t.check_rigid(1e-9),
            Err(TransformError::Reflection { det: -1.0 })
        );
        let mut t = Transform::IDENTITY;
        t.p[1] = f64::NAN;
        assert!(t.check_rigid(1e-9).is_err());
    }
}
