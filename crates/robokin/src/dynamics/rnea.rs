//! The recursive Newton–Euler algorithm in base coordinates.

use super::{
    add6, axpy6, bottom, cross_motion, dot6, join, mat3_apply, top, Dynamics, Inertia, Vec6,
    Workspace,
};
use crate::model::JointKind;
use crate::spatial::{add, cross, scale, Vec3};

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
        self.rnea(ws, q, Some(qd), Some(qdd), gravity, wrench, false, out);
    }

    /// `g(q)`: the torques that hold the arm still under `gravity`, into `out[..n]`. Only the
    /// centres of mass are needed: link `b` needs the force `(−m_b c_b × g, −m_b g)`.
    pub fn gravity_torque(&self, ws: &mut Workspace, q: &[f64], gravity: Vec3, out: &mut [f64]) {
        let n = self.n();
        assert_eq!(q.len(), n, "q must have one value per joint");
        let mut t = *self.chain.base();
        for (i, b) in self.bodies.iter().enumerate() {
            t = self.chain.moved(i, &t, q[i]);
            let z = t.z_axis();
            ws.links[i].axis = match self.chain.joints()[i].kind {
                JointKind::Revolute => join(z, cross(t.p, z)),
                JointKind::Prismatic => join([0.0; 3], z),
            };
            let c = add(t.rotate(b.com), t.p);
            let mg = scale(gravity, -b.mass);
            ws.links[i].force = join(cross(c, mg), mg);
        }
        let mut f = [0.0; 6];
        for i in (0..n).rev() {
            f = add6(&f, &ws.links[i].force);
            out[i] = dot6(&ws.links[i].axis, &f);
        }
    }

    /// RNEA with `q̇ = 0` and/or `q̈ = 0` where `None`. The forward pass carries the spatial
    /// velocities and accelerations (the base accelerating by `−gravity` stands for gravity);
    /// each link's force is found from its centre of mass, Newton–Euler style, which costs half
    /// as much as forming its spatial inertia in base coordinates:
    /// `F = m a_c`, `a_c = a_o + ω̇ × c + ω × (v_o + ω × c)`, `n = R (I ω̇' + ω' × I ω') + c × F`
    /// (`ω' = Rᵀ ω` in the link's frame, where its inertia `I` is constant). The backward pass
    /// sums the forces from the tip. With `keep_inertias` the links' spatial inertias stay in
    /// the workspace for [`Dynamics::composite_into`], as after a sweep.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn rnea(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        qd: Option<&[f64]>,
        qdd: Option<&[f64]>,
        gravity: Vec3,
        wrench: Option<&[f64; 6]>,
        keep_inertias: bool,
        out: &mut [f64],
    ) {
        let n = self.n();
        assert!(
            q.len() == n && ws.joints() == n,
            "q and the workspace must fit the chain"
        );
        let mut t = *self.chain.base();
        let mut v: Vec6 = [0.0; 6];
        let mut a: Vec6 = join([0.0; 3], [-gravity[0], -gravity[1], -gravity[2]]);
        for (i, b) in self.bodies.iter().enumerate() {
            t = self.chain.moved(i, &t, q[i]);
            let z = t.z_axis();
            let s = match self.chain.joints()[i].kind {
                JointKind::Revolute => join(z, cross(t.p, z)),
                JointKind::Prismatic => join([0.0; 3], z),
            };
            if let Some(qdd) = qdd {
                a = axpy6(&a, qdd[i], &s);
            }
            if let Some(qd) = qd {
                v = axpy6(&v, qd[i], &s);
                a = axpy6(&a, qd[i], &cross_motion(&v, &s));
            }
            let c = add(t.rotate(b.com), t.p);
            let (w, wd) = (top(&v), top(&a));
            let vc = add(bottom(&v), cross(w, c));
            let ac = add(add(bottom(&a), cross(wd, c)), cross(w, vc));
            let f = scale(ac, b.mass);
            let (wl, al) = (t.rotate_inv(w), t.rotate_inv(wd));
            let (iw, ia) = (mat3_apply(&b.inertia, wl), mat3_apply(&b.inertia, al));
            let nc = t.rotate(add(ia, cross(wl, iw)));
            let l = &mut ws.links[i];
            l.axis = s;
            l.force = join(add(nc, cross(c, f)), f);
            if keep_inertias {
                l.inertia = Inertia::of(b, &t);
            }
        }
        let tool = t;
        let mut f: Vec6 = match wrench {
            Some(w) => {
                let p = tool.compose(self.chain.last_step()).p;
                let (lin, ang) = ([w[0], w[1], w[2]], [w[3], w[4], w[5]]);
                join(add(ang, cross(p, lin)), lin)
            }
            None => [0.0; 6],
        };
        for i in (0..n).rev() {
            f = add6(&f, &ws.links[i].force);
            let mut tau = dot6(&ws.links[i].axis, &f);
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
