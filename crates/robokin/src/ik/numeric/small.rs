//! The Cholesky solve of the damped step for the small systems of one arm (`n ≤ 8` joints,
//! `n` a constant in each of [`Solver::attempt`](super::Solver)'s copies).
//!
//! The same factorisation as [`crate::linalg::cholesky_solve_lanes`] (`A = L Lᵀ` by columns,
//! then `L y = b` and `Lᵀ x = y`, the same operations in the same order, so the same bits),
//! with every loop over the full range `0..n` and the triangle chosen by a test on the
//! indices: loops of a constant trip count, which the compiler unrolls completely, where
//! the triangular ones (`0..j`) stayed loops (callgrind, `hot_loop ik`: the damped step
//! about 980 instructions before, see bench/README.md, round 5).

/// Solves `A x = b` in place (`x` into `b`) for the symmetric `n × n` matrix `A` whose
/// entry `(i, k)`, `k ≤ i`, is `entry(i, k)` (read once each, as the factorisation reaches
/// it: the damped matrix needs no copy), its factor `L` written into the lower triangle of
/// `a` (row-major); false when a pivot is not positive and finite (`A` not positive
/// definite), `b` then unspecified.
#[inline(always)]
pub(super) fn cholesky_solve_small(
    entry: impl Fn(usize, usize) -> f64,
    a: &mut [f64],
    n: usize,
    b: &mut [f64],
) -> bool {
    let (a, b) = (&mut a[..n * n], &mut b[..n]);
    for j in 0..n {
        let mut d = entry(j, j);
        for k in 0..n {
            if k < j {
                d -= a[j * n + k] * a[j * n + k];
            }
        }
        // Positive and finite (NaN fails both tests), as two comparisons.
        if !(d > 0.0 && d < f64::INFINITY) {
            return false;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in 0..n {
            if i > j {
                let mut s = entry(i, j);
                for k in 0..n {
                    if k < j {
                        s -= a[i * n + k] * a[j * n + k];
                    }
                }
                a[i * n + j] = s / d;
            }
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..n {
            if k < i {
                s -= a[i * n + k] * b[k];
            }
        }
        b[i] = s / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in 0..n {
            if k > i {
                s -= a[k * n + i] * b[k];
            }
        }
        b[i] = s / a[i * n + i];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::cholesky_solve_lanes;
    use crate::rng::SplitMix64;

    /// On random positive definite systems `B Bᵀ + δ I` of 1 to 10 unknowns, the bits of the
    /// general kernel; a matrix with a negative eigenvalue is refused by both.
    #[test]
    fn the_small_solve_gives_the_general_kernels_bits() {
        let mut rng = SplitMix64::new(5);
        for n in 1..=10 {
            for delta in [1e-9, 1e-2, 1.0] {
                let b: Vec<f64> = (0..n * n).map(|_| 2.0 * rng.next_f64() - 1.0).collect();
                let mut a = vec![0.0; n * n];
                for i in 0..n {
                    for k in 0..n {
                        a[i * n + k] = (0..n).map(|r| b[i * n + r] * b[k * n + r]).sum::<f64>()
                            + if i == k { delta } else { 0.0 };
                    }
                }
                let rhs: Vec<f64> = (0..n).map(|_| rng.next_f64() - 0.5).collect();
                let (mut l, mut x1) = (vec![0.0; n * n], rhs.clone());
                let (mut a2, mut x2) = (a.clone(), rhs);
                assert!(cholesky_solve_small(
                    |i, k| a[i * n + k],
                    &mut l,
                    n,
                    &mut x1
                ));
                assert_eq!(cholesky_solve_lanes(&mut a2, n, &mut x2, 0.0), 0);
                assert_eq!(x1, x2, "n {n}, δ {delta}");
                // A negative entry on the diagonal: not positive definite.
                let mut bad = vec![0.0; n * n];
                for i in 0..n {
                    bad[i * n + i] = if i == n / 2 { -1.0 } else { 1.0 };
                }
                let (mut bad2, mut y1, mut y2) = (bad.clone(), x1.clone(), x1);
                assert!(!cholesky_solve_small(
                    |i, k| bad[i * n + k],
                    &mut l,
                    n,
                    &mut y1
                ));
                assert_ne!(cholesky_solve_lanes(&mut bad2, n, &mut y2, 0.0), 0);
            }
        }
    }
}
