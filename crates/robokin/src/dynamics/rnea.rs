//! The recursive Newton–Euler algorithm in base coordinates.

use super::composite::{axis_dot, force_to_parent, motions_to_child, variant_copy};
use super::{mat3_apply, Dynamics, Force, Motion, Workspace};
use crate::lanes::{splat, splat3x3, Real};
use crate::model::JointKind;
use crate::spatial::{add, cross, scale, sub, Transform, Vec3};

impl Dynamics<'_> {
    /// `τ = D q̈ + C q̇ + g + τ_f + Jᵀ F` into `out[..n]`: the joint torques (forces, for
    /// prismatic joints) that produce `q̈` at `(q, q̇)` under `gravity` while the tool exerts
    /// `wrench = [f; m]` (base coordinates, at the tool origin) on the environment.
    ///
    /// The RNEA in each link's own moving frame (Featherstone's formulation), where its
    /// inertia is constant and the joint's motion is the unit z motion, so that nothing is
    /// rotated into the base. The forward pass carries the spatial velocity `(ω, v)` and
    /// acceleration `(ω̇, v̇)` from frame to frame (the base accelerating by `−gravity` stands
    /// for gravity); each link's force is found from its centre of mass `c`, Newton–Euler
    /// style, which is cheaper than applying its spatial inertia: `F = m a_c`,
    /// `a_c = v̇ + ω̇ × c + ω × (v + ω × c)`, `n = I ω̇ + ω × I ω + c × F`. The backward pass
    /// sums the forces ([`Force`]) from the tip, frame to frame.
    ///
    /// Generic over [`Real`]: on lanes, the same for several configurations at once.
    ///
    /// # Examples
    ///
    /// A planar 2R arm, links of length 1, a unit point mass at the end of each (setup hidden): stretched along x, starting joint 1 at 1 rad/s² takes
    /// `τ = D(0) (1, 0) = (5, 2)` (`D11 = m1 l1² + m2 (2 l1)²`, `D21 = m2 · 2 l1 · l2`).
    ///
    /// ```
    /// # use robokin::{chain_from_dh, Convention, DhRow, JointKind, Transform};
    /// # let row = |a: f64| DhRow {
    /// #     kind: Some(JointKind::Revolute),
    /// #     theta: 0.0,
    /// #     d: 0.0,
    /// #     a,
    /// #     alpha: 0.0,
    /// #     limits: None,
    /// #     name: String::new(),
    /// # };
    /// # let (rows, id) = ([row(1.0), row(1.0)], Transform::IDENTITY);
    /// # let chain = chain_from_dh(&rows, Convention::Standard, id, id).unwrap();
    /// # use robokin::dynamics::{Dynamics, Workspace};
    /// # use robokin::model::{Drive, LinkInertia};
    /// # let point = LinkInertia {
    /// #     mass: Some(1.0),
    /// #     com: Some([0.0; 3]),
    /// #     inertia: None,
    /// #     drive: Drive::default(),
    /// # };
    /// # let chain = chain.with_inertias(vec![point.clone(), point]).unwrap();
    /// # let dynamics = Dynamics::new(&chain).unwrap();
    /// # let mut ws: Workspace = Workspace::new(2);
    /// let mut tau = [0.0; 2];
    /// let (q, qd, qdd) = ([0.0, 0.0], [0.0, 0.0], [1.0, 0.0]);
    /// dynamics.inverse_dynamics(&mut ws, &q, &qd, &qdd, [0.0; 3], None, &mut tau);
    /// assert!((tau[0] - 5.0).abs() < 1e-12 && (tau[1] - 2.0).abs() < 1e-12);
    /// ```
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn inverse_dynamics<R: Real>(
        &self,
        ws: &mut Workspace<R>,
        q: &[R],
        qd: &[R],
        qdd: &[R],
        gravity: Vec3,
        wrench: Option<&[R; 6]>,
        out: &mut [R],
    ) {
        let n = self.n();
        assert!(
            q.len() == n && qd.len() == n && qdd.len() == n && ws.joints() == n,
            "q, q̇, q̈ and the workspace must fit the chain"
        );
        // Cut to n once: the loops' bounds checks fold away.
        let (joints, bodies, out) = (self.chain.joints(), &self.bodies[..n], &mut out[..n]);
        let (mut w, mut v, mut wd) = ([R::zero(); 3], [R::zero(); 3], [R::zero(); 3]);
        let mut vd = splat(self.chain.base().rotate_inv(scale(gravity, -1.0)));
        for (i, b) in bodies.iter().enumerate() {
            let x = self.chain.joint_to_parent(i, q[i]);
            // Into frame i: ω' = Rᵀ ω, v' = Rᵀ (v + ω × p).
            [(w, v), (wd, vd)] = motions_to_child(&x, [(w, v), (wd, vd)]);
            let prismatic = joints[i].kind == JointKind::Prismatic;
            // S q̈ and the velocity-product term v × S q̇, S the unit z motion: (ω × z, v × z) q̇
            // for a revolute joint, (0, ω × z) q̇ for a prismatic one.
            let u = qd[i];
            if prismatic {
                vd = add(vd, [u * w[1], -u * w[0], qdd[i]]);
                v[2] += u;
            } else {
                wd = add(wd, [u * w[1], -u * w[0], qdd[i]]);
                vd = add(vd, [u * v[1], -u * v[0], R::zero()]);
                w[2] += u;
            }
            // Newton at the centre of mass c: f = m a_c, a_c = v̇ + ω̇ × c + ω × (v + ω × c).
            let c = splat(b.com);
            let vc = add(v, cross(w, c));
            let ac = add(add(vd, cross(wd, c)), cross(w, vc));
            let f = scale(ac, R::splat(b.mass));
            // Euler about the frame's origin: n = I_c ω̇ + ω × I_c ω + c × f.
            let inertia = splat3x3(&b.inertia);
            let (iw, ia) = (mat3_apply(&inertia, w), mat3_apply(&inertia, wd));
            let l = &mut ws.links[i];
            // (On lanes only: on `f64` the plain copy of the enum is the cheaper, 3,506
            // instructions a scalar RNEA against 3,668.)
            l.to_parent = if R::LANES > 1 { variant_copy(&x) } else { x };
            l.force = Force::new(add(add(ia, cross(w, iw)), cross(c, f)), f);
        }
        let mut f = match wrench {
            Some(wr) if n > 0 => {
                // The wrench about the last moving frame's origin, in its coordinates.
                let t = self.chain.last_frame(q);
                let p = sub(
                    t.compose(&Transform::splat(self.chain.tip_to_tool())).p,
                    t.p,
                );
                let (lin, ang) = ([wr[0], wr[1], wr[2]], [wr[3], wr[4], wr[5]]);
                Force::new(t.rotate_inv(add(ang, cross(p, lin))), t.rotate_inv(lin))
            }
            _ => Force::default(),
        };
        for i in (0..n).rev() {
            let l = &ws.links[i];
            // F^c_i = F_i + X_{i+1}* F^c_{i+1}: link i and everything beyond it, in frame i.
            f += &l.force;
            // τ_i = S_iᵀ F^c_i + G² Jm q̈_i + τ_f, S_i the unit z motion.
            let along = axis_dot(joints[i].kind, &f);
            let b = &bodies[i];
            out[i] = along + qdd[i] * b.armature + self.friction(b, qd[i]);
            // Into frame i − 1: X_i* F^c_i (f' = R f, n' = R n + p × f').
            f = force_to_parent(&l.to_parent, &f);
        }
    }

    /// `g(q)`: the torques that hold the arm still under `gravity`, into `out[..n]`. Only the
    /// centres of mass are needed: link `b` needs the force `(−m_b c_b × g, −m_b g)`.
    ///
    /// # Examples
    ///
    /// A planar 2R arm, links of length 1, a unit point mass at the end of each (setup hidden): held stretched along x against gravity along −y:
    /// `g = (9.81 (1 + 2), 9.81 · 1)`.
    ///
    /// ```
    /// # use robokin::{chain_from_dh, Convention, DhRow, JointKind, Transform};
    /// # let row = |a: f64| DhRow {
    /// #     kind: Some(JointKind::Revolute),
    /// #     theta: 0.0,
    /// #     d: 0.0,
    /// #     a,
    /// #     alpha: 0.0,
    /// #     limits: None,
    /// #     name: String::new(),
    /// # };
    /// # let (rows, id) = ([row(1.0), row(1.0)], Transform::IDENTITY);
    /// # let chain = chain_from_dh(&rows, Convention::Standard, id, id).unwrap();
    /// # use robokin::dynamics::{Dynamics, Workspace};
    /// # use robokin::model::{Drive, LinkInertia};
    /// # let point = LinkInertia {
    /// #     mass: Some(1.0),
    /// #     com: Some([0.0; 3]),
    /// #     inertia: None,
    /// #     drive: Drive::default(),
    /// # };
    /// # let chain = chain.with_inertias(vec![point.clone(), point]).unwrap();
    /// # let dynamics = Dynamics::new(&chain).unwrap();
    /// # let mut ws: Workspace = Workspace::new(2);
    /// let mut g = [0.0; 2];
    /// dynamics.gravity_torque(&mut ws, &[0.0, 0.0], [0.0, -9.81, 0.0], &mut g);
    /// assert!((g[0] - 29.43).abs() < 1e-12 && (g[1] - 9.81).abs() < 1e-12);
    /// ```
    #[inline(always)]
    pub fn gravity_torque<R: Real>(
        &self,
        ws: &mut Workspace<R>,
        q: &[R],
        gravity: Vec3,
        out: &mut [R],
    ) {
        let n = self.n();
        assert_eq!(q.len(), n, "q must have one value per joint");
        let mut t = Transform::splat(self.chain.base());
        for (i, b) in self.bodies.iter().enumerate() {
            t = self.chain.joint_to_base(i, &t, q[i]);
            let z = t.z_axis();
            // S_i = (z_i, o_i × z_i) (revolute) or (0, z_i) (prismatic), in the base.
            ws.links[i].axis = match self.chain.joints()[i].kind {
                JointKind::Revolute => Motion::new(z, cross(t.p, z)),
                JointKind::Prismatic => Motion::new([R::zero(); 3], z),
            };
            // F_i = (c_i × (−m_i g), −m_i g), c_i the centre of mass in the base.
            let c = add(t.rotate(splat(b.com)), t.p);
            let mg = splat(scale(gravity, -b.mass));
            ws.links[i].force = Force::new(cross(c, mg), mg);
        }
        let mut f = Force::default();
        for i in (0..n).rev() {
            // g_i = S_iᵀ Σ_{b ≥ i} F_b.
            f += &ws.links[i].force;
            out[i] = f.dot(&ws.links[i].axis);
        }
    }
}
