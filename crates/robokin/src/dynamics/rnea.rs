//! The recursive Newton–Euler algorithm in base coordinates.

use super::{add6, axpy6, cross_force, cross_motion, dot6, join, Dynamics, Vec6, Workspace};
use crate::spatial::{add, cross, Vec3};

impl Dynamics<'_> {
    /// `τ = D q̈ + C q̇ + g + τ_f + Jᵀ F` into `out[..n]`: the joint torques (forces, for
    /// prismatic joints) that produce `q̈` at `(q, q̇)` under `gravity` while the tool exerts
    /// `wrench = [f; m]` (base coordinates, at the tool origin) on the environment.
    #[allow(clippy::too_many_arguments)]
    pub fn inverse_dynamics(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        gravity: Vec3,
        wrench: Option<&[f64; 6]>,
        out: &mut [f64],
    ) {
        self.rnea(ws, q, Some(qd), Some(qdd), gravity, wrench, out);
    }

    /// `g(q)`: the torques that hold the arm still under `gravity`, into `out[..n]`.
    pub fn gravity_torque(&self, ws: &mut Workspace, q: &[f64], gravity: Vec3, out: &mut [f64]) {
        self.rnea(ws, q, None, None, gravity, None, out);
    }

    /// RNEA with `q̇ = 0` and/or `q̈ = 0` where `None`: the forward pass carries velocities
    /// and accelerations (the base accelerating by `−gravity` stands for gravity), the
    /// backward pass sums the links' forces `I a + v ×* I v` from the tip.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn rnea(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        qd: Option<&[f64]>,
        qdd: Option<&[f64]>,
        gravity: Vec3,
        wrench: Option<&[f64; 6]>,
        out: &mut [f64],
    ) {
        let n = self.n();
        let tool = self.sweep(ws, q, qd);
        let mut a: Vec6 = join([0.0; 3], [-gravity[0], -gravity[1], -gravity[2]]);
        for i in 0..n {
            let s = &ws.axis[i];
            if let Some(qdd) = qdd {
                a = axpy6(&a, qdd[i], s);
            }
            if let Some(qd) = qd {
                a = axpy6(&a, qd[i], &cross_motion(&ws.vel[i], s));
            }
            let inertia = &ws.inertia[i];
            let mut f = inertia.apply(&a);
            if qd.is_some() {
                let v = &ws.vel[i];
                f = add6(&f, &cross_force(v, &inertia.apply(v)));
            }
            ws.force[i] = f;
        }
        let mut f: Vec6 = match wrench {
            Some(w) => {
                let p = tool.compose(self.chain.last_step()).p;
                let (lin, ang) = ([w[0], w[1], w[2]], [w[3], w[4], w[5]]);
                join(add(ang, cross(p, lin)), lin)
            }
            None => [0.0; 6],
        };
        for i in (0..n).rev() {
            f = add6(&f, &ws.force[i]);
            let mut tau = dot6(&ws.axis[i], &f);
            if let Some(qdd) = qdd {
                tau += self.bodies[i].armature * qdd[i];
            }
            if let Some(qd) = qd {
                tau += self.friction(i, qd[i]);
            }
            out[i] = tau;
        }
    }
}
