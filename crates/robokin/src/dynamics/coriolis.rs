//! The Coriolis matrix in the Christoffel form (Echeandia & Wensing, "Numerical methods to
//! compute the Coriolis matrix and Christoffel symbols for rigid-body systems", J. Comput.
//! Nonlinear Dynam. 16(9), 2021).

use super::{cross_force, cross_motion, dot6, mat6_zero, Dynamics, Mat6, Vec6, Workspace};

impl Dynamics<'_> {
    /// `C(q, q̇)` with `C_kj = Σ_i c_ijk q̇_i`, row-major into `out[..n²]`:
    /// `C_ij = S_iᵀ (I^c_m Ṡ_j + B^c_m S_j)`, `m = max(i, j)`, where `I^c_m` and `B^c_m` sum
    /// the links' `I_b` and `B(I_b, v_b)` from link `m` to the tip.
    pub fn coriolis_matrix(&self, ws: &mut Workspace, q: &[f64], qd: &[f64], out: &mut [f64]) {
        let n = self.n();
        self.sweep(ws, q, Some(qd));
        // B(I, v) column by column: B u = ½ (v ×* I u − I (v × u) + u ×* I v).
        for i in 0..n {
            let (inertia, v) = (&ws.inertia[i], &ws.vel[i]);
            let iv = inertia.apply(v);
            let mut b = mat6_zero();
            for k in 0..6 {
                let mut u = [0.0; 6];
                u[k] = 1.0;
                let col = super::add6(
                    &cross_force(v, &inertia.apply(&u)),
                    &super::axpy6(
                        &cross_force(&u, &iv),
                        -1.0,
                        &inertia.apply(&cross_motion(v, &u)),
                    ),
                );
                for (row, x) in b.iter_mut().zip(col) {
                    row[k] = 0.5 * x;
                }
            }
            ws.b[i] = b;
        }
        // Suffix sums of I and B; Ṡ_j = v_j × S_j parks in ws.force.
        for i in (0..n).rev() {
            if i + 1 < n {
                let next = ws.inertia[i + 1];
                ws.inertia[i].add_assign(&next);
                let nb = ws.b[i + 1];
                for (row, nrow) in ws.b[i].iter_mut().zip(&nb) {
                    for (x, y) in row.iter_mut().zip(nrow) {
                        *x += y;
                    }
                }
            }
            ws.force[i] = cross_motion(&ws.vel[i], &ws.axis[i]);
        }
        for m in 0..n {
            let (s, sd, ic, bc) = (&ws.axis[m], &ws.force[m], &ws.inertia[m], &ws.b[m]);
            // Row m left of and on the diagonal: S_mᵀ I^c_m Ṡ_j + (B^c_mᵀ S_m)ᵀ S_j.
            let p = ic.apply(s);
            let bts: Vec6 = std::array::from_fn(|k| (0..6).map(|r| bc[r][k] * s[r]).sum());
            for j in 0..=m {
                out[m * n + j] = dot6(&p, &ws.force[j]) + dot6(&bts, &ws.axis[j]);
            }
            // Column m above the diagonal: S_iᵀ (I^c_m Ṡ_m + B^c_m S_m).
            let r = super::add6(&ic.apply(sd), &mat6_apply(bc, s));
            for i in 0..m {
                out[i * n + m] = dot6(&ws.axis[i], &r);
            }
        }
    }
}

#[inline(always)]
fn mat6_apply(a: &Mat6, x: &Vec6) -> Vec6 {
    std::array::from_fn(|r| dot6(&a[r], x))
}
