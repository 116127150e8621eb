//! The six eliminated equations as a quadratic matrix polynomial in a half-angle tangent,
//! and its real eigenvalues and eigenvectors.
//!
//! Each equation `e · m₃₄₅ = 0` is of degree one in `(cos, sin)` of `θ_2, θ_3, θ_4`. The
//! variable of the eigenproblem is `x = tan(φ/2)` with `θ_2 = φ + δ`: a rotation of the
//! half-angle variable by `δ` so that no solution sits at `x = ∞` (`θ_2 = π + δ`), where the
//! leading matrix would be singular. With `cos = (1 − t²)/(1 + t²)`, `sin = 2t/(1 + t²)` for
//! `x, x_3 = tan(θ_3/2), x_4 = tan(θ_4/2)` and the denominators cleared, equation `r` becomes
//! `Σ c_{r,k,i,j} x^k x_3^i x_4^j = 0` (`k, i, j ≤ 2`); it and its product with `x_3` are
//! twelve equations `M(x) v = 0`, `v = (x_3^i x_4^j)` for `i ≤ 3, j ≤ 2`, `M(x) = M_0 + M_1 x +
//! M_2 x²` 12 × 12. `det M(x)` has degree 24, with the spurious factor `(1 + x²)⁴`: at most 16
//! real roots. They are the eigenvalues of the 24 × 24 companion matrix
//! `[[0, I], [−M_2⁻¹ M_0, −M_2⁻¹ M_1]]` (real Schur form, nalgebra); each real one's `v` is the
//! null vector of `M(x)` (two steps of inverse iteration), and `θ_3, θ_4` come from ratios
//! of its entries.
//!
//! A prismatic slot (see the parent module) has the basis `{1, y, y²}`, `y = d/L`, in place of
//! a turn's half-angle forms: in slots 3, 4 `y` itself is the variable of `v` (its value the
//! least-squares ratio of consecutive entries), in the eigenvalue slot `y` is the Möbius move
//! of `x` in [`slide_powers`], the same that `δ` is for a turn.

use super::equations::ARM_TERMS;
use super::well_conditioned;
use nalgebra::{SMatrix, SVector};

type M12 = SMatrix<f64, 12, 12>;

/// Below this ratio of the smallest to the largest pivot of `M_2`'s LU decomposition the
/// rotation `δ` is rejected (a solution near `x = ∞`) and the next one is tried.
const LEADING_TOL: f64 = 1e-10;

/// An eigenvalue counts as real when its imaginary part is at most this times `1 + |x|`: a
/// double root splits into a pair `x ± iε` with `ε` about the square root of the rounding;
/// Newton polishing decides afterwards whether a candidate solves the pose.
const REAL_TOL: f64 = 1e-5;

/// The rotations of the half-angle variable tried in turn (radians; arbitrary, unremarkable
/// values, so that a special arm's solutions do not sit at `θ_2 = π + δ`).
pub(super) const DELTAS: [f64; 3] = [0.613_207, -1.871_92, 2.617_99];

/// `1, cos, sin` as polynomials in `t = tan(θ/2)` times `1 + t²`: coefficients of `t⁰, t¹, t²`.
const HALF: [[f64; 3]; 3] = [[1.0, 0.0, 1.0], [1.0, 0.0, -1.0], [0.0, 2.0, 0.0]];

/// The candidates of slots 2, 3, 4 (angles, or slides for the slots `prismatic`) of the six
/// equations `e`, into `out`; false when no rotation `δ` gives a well-conditioned leading
/// matrix (the equations are degenerate for this layout and pose). `length` is the scale of
/// the slides' basis `{1, d/L, (d/L)²}`.
pub(super) fn solve(
    e: &[[f64; ARM_TERMS]; 6],
    prismatic: [bool; 3],
    length: f64,
    out: &mut Triples,
) -> bool {
    out.count = 0;
    for &delta in &DELTAS {
        let m = polynomial(e, delta, prismatic);
        if roots(&m, delta, prismatic, length, out) {
            return true;
        }
    }
    false
}

/// Up to 24 candidate angle triples.
pub(super) struct Triples {
    pub theta: [[f64; 3]; 24],
    pub count: usize,
}

impl Default for Triples {
    fn default() -> Self {
        Triples {
            theta: [[0.0; 3]; 24],
            count: 0,
        }
    }
}

/// A slide's `{1, y, y²}` (`y = d/L`) as powers of `x`, row `a` for basis function `a`: itself
/// in slots 3, 4.
const SLIDE_POWERS: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// A slide's `{1, y, y²}` in the eigenvalue slot as powers of `x`: the same Möbius move as a
/// turn's `θ = φ + δ` (which is `tan(θ/2) = (x + τ)/(1 − τ x)`, `τ = tan(δ/2)`), `y = (x +
/// τ)/(1 − τ x)` times `(1 − τ x)²`, so that no solution sits at `x = ∞` either.
fn slide_powers(delta: f64) -> [[f64; 3]; 3] {
    let t = (0.5 * delta).tan();
    [
        [1.0, -2.0 * t, t * t],
        [t, 1.0 - t * t, -t],
        [t * t, 2.0 * t, 1.0],
    ]
}

/// `M_0, M_1, M_2` of the equations with the eigenvalue slot's variable moved by `δ`: a
/// turn `θ_2 = φ + δ`, `x = tan(φ/2)`, or a slide as [`slide_powers`]; `prismatic` of slots
/// 2, 3, 4.
fn polynomial(e: &[[f64; ARM_TERMS]; 6], delta: f64, prismatic: [bool; 3]) -> [M12; 3] {
    let (sd, cd) = delta.sin_cos();
    let b2 = if prismatic[0] {
        slide_powers(delta)
    } else {
        HALF
    };
    let b3 = if prismatic[1] { &SLIDE_POWERS } else { &HALF };
    let b4 = if prismatic[2] { &SLIDE_POWERS } else { &HALF };
    let mut m = [M12::zeros(); 3];
    for (r, row) in e.iter().enumerate() {
        let mut rot = *row;
        if !prismatic[0] {
            // θ_2 = φ + δ:
            // b cos θ_2 + c sin θ_2 = (b cos δ + c sin δ) cos φ + (c cos δ − b sin δ) sin φ.
            for t in 0..9 {
                let (b, c) = (row[9 + t], row[18 + t]);
                rot[9 + t] = b * cd + c * sd;
                rot[18 + t] = c * cd - b * sd;
            }
        }
        for (term, &coef) in rot.iter().enumerate() {
            if coef == 0.0 {
                continue;
            }
            let (a2, a3, a4) = (term / 9, (term / 3) % 3, term % 3);
            for (k, &h2) in b2[a2].iter().enumerate().filter(|x| *x.1 != 0.0) {
                for (i, &h3) in b3[a3].iter().enumerate().filter(|x| *x.1 != 0.0) {
                    for (j, &h4) in b4[a4].iter().enumerate().filter(|x| *x.1 != 0.0) {
                        let v = coef * h2 * h3 * h4;
                        m[k][(r, 3 * i + j)] += v;
                        m[k][(6 + r, 3 * (i + 1) + j)] += v;
                    }
                }
            }
        }
    }
    m
}

/// The angle whose half-angle tangent `t` gives `(a, b, c) ∝ (1, t, t²)`: `cos ∝ a − c`,
/// `sin ∝ 2b`, the sign of the common factor that of `a + c ∝ 1 + t²`.
fn angle_of(a: f64, b: f64, c: f64) -> f64 {
    let sign = if a + c < 0.0 { -1.0 } else { 1.0 };
    (2.0 * b * sign).atan2((a - c) * sign)
}

/// The candidates of one rotation `δ`; false when its leading matrix is ill-conditioned.
fn roots(m: &[M12; 3], delta: f64, prismatic: [bool; 3], length: f64, out: &mut Triples) -> bool {
    let lu = m[2].lu();
    let u = lu.u();
    if !well_conditioned(&u, LEADING_TOL) {
        return false;
    }
    let (Some(a0), Some(a1)) = (lu.solve(&m[0]), lu.solve(&m[1])) else {
        return false;
    };
    let mut comp = SMatrix::<f64, 24, 24>::zeros();
    for i in 0..12 {
        comp[(i, 12 + i)] = 1.0;
        for j in 0..12 {
            comp[(12 + i, j)] = -a0[(i, j)];
            comp[(12 + i, 12 + j)] = -a1[(i, j)];
        }
    }
    let Some(schur) = comp.try_schur(f64::EPSILON, 100 * 24) else {
        return false;
    };
    for z in schur.complex_eigenvalues().iter() {
        if z.im.abs() > REAL_TOL * (1.0 + z.re.abs()) || out.count == out.theta.len() {
            continue;
        }
        let x = z.re;
        let Some(v) = null_vector(&(m[0] + m[1] * x + m[2] * (x * x)), x) else {
            continue;
        };
        let first = if prismatic[0] {
            // y = (x + τ)/(1 − τ x); a root at 1 − τ x ≈ 0 is a slide at infinity.
            let t = (0.5 * delta).tan();
            let den = 1.0 - t * x;
            if den.abs() <= 1e-9 * (1.0 + x.abs()) {
                continue;
            }
            length * (x + t) / den
        } else {
            2.0 * x.atan() + delta
        };
        let value = |prismatic: bool, (a, b, c): (f64, f64, f64)| {
            if prismatic {
                // (a, b, c) ∝ (1, y, y²): y by least squares over both ratios.
                length * (a * b + b * c) / (a * a + b * b)
            } else {
                angle_of(a, b, c)
            }
        };
        out.theta[out.count] = [
            first,
            value(prismatic[1], triple3(&v)),
            value(prismatic[2], triple4(&v)),
        ];
        out.count += 1;
    }
    true
}

/// The null vector of `M(x)` by two steps of inverse iteration from a fixed start.
fn null_vector(mx: &M12, x: f64) -> Option<SVector<f64, 12>> {
    let mut lu = mx.lu();
    if !lu.is_invertible() {
        // An exactly singular LU: move off the root by a rounding.
        let dx = 1e-13 * (1.0 + x.abs());
        lu = (mx + M12::identity() * dx).lu();
    }
    let mut v = SVector::<f64, 12>::from_fn(|i, _| 1.0 + 0.1 * i as f64);
    for _ in 0..2 {
        v = lu.solve(&v)?;
        let n = v.norm();
        if !n.is_finite() || n == 0.0 {
            return None;
        }
        v /= n;
    }
    Some(v)
}

/// For slot 3, from `v[3 i + j] ∝ x_3^i x_4^j`: the triple `i_0, i_0 + 1, i_0 + 2` of one `j`
/// with the largest common factor, `∝ (1, x_3, x_3²)`.
fn triple3(v: &SVector<f64, 12>) -> (f64, f64, f64) {
    let best = (0..2)
        .flat_map(|i0| (0..3).map(move |j| (i0, j)))
        .max_by(|&(a, b), &(c, d)| {
            let w = |i: usize, j: usize| (v[3 * i + j] + v[3 * (i + 2) + j]).abs();
            w(a, b).total_cmp(&w(c, d))
        })
        .unwrap_or((0, 0));
    let (i0, j) = best;
    (v[3 * i0 + j], v[3 * (i0 + 1) + j], v[3 * (i0 + 2) + j])
}

/// For slot 4, the triple `v[3 i], v[3 i + 1], v[3 i + 2] ∝ x_3^i (1, x_4, x_4²)` with the
/// largest common factor.
fn triple4(v: &SVector<f64, 12>) -> (f64, f64, f64) {
    let i = (0..4)
        .max_by(|&a, &b| {
            let w = |i: usize| (v[3 * i] + v[3 * i + 2]).abs();
            w(a).total_cmp(&w(b))
        })
        .unwrap_or(0);
    (v[3 * i], v[3 * i + 1], v[3 * i + 2])
}
