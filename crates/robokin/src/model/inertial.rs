//! Inertial data of the links and drives of the joints, validated.
//!
//! A link carries its mass, the centre of mass in its own (the user's) frame and the inertia
//! tensor about the centre of mass in that frame; a joint's drive carries the rotor inertia
//! `Jm` with the gear ratio `G` (reflected inertia `G² Jm`, added to the mass matrix's diagonal),
//! viscous friction `B` and Coulomb friction `Tc⁺`, `Tc⁻` (the torque for `q̇ > 0` and for
//! `q̇ < 0`, as the Robotics Toolbox takes them): `τ_f = B q̇ + Tc⁺` for `q̇ > 0`, `B q̇ + Tc⁻`
//! for `q̇ < 0` and 0 at rest, on the joint side. Symmetric friction is `Tc⁻ = −Tc⁺`.

use crate::errors::InertiaError;
use crate::spatial::Vec3;

/// A row-major 3 × 3 matrix.
pub type Mat3 = [[f64; 3]; 3];

/// The inertial data of one link as given, each part optional (a kinematic model has none).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LinkInertia {
    pub mass: Option<f64>,
    pub com: Option<Vec3>,
    /// About the centre of mass; `None` is a point mass.
    pub inertia: Option<Mat3>,
    pub drive: Drive,
}

/// The drive of a joint: rotor inertia `motor_inertia` behind a gear of ratio `gear_ratio`
/// (joint side `gear_ratio² · motor_inertia`), and joint-side viscous and Coulomb friction:
/// `coulomb` (`Tc⁺ >= 0`) for `q̇ > 0`, `coulomb_minus` (`Tc⁻ <= 0`) for `q̇ < 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drive {
    pub motor_inertia: f64,
    pub gear_ratio: f64,
    pub viscous: f64,
    pub coulomb: f64,
    pub coulomb_minus: f64,
}

impl Default for Drive {
    fn default() -> Self {
        Drive {
            motor_inertia: 0.0,
            gear_ratio: 1.0,
            viscous: 0.0,
            coulomb: 0.0,
            coulomb_minus: 0.0,
        }
    }
}

impl Drive {
    /// Symmetric Coulomb friction `±tc` (`Tc⁺ = tc`, `Tc⁻ = −tc`), the other values default.
    pub fn symmetric_coulomb(tc: f64) -> Drive {
        Drive {
            coulomb: tc,
            coulomb_minus: -tc,
            ..Drive::default()
        }
    }

    /// `G² Jm`: the rotor inertia as the joint feels it.
    pub fn reflected_inertia(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.motor_inertia
    }
}

/// One link as the dynamics sees it: inertial data moved into its joint's moving frame (the
/// frame the algorithms work in), and the joint's drive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    pub mass: f64,
    /// Centre of mass in the joint's moving frame.
    pub com: Vec3,
    /// Inertia about the centre of mass, axes of the joint's moving frame.
    pub inertia: Mat3,
    /// Inertia about the joint's moving frame's origin, its axes:
    /// `inertia + mass ([c]×ᵀ [c]×)`, `c = com`.
    pub inertia_at_joint: Mat3,
    /// `G² Jm`.
    pub armature: f64,
    pub viscous: f64,
    /// `Tc⁺`, the Coulomb torque for `q̇ > 0`.
    pub coulomb: f64,
    /// `Tc⁻`, the Coulomb torque for `q̇ < 0`.
    pub coulomb_minus: f64,
}

/// How far the checks tolerate rounding, relative to the size of the tensor.
const REL_TOL: f64 = 1e-9;

impl LinkInertia {
    /// Checks that the data describe a body and drive the dynamics can use (mass >= 0,
    /// inertia symmetric and positive semidefinite, drive values >= 0); the error says what is
    /// wrong. The triangle inequality is [`LinkInertia::triangle_violation`]'s, a warning.
    pub fn check(&self) -> Result<(), InertiaError> {
        let finite = |what: &'static str, xs: &[f64]| {
            if xs.iter().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err(InertiaError::NotFinite {
                    what,
                    values: xs.to_vec(),
                })
            }
        };
        if let Some(m) = self.mass {
            finite("mass", &[m])?;
            if m < 0.0 {
                return Err(InertiaError::NegativeMass { mass: m });
            }
        }
        if let Some(c) = self.com {
            finite("com", &c)?;
        }
        if let Some(i) = &self.inertia {
            finite("inertia", i.as_flattened())?;
            check_inertia(i)?;
            let zero = i.as_flattened().iter().all(|&x| x == 0.0);
            if self.mass == Some(0.0) && !zero {
                return Err(InertiaError::MasslessInertia);
            }
        }
        let d = &self.drive;
        finite(
            "motor_inertia, gear_ratio, viscous and coulomb",
            &[
                d.motor_inertia,
                d.gear_ratio,
                d.viscous,
                d.coulomb,
                d.coulomb_minus,
            ],
        )?;
        for (what, v) in [
            ("motor_inertia", d.motor_inertia),
            ("viscous", d.viscous),
            ("coulomb", d.coulomb),
        ] {
            if v < 0.0 {
                return Err(InertiaError::NegativeDrive { what, value: v });
            }
        }
        if d.coulomb_minus > 0.0 {
            return Err(InertiaError::PositiveCoulombMinus {
                value: d.coulomb_minus,
            });
        }
        if d.gear_ratio <= 0.0 {
            return Err(InertiaError::GearRatio {
                value: d.gear_ratio,
            });
        }
        Ok(())
    }
}

/// Symmetric and positive semidefinite, as every rigid body's inertia is; returns the
/// principal moments (the diagonal when the tensor is diagonal) and their names.
fn check_inertia(i: &Mat3) -> Result<([f64; 3], [&'static str; 3]), InertiaError> {
    let scale = i.as_flattened().iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let tol = REL_TOL * scale;
    for (a, b) in [(0, 1), (0, 2), (1, 2)] {
        if (i[a][b] - i[b][a]).abs() > tol {
            return Err(InertiaError::NotSymmetric { inertia: *i });
        }
    }
    let diagonal = i[0][1].abs() <= tol && i[0][2].abs() <= tol && i[1][2].abs() <= tol;
    let (moments, names) = if diagonal {
        ([i[0][0], i[1][1], i[2][2]], ["Ixx", "Iyy", "Izz"])
    } else {
        (symmetric_eigenvalues(i), ["I1", "I2", "I3"])
    };
    if let Some(k) = (0..3).find(|&k| moments[k] < -tol) {
        return Err(InertiaError::NotPositive {
            moment: names[k],
            value: moments[k],
            moments,
        });
    }
    Ok((moments, names))
}

impl LinkInertia {
    /// The triangle inequality of the principal moments (each at most the sum of the other
    /// two), which every rigid body satisfies but published tables and CAD exports often do
    /// not: a model that violates it still computes, so this is a warning, not an error.
    /// `None` when it holds (or the tensor is not checkable: see [`LinkInertia::check`]).
    pub fn triangle_violation(&self) -> Option<InertiaError> {
        let i = self.inertia.as_ref()?;
        let (moments, names) = check_inertia(i).ok()?;
        let scale = i.as_flattened().iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let tol = REL_TOL * scale;
        (0..3).find_map(|k| {
            let (a, b) = ((k + 1) % 3, (k + 2) % 3);
            let (a, b) = (a.min(b), a.max(b));
            (moments[a] + moments[b] < moments[k] - tol).then_some(InertiaError::Triangle {
                names: [names[a], names[b], names[k]],
                moments: [moments[a], moments[b], moments[k]],
            })
        })
    }
}

/// `R I Rᵀ`: an inertia tensor in axes rotated by `r`.
pub(crate) fn rotate_inertia(r: &Mat3, i: &Mat3) -> Mat3 {
    std::array::from_fn(|a| {
        std::array::from_fn(|b| {
            let mut s = 0.0;
            for (x, row) in i.iter().enumerate() {
                for (y, v) in row.iter().enumerate() {
                    s += r[a][x] * v * r[b][y];
                }
            }
            s
        })
    })
}

/// `i + m ([c]×ᵀ [c]×) = i + m (|c|² 1 − c cᵀ)`: a body's inertia about the origin, given its
/// inertia `i` about its centre of mass `c` and its mass `m` (the parallel-axis theorem).
pub(crate) fn about_point(i: &Mat3, m: f64, c: Vec3) -> Mat3 {
    let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    std::array::from_fn(|a| {
        std::array::from_fn(|b| {
            let diag = if a == b { cc } else { 0.0 };
            i[a][b] + m * (diag - c[a] * c[b])
        })
    })
}

/// Eigenvalues of a symmetric 3 × 3 matrix, ascending (the trigonometric closed form).
fn symmetric_eigenvalues(a: &Mat3) -> [f64; 3] {
    let p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    let q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
    let p2 = (a[0][0] - q).powi(2) + (a[1][1] - q).powi(2) + (a[2][2] - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    if p == 0.0 {
        return [q; 3];
    }
    let b: Mat3 = std::array::from_fn(|r| {
        std::array::from_fn(|c| (a[r][c] - if r == c { q } else { 0.0 }) / p)
    });
    let det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1])
        - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
        + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
    let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
    let hi = q + 2.0 * p * phi.cos();
    let lo = q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos();
    [lo, 3.0 * q - hi - lo, hi]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn link(mass: f64, inertia: Mat3) -> LinkInertia {
        LinkInertia {
            mass: Some(mass),
            com: Some([0.0; 3]),
            inertia: Some(inertia),
            drive: Drive::default(),
        }
    }

    #[test]
    fn eigenvalues_of_a_rotated_diagonal_tensor() {
        // R diag(1, 2, 4) Rᵀ with R a rotation about (1, 1, 1)/√3 by 0.7.
        let (s, c) = 0.7f64.sin_cos();
        let k = [1.0 / 3f64.sqrt(); 3];
        let r: Mat3 = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let kx = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
                let k2: f64 = (0..3).map(|m| kx[i][m] * kx[m][j]).sum();
                f64::from(u8::from(i == j)) + s * kx[i][j] + (1.0 - c) * k2
            })
        });
        let d = [1.0, 2.0, 4.0];
        let a: Mat3 = std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).map(|m| r[i][m] * d[m] * r[j][m]).sum())
        });
        let e = symmetric_eigenvalues(&a);
        for (x, y) in e.iter().zip(d) {
            assert!((x - y).abs() < 1e-12, "{e:?}");
        }
    }

    #[test]
    fn physical_checks() {
        let diag = |a, b, c| [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]];
        // A thin disc: equality.
        assert!(link(1.0, diag(1.0, 1.0, 2.0)).check().is_ok());
        // Outside the triangle inequality: accepted, with a warning.
        let wild = link(1.0, diag(1.0, 1.0, 5.0));
        assert!(wild.check().is_ok());
        let w = wild.triangle_violation().unwrap();
        assert_eq!(
            w,
            InertiaError::Triangle {
                names: ["Ixx", "Iyy", "Izz"],
                moments: [1.0, 1.0, 5.0]
            }
        );
        assert!(w.to_string().contains("Ixx + Iyy >= Izz"), "{w}");
        assert!(link(1.0, diag(1.0, 1.0, 2.0))
            .triangle_violation()
            .is_none());
        let e = link(1.0, diag(-1.0, 1.0, 1.0)).check().unwrap_err();
        assert!(
            matches!(e, InertiaError::NotPositive { moment: "Ixx", value, .. } if value == -1.0)
        );
        assert!(e.to_string().contains("positive semidefinite"), "{e}");
        let e = link(0.0, diag(1.0, 1.0, 1.0)).check().unwrap_err();
        assert_eq!(e, InertiaError::MasslessInertia);
        assert!(e.to_string().contains("mass must be > 0"), "{e}");
        assert!(link(0.0, diag(0.0, 0.0, 0.0)).check().is_ok());
        let e = link(-2.0, diag(1.0, 1.0, 1.0)).check().unwrap_err();
        assert_eq!(e, InertiaError::NegativeMass { mass: -2.0 });
        assert!(e.to_string().contains("mass must be > 0"), "{e}");
        let e = link(1.0, [[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]).check();
        assert!(matches!(e, Err(InertiaError::NotSymmetric { .. })), "{e:?}");
        let mut l = link(1.0, diag(1.0, 1.0, 1.0));
        l.drive.gear_ratio = 0.0;
        assert_eq!(l.check(), Err(InertiaError::GearRatio { value: 0.0 }));
        assert!(l.check().unwrap_err().to_string().contains("gear_ratio"));
        l.drive.gear_ratio = -50.0;
        assert_eq!(l.check(), Err(InertiaError::GearRatio { value: -50.0 }));
        l.drive = Drive {
            coulomb: 0.4,
            coulomb_minus: 0.1,
            ..Drive::default()
        };
        let e = l.check().unwrap_err();
        assert_eq!(e, InertiaError::PositiveCoulombMinus { value: 0.1 });
        assert!(e.to_string().contains("<= 0"), "{e}");
        l.drive.coulomb_minus = -0.7;
        assert!(l.check().is_ok());
        l.drive = Drive {
            viscous: -1.0,
            ..Drive::default()
        };
        let e = l.check().unwrap_err();
        assert_eq!(
            e,
            InertiaError::NegativeDrive {
                what: "viscous",
                value: -1.0
            }
        );
        assert!(e.to_string().contains("viscous must be >= 0"));
    }
}
