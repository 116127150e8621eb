//! The composite rigid-body algorithm, and forward dynamics by Cholesky of its result.

use super::{dot6, Dynamics, Inertia, SingularMassMatrix, Workspace};
use crate::linalg::cholesky_solve;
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
        // The largest diagonal entry sets the scale below which a pivot counts as zero.
        let scale = (0..n).fold(0.0f64, |m, i| m.max(d[i * n + i]));
        let solved = cholesky_solve(&mut d, n, &mut out[..n], 1e-14 * scale);
        ws.mat = d;
        if solved {
            Ok(())
        } else {
            Err(SingularMassMatrix)
        }
    }
}
