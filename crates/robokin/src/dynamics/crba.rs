//! The composite rigid-body algorithm, and forward dynamics by Cholesky of its result.

use super::{dot6, Dynamics, Inertia, SingularMassMatrix, Workspace};
use crate::spatial::Vec3;

impl Dynamics<'_> {
    /// The joint-space mass matrix `D(q)` (rotor inertias on the diagonal), row-major into
    /// `out[..n²]`.
    pub fn mass_matrix(&self, ws: &mut Workspace, q: &[f64], out: &mut [f64]) {
        self.sweep(ws, q, None);
        self.composite_into(ws, out);
    }

    /// `D` from the axes and inertias of the last sweep; leaves the composite inertias in
    /// `ws.inertia`.
    pub(super) fn composite_into(&self, ws: &mut Workspace, out: &mut [f64]) {
        let n = self.n();
        let mut c = Inertia::default();
        for i in (0..n).rev() {
            c.add_assign(&ws.links[i].inertia);
            ws.links[i].inertia = c;
            let f = c.apply(&ws.links[i].axis);
            for j in 0..=i {
                let d = dot6(&ws.links[j].axis, &f);
                out[i * n + j] = d;
                out[j * n + i] = d;
            }
            out[i * n + i] += self.bodies[i].armature;
        }
    }

    /// `q̈ = D⁻¹ (τ − C q̇ − g − τ_f)` into `out[..n]`.
    pub fn forward_dynamics(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        gravity: Vec3,
        out: &mut [f64],
    ) -> Result<(), SingularMassMatrix> {
        let n = self.n();
        let mut bias = std::mem::take(&mut ws.vecn);
        self.rnea(ws, q, Some(qd), None, gravity, None, true, &mut bias);
        for ((o, t), b) in out[..n].iter_mut().zip(tau).zip(&bias) {
            *o = t - b;
        }
        ws.vecn = bias;
        let mut d = std::mem::take(&mut ws.mat);
        self.composite_into(ws, &mut d);
        let solved = cholesky_solve(&mut d, n, &mut out[..n]);
        ws.mat = d;
        solved
    }
}

/// Solves `A x = b` for symmetric positive definite `A` (row-major `n × n`, overwritten by its
/// Cholesky factor), `b` overwritten by `x`.
fn cholesky_solve(a: &mut [f64], n: usize, b: &mut [f64]) -> Result<(), SingularMassMatrix> {
    // The largest diagonal entry sets the scale below which a pivot counts as zero.
    let scale = (0..n).fold(0.0f64, |m, i| m.max(a[i * n + i]));
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if d.is_nan() || d <= 1e-14 * scale {
            return Err(SingularMassMatrix);
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[k * n + i] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    Ok(())
}
