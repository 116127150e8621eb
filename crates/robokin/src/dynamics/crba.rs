//! The composite rigid-body algorithm.

use super::composite::{axis_dot, force_to_parent, LocalInertia};
use super::{Dynamics, Inertia, Workspace};
use crate::lanes::Real;

impl Dynamics<'_> {
    /// The joint-space mass matrix `D(q)` (rotor inertias on the diagonal), row-major into
    /// `out[..n²]`.
    ///
    /// The CRBA in each joint's own moving frame (Featherstone's formulation), where a link's
    /// inertia is constant and a joint's motion `S_i` is the unit z motion: from the tip,
    /// `I^c_i = I_i + X_{i+1}ᵀ I^c_{i+1} X_{i+1}` (ten numbers, `LocalInertia::in_parent`),
    /// `F = I^c_i S_i`, `D_ii = S_iᵀ F`, then `F` moved down the chain frame by frame
    /// (`F ← X_{j+1}* F`), `D_ij = D_ji = S_jᵀ F` for `j < i`. Nothing is rotated into the
    /// base, and `D` does not depend on joint 1's value (nor on the base).
    ///
    /// # Examples
    ///
    /// A planar 2R arm, links of length 1, a unit point mass at the end of each (setup hidden): `D(q) = [[3 + 2 cos q2, 1 + cos q2], [1 + cos q2, 1]]`.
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
    /// let mut d = [0.0; 4];
    /// dynamics.mass_matrix(&mut ws, &[0.4, std::f64::consts::FRAC_PI_2], &mut d);
    /// let want = [3.0, 1.0, 1.0, 1.0];
    /// assert!(d.iter().zip(want).all(|(x, y)| (x - y).abs() < 1e-12), "{d:?}");
    /// ```
    #[inline(always)]
    pub fn mass_matrix<R: Real>(&self, ws: &mut Workspace<R>, q: &[R], out: &mut [R]) {
        let n = self.n();
        assert!(
            q.len() == n && ws.joints() == n,
            "q and the workspace must fit the chain"
        );
        // Cut to n once: the loops' bounds checks fold away.
        let (joints, bodies) = (&self.chain.joints()[..n], &self.bodies[..n]);
        let (out, links) = (&mut out[..n * n], &mut ws.links[..n]);
        for (i, l) in links.iter_mut().enumerate().skip(1) {
            l.to_parent = self.chain.joint_to_parent(i, q[i]);
        }
        let Some(last) = bodies.last() else {
            return;
        };
        let mut c = LocalInertia::of(last);
        // Joint 0's column and composite come after the loop, and each column's move into
        // frame 0 after its inner loop: there only `S_0ᵀ F` and `S_0ᵀ I^c_0 S_0` are used, and
        // the optimiser drops the rest of the move and of `I^c_0` (the same values: the
        // operations that are left are those of the full move).
        for i in (1..n).rev() {
            let mut f = c.along_axis(joints[i].kind);
            // D_ii = S_iᵀ I^c_i S_i + G_i² Jm_i (the rotor).
            out[i * n + i] = axis_dot(joints[i].kind, &f) + bodies[i].armature;
            for j in (1..i).rev() {
                // F in frame j, then D_ij = D_ji = S_jᵀ F.
                f = force_to_parent(&links[j + 1].to_parent, &f);
                let d = axis_dot(joints[j].kind, &f);
                out[i * n + j] = d;
                out[j * n + i] = d;
            }
            let d = axis_dot(joints[0].kind, &force_to_parent(&links[1].to_parent, &f));
            out[i * n] = d;
            out[i] = d;
            // I^c_{i−1} = I_{i−1} + X_iᵀ I^c_i X_i.
            c = c.in_parent(&links[i].to_parent);
            c.add_assign(&LocalInertia::of(&bodies[i - 1]));
        }
        out[0] = axis_dot(joints[0].kind, &c.along_axis(joints[0].kind)) + bodies[0].armature;
    }

    /// `D` from the axes and inertias of the last sweep, in base coordinates (the forward
    /// dynamics' path, which has them from its sweep); leaves the composite inertias in
    /// `ws.inertia`.
    #[inline(always)]
    pub(super) fn composite_into<R: Real>(&self, ws: &mut Workspace<R>, out: &mut [R]) {
        let n = self.n();
        let (out, links) = (&mut out[..n * n], &mut ws.links[..n]);
        let mut c = Inertia::default();
        for i in (0..n).rev() {
            // I^c_i = I_i + I^c_{i+1}.
            c.add_assign(&links[i].inertia);
            links[i].inertia = c;
            // F_i = I^c_i S_i, then D_ij = D_ji = S_jᵀ F_i for j ≤ i.
            let f = &c * &links[i].axis;
            for (j, l) in links[..=i].iter().enumerate() {
                let d = f.dot(&l.axis);
                out[i * n + j] = d;
                out[j * n + i] = d;
            }
            // D_ii += G_i² Jm_i (the rotor).
            out[i * n + i] = out[i * n + i] + self.bodies[i].armature;
        }
    }
}
