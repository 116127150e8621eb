//! Small dense linear algebra: a singular value decomposition by one-sided Jacobi rotations
//! (accurate to the last digits for the small singular values that decide rank) and the
//! volume `√det(Aᵀ A)` of a tall matrix by Householder QR, and a Cholesky solve for the small
//! symmetric positive definite systems of the numeric inverse kinematics (and, on lanes, of
//! the forward dynamics).

use crate::lanes::Real;

/// `A = U Σ Vᵀ` of an `m × n` matrix: `s` descending (length `min(m, n)`), `u` the full
/// `m × m` and `v` the full `n × n` orthogonal factors, row-major.
#[derive(Clone, Debug)]
pub struct Svd {
    pub s: Vec<f64>,
    pub u: Vec<f64>,
    pub v: Vec<f64>,
}

/// Orthogonalises the columns of `a` (`m × n`, row-major) by plane rotations from the right,
/// accumulating them in the returned `n × n` matrix `w`, so that `a_in · w = a_out` with
/// orthogonal columns. Returns `w` and the column norms.
fn orthogonalise_columns(a: &mut [f64], m: usize, n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut w = vec![0.0; n * n];
    for i in 0..n {
        w[i * n + i] = 1.0;
    }
    for _sweep in 0..80 {
        let mut rotated = false;
        for p in 0..n {
            for q in p + 1..n {
                let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                for k in 0..m {
                    let (x, y) = (a[k * n + p], a[k * n + q]);
                    alpha += x * x;
                    beta += y * y;
                    gamma += x * y;
                }
                if gamma == 0.0 || gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                for k in 0..m {
                    let (x, y) = (a[k * n + p], a[k * n + q]);
                    a[k * n + p] = c * x - s * y;
                    a[k * n + q] = s * x + c * y;
                }
                for k in 0..n {
                    let (x, y) = (w[k * n + p], w[k * n + q]);
                    w[k * n + p] = c * x - s * y;
                    w[k * n + q] = s * x + c * y;
                }
            }
        }
        if !rotated {
            break;
        }
    }
    let norms = (0..n)
        .map(|j| {
            (0..m)
                .map(|k| a[k * n + j] * a[k * n + j])
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    (w, norms)
}

/// The column order that sorts `norms` descending.
fn descending(norms: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..norms.len()).collect();
    order.sort_by(|&i, &j| norms[j].total_cmp(&norms[i]));
    order
}

/// The columns of the row-major `rows × cols` matrix `w` in the given order.
fn permute_columns(w: &[f64], rows: usize, order: &[usize]) -> Vec<f64> {
    let cols = order.len();
    let mut out = vec![0.0; rows * cols];
    for (new, &old) in order.iter().enumerate() {
        for k in 0..rows {
            out[k * cols + new] = w[k * cols + old];
        }
    }
    out
}

/// Singular value decomposition of the row-major `m × n` matrix `a`.
///
/// Right vectors come from orthogonalising the columns of `A`; left vectors are `A v_r / σ_r`
/// for the non-zero `σ_r`, completed to a basis by the null space of `Aᵀ` (found the same way),
/// so that both factors are complete orthonormal bases, which is what the singularity analysis
/// reads. Within a repeated singular value the basis is arbitrary.
pub fn svd(a: &[f64], m: usize, n: usize) -> Svd {
    assert_eq!(a.len(), m * n, "matrix has the wrong number of entries");
    let mut work = a.to_vec();
    let (w, norms) = orthogonalise_columns(&mut work, m, n);
    let order = descending(&norms);
    let v = permute_columns(&w, n, &order);
    let k = m.min(n);
    let s: Vec<f64> = order[..k].iter().map(|&j| norms[j]).collect();
    let smax = s.first().copied().unwrap_or(0.0);
    let tiny = smax * f64::EPSILON * (m.max(n) as f64);
    let mut u = vec![0.0; m * m];
    let mut filled = 0;
    // The orthogonalised columns are u_r σ_r, accurate in direction even for small σ_r.
    for r in 0..k {
        if s[r] <= tiny || s[r] == 0.0 {
            break;
        }
        let col = order[r];
        for i in 0..m {
            u[i * m + r] = work[i * n + col] / s[r];
        }
        filled += 1;
    }
    if filled < m {
        let mut at = vec![0.0; m * n];
        for i in 0..m {
            for j in 0..n {
                at[j * m + i] = a[i * n + j];
            }
        }
        let (wu, norms_u) = orthogonalise_columns(&mut at, n, m);
        let cand = permute_columns(&wu, m, &descending(&norms_u));
        // The smallest candidates span the left null space; Gram–Schmidt them in.
        for c in (0..m).rev() {
            if filled == m {
                break;
            }
            let mut x: Vec<f64> = (0..m).map(|i| cand[i * m + c]).collect();
            for _pass in 0..2 {
                for r in 0..filled {
                    let d: f64 = (0..m).map(|i| x[i] * u[i * m + r]).sum();
                    for (i, xi) in x.iter_mut().enumerate() {
                        *xi -= d * u[i * m + r];
                    }
                }
            }
            let len = x.iter().map(|t| t * t).sum::<f64>().sqrt();
            if len > 0.5 {
                for (i, xi) in x.iter().enumerate() {
                    u[i * m + filled] = xi / len;
                }
                filled += 1;
            }
        }
    }
    Svd { s, u, v }
}

/// `√det(Aᵀ A)` of the row-major `m × k` matrix in `a[..m k]` (destroyed), `m ≥ k`: the
/// product of the diagonal of `R` in a Householder `A = Q R`. Unlike the square root of a
/// Gram determinant it stays at rounding level (not its square root) where `A` loses rank.
pub fn gram_volume(a: &mut [f64], m: usize, k: usize) -> f64 {
    debug_assert!(m >= k);
    let mut vol = 1.0;
    for c in 0..k {
        let norm = (c..m)
            .map(|i| a[i * k + c] * a[i * k + c])
            .sum::<f64>()
            .sqrt();
        if norm == 0.0 {
            return 0.0;
        }
        let alpha = if a[c * k + c] > 0.0 { -norm } else { norm };
        vol *= alpha.abs();
        // Householder vector v = x − α e_1, applied to the remaining columns.
        a[c * k + c] -= alpha;
        let vnorm2: f64 = (c..m).map(|i| a[i * k + c] * a[i * k + c]).sum();
        if vnorm2 == 0.0 {
            continue;
        }
        for j in c + 1..k {
            let d: f64 = (c..m).map(|i| a[i * k + c] * a[i * k + j]).sum::<f64>() * 2.0 / vnorm2;
            for i in c..m {
                a[i * k + j] -= d * a[i * k + c];
            }
        }
    }
    vol
}

/// Solves `A x = b` for a symmetric positive definite `n × n` matrix `A` (row-major in
/// `a[..n n]`, its lower triangle overwritten by the Cholesky factor `L`, `A = L Lᵀ`); `b`
/// becomes `x`. Returns false, with `b` unspecified, when `A` is not numerically positive
/// definite: a pivot is not finite or not above `min_pivot` (0 accepts any positive one; a
/// caller that knows its scale passes, say, 1e-14 times the largest diagonal entry).
/// Allocates nothing.
pub fn cholesky_solve(a: &mut [f64], n: usize, b: &mut [f64], min_pivot: f64) -> bool {
    cholesky_solve_lanes(a, n, b, min_pivot) == 0
}

/// [`cholesky_solve`] on lanes: returns the lanes (bit `l` for lane `l`) whose matrix is not
/// positive definite, their `b` unspecified; the others are solved as alone.
#[inline(always)]
pub fn cholesky_solve_lanes<R: Real>(a: &mut [R], n: usize, b: &mut [R], min_pivot: R) -> u32 {
    // Each entry is read just before the factor's entry takes its place. The arms' usual
    // sizes get a constant `n`, so that the loops unroll (callgrind, `hot_loop aba-lanes`
    // on the UR5: 2,142 instructions a configuration, against 2,664 for a variable `n` and
    // 2,357 with triangular loops).
    let in_place = |l: &[R], i: usize, k: usize| l[i * n + k];
    match n {
        6 => cholesky_solve_entries(in_place, a, 6, b, min_pivot),
        7 => cholesky_solve_entries(in_place, a, 7, b, min_pivot),
        _ => cholesky_solve_entries(in_place, a, n, b, min_pivot),
    }
}

/// [`cholesky_solve_lanes`] with `A`'s entry `(i, k)`, `k ≤ i`, given by `entry(l, i, k)`
/// (`l` the factor so far, for a source that is the factor's own array), read once each as
/// the factorisation reaches it, so that a damped `A + λ I` needs no copy; the factor `L` is
/// written into the lower triangle of `l` (row-major). Every loop runs over the full range
/// `0..n` with the triangle chosen by a test: for a constant `n` (an inlined caller's, such
/// as the numeric search's) the compiler unrolls them completely, where triangular loops
/// (`0..j`) stay loops.
#[inline(always)]
pub fn cholesky_solve_entries<R: Real>(
    entry: impl Fn(&[R], usize, usize) -> R,
    l: &mut [R],
    n: usize,
    b: &mut [R],
    min_pivot: R,
) -> u32 {
    let (l, b) = (&mut l[..n * n], &mut b[..n]);
    let all = (1u32 << R::LANES) - 1;
    let mut failed = 0;
    for j in 0..n {
        let mut d = entry(l, j, j);
        for k in 0..n {
            if k < j {
                d -= l[j * n + k] * l[j * n + k];
            }
        }
        for lane in 0..R::LANES {
            let (dl, min) = (d.lane(lane), min_pivot.lane(lane));
            if !(dl > min && dl.is_finite()) {
                failed |= 1 << lane;
            }
        }
        if failed == all {
            return failed;
        }
        let d = d.sqrt();
        l[j * n + j] = d;
        for i in 0..n {
            if i > j {
                let mut s = entry(l, i, j);
                for k in 0..n {
                    if k < j {
                        s -= l[i * n + k] * l[j * n + k];
                    }
                }
                l[i * n + j] = s / d;
            }
        }
    }
    // L y = b, then Lᵀ x = y.
    for i in 0..n {
        let mut s = b[i];
        for k in 0..n {
            if k < i {
                s -= l[i * n + k] * b[k];
            }
        }
        b[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in 0..n {
            if k > i {
                s -= l[k * n + i] * b[k];
            }
        }
        b[i] = s / l[i * n + i];
    }
    failed
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reconstruct(d: &Svd, m: usize, n: usize) -> Vec<f64> {
        let mut out = vec![0.0; m * n];
        for i in 0..m {
            for j in 0..n {
                out[i * n + j] = (0..d.s.len())
                    .map(|r| d.u[i * m + r] * d.s[r] * d.v[j * n + r])
                    .sum();
            }
        }
        out
    }

    fn assert_orthonormal(x: &[f64], k: usize) {
        for i in 0..k {
            for j in 0..k {
                let d: f64 = (0..k).map(|r| x[r * k + i] * x[r * k + j]).sum();
                assert!((d - if i == j { 1.0 } else { 0.0 }).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn svd_reconstructs_wide_and_tall() {
        let a: Vec<f64> = (0..12)
            .map(|i| ((i * 7 % 5) as f64 - 2.0) * 0.3 + i as f64 * 0.01)
            .collect();
        for (m, n) in [(3, 4), (4, 3), (2, 6), (6, 2)] {
            let d = svd(&a[..m * n], m, n);
            let back = reconstruct(&d, m, n);
            for (x, y) in back.iter().zip(&a[..m * n]) {
                assert!((x - y).abs() < 1e-13, "{m}x{n}: {x} vs {y}");
            }
            assert!(d.s.windows(2).all(|w| w[0] >= w[1]));
            assert_orthonormal(&d.u, m);
            assert_orthonormal(&d.v, n);
        }
    }

    #[test]
    fn svd_of_rank_one_has_exact_null_space() {
        // Columns all multiples of (1, 2, 3).
        let a = [1.0, 2.0, -1.0, 2.0, 4.0, -2.0, 3.0, 6.0, -3.0];
        let d = svd(&a, 3, 3);
        assert_orthonormal(&d.u, 3);
        for r in 1..3 {
            // Left null vectors are orthogonal to the column direction (1, 2, 3).
            let c: f64 = (0..3).map(|i| d.u[i * 3 + r] * (i as f64 + 1.0)).sum();
            assert!(c.abs() < 1e-14);
        }
        assert!((d.s[0] - (14.0f64).sqrt() * 6.0f64.sqrt()).abs() < 1e-12);
        assert!(d.s[1].abs() < 1e-14 && d.s[2].abs() < 1e-14);
        for r in 1..3 {
            for i in 0..3 {
                let av: f64 = (0..3).map(|j| a[i * 3 + j] * d.v[j * 3 + r]).sum();
                assert!(av.abs() < 1e-14);
            }
        }
    }

    #[test]
    fn gram_volume_is_the_product_of_singular_values() {
        let a: Vec<f64> = (0..15)
            .map(|i| ((i * 7 % 5) as f64 - 2.0) * 0.3 + i as f64 * 0.01)
            .collect();
        let want: f64 = svd(&a, 5, 3).s.iter().product();
        let mut b = a.clone();
        assert!((gram_volume(&mut b, 5, 3) - want).abs() < 1e-14);
        // Rank one: rounding level, not its square root.
        let mut r1 = [1.0, 2.0, 2.0, 4.0, 3.0, 6.0];
        assert!(gram_volume(&mut r1, 3, 2) < 1e-14);
    }

    #[test]
    fn cholesky_solves_and_rejects_indefinite() {
        // A = M Mᵀ + I is positive definite; check A x = b by multiplying back.
        let n = 5;
        let m: Vec<f64> = (0..n * n)
            .map(|i| ((i * 7 % 11) as f64 - 5.0) * 0.2)
            .collect();
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = (0..n).map(|k| m[i * n + k] * m[j * n + k]).sum::<f64>()
                    + if i == j { 1.0 } else { 0.0 };
            }
        }
        let b: Vec<f64> = (0..n).map(|i| i as f64 - 1.5).collect();
        let (mut f, mut x) = (a.clone(), b.clone());
        assert!(cholesky_solve(&mut f, n, &mut x, 0.0));
        for i in 0..n {
            let ax: f64 = (0..n).map(|j| a[i * n + j] * x[j]).sum();
            assert!((ax - b[i]).abs() < 1e-13, "row {i}: {ax} vs {}", b[i]);
        }
        let mut indefinite = vec![1.0, 2.0, 2.0, 1.0];
        assert!(!cholesky_solve(&mut indefinite, 2, &mut [1.0, 1.0], 0.0));
    }
}
