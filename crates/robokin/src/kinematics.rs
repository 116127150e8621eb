//! Forward kinematics and Jacobians on the chain form.
//!
//! Jacobian rows are `[v; ω]`. In the base frame, column `i` of a revolute joint is
//! `[z_i × (p − o_i); z_i]` and of a prismatic joint `[z_i; 0]`, with `z_i`, `o_i` joint `i`'s
//! axis and a point on it, `p` the tool origin. The tool-frame Jacobian is the same twist in
//! tool coordinates. Nothing here allocates.

use crate::batch::Rows;
use crate::lanes::Real;
use crate::model::{Chain, JointKind};
use crate::spatial::{add, cross, dot, scale, sub, Transform, Vec3};

/// Where a Jacobian (or a twist, or a wrench) is expressed. Both frames refer the linear part
/// to the tool origin; they differ in the axes the components are taken along.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Frame {
    /// Reference point the tool origin, axes the base's (Pinocchio's `LOCAL_WORLD_ALIGNED`):
    /// `v` is the velocity of the tool origin, `ω` the angular velocity, both in base
    /// coordinates.
    Base,
    /// Reference point the tool origin, axes the tool's (Pinocchio's `LOCAL`): the same twist
    /// as [`Frame::Base`] in tool coordinates, `[Rᵀ v; Rᵀ ω]` with `R` the tool's rotation.
    Tool,
}

#[inline]
fn check_len(chain: &Chain, q: &[f64]) {
    assert_eq!(q.len(), chain.n(), "q must have one value per joint");
}

/// Base to tool transform. Panics if `q.len() != chain.n()`.
/// # Examples
///
/// A planar 2R arm, links of length 1 along x (the setup lines are hidden):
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
/// use robokin::kinematics::fk;
///
/// let t = fk(&chain, &[0.0, std::f64::consts::FRAC_PI_2]);
/// assert!((t.p[0] - 1.0).abs() < 1e-12 && (t.p[1] - 1.0).abs() < 1e-12);
/// ```
#[inline]
pub fn fk(chain: &Chain, q: &[f64]) -> Transform {
    check_len(chain, q);
    fk_lanes(chain, q)
}

/// [`fk`] on `R`'s lanes (`q.len() == chain.n()`, unchecked).
#[inline(always)]
pub(crate) fn fk_lanes<R: Real>(chain: &Chain, q: &[R]) -> Transform<R> {
    chain
        .last_frame(q)
        .compose(&Transform::splat(chain.tip_to_tool()))
}

/// The link frames `H_0^0 … H_0^n` (base, then each joint's link frame, without the tool),
/// written row-major into `out[..16 (n + 1)]`.
/// # Examples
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
/// use robokin::kinematics::fk_all_into;
///
/// let mut frames = [0.0; 48];
/// fk_all_into(&chain, &[0.0, 0.0], &mut frames);
/// // Frame 1 sits at the end of link 1: translation (1, 0, 0), row-major entries 3, 7, 11.
/// assert_eq!([frames[16 + 3], frames[16 + 7], frames[16 + 11]], [1.0, 0.0, 0.0]);
/// assert_eq!(frames[32 + 3], 2.0);
/// ```
pub fn fk_all_into(chain: &Chain, q: &[f64], out: &mut [f64]) {
    check_len(chain, q);
    fk_all_lanes(chain, q, out);
}

/// [`fk_all_into`] on `R`'s lanes (`q.len() == chain.n()`, unchecked).
#[inline(always)]
pub(crate) fn fk_all_lanes<R: Real>(chain: &Chain, q: &[R], out: &mut [R]) {
    let mut t = Transform::splat(chain.base());
    t.write_rows(&mut out[..16]);
    for (i, &qi) in q.iter().enumerate() {
        t = chain.joint_to_base(i, &t, qi);
        t.compose(&Transform::splat(&chain.joints()[i].link))
            .write_rows(&mut out[16 * (i + 1)..16 * (i + 2)]);
    }
}

/// The 6 × n Jacobian, row-major into `out[..6 n]`; returns the tool pose on the way.
/// # Examples
///
/// A planar 2R arm, links of length 1 along x (the setup lines are hidden): at `q = (0, π/2)` the tool is at `(1, 1)`, so joint 1 moves it along `z × (1, 1, 0)
/// = (−1, 1, 0)` and joint 2 along `z × (0, 1, 0) = (−1, 0, 0)`.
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
/// use robokin::kinematics::jacobian_into;
/// use robokin::Frame;
///
/// let mut j = [0.0; 12]; // 6 × 2, rows [v; ω]
/// jacobian_into(&chain, &[0.0, std::f64::consts::FRAC_PI_2], Frame::Base, &mut j);
/// let column = |c: usize| [j[c], j[2 + c], j[4 + c], j[6 + c], j[8 + c], j[10 + c]];
/// let near = |a: [f64; 6], b: [f64; 6]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
/// assert!(near(column(0), [-1.0, 1.0, 0.0, 0.0, 0.0, 1.0]));
/// assert!(near(column(1), [-1.0, 0.0, 0.0, 0.0, 0.0, 1.0]));
/// ```
#[inline]
pub fn jacobian_into(chain: &Chain, q: &[f64], frame: Frame, out: &mut [f64]) -> Transform {
    check_len(chain, q);
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, just checked.
        return unsafe { jacobian_avx2(chain, q, frame, out) };
    }
    jacobian_lanes(chain, q, frame, out)
}

/// [`jacobian_into`] compiled for AVX2: the same code and arithmetic (no fused multiply–add),
/// so the same bits, in the three-operand encoding without SSE2's register copies (for the
/// UR5 15 % fewer instructions, 12 % less time a call from Python).
///
/// # Safety
/// Only on a processor with AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn jacobian_avx2(chain: &Chain, q: &[f64], frame: Frame, out: &mut [f64]) -> Transform {
    jacobian_lanes(chain, q, frame, out)
}

/// [`jacobian_into`] on `R`'s lanes (`q.len() == chain.n()`, unchecked).
#[inline(always)]
pub(crate) fn jacobian_lanes<R: Real>(
    chain: &Chain,
    q: &[R],
    frame: Frame,
    out: &mut [R],
) -> Transform<R> {
    let tool = joint_axes_lanes(chain, q, out);
    jacobian_columns_lanes(chain, &tool, frame, out);
    tool
}

/// The six rows of a 6 × n matrix, row-major in `out[..6 n]`, as slices of length `n`:
/// indexing them by a joint index needs no bounds checks.
#[inline(always)]
fn six_rows<R>(out: &mut [R], n: usize) -> [&mut [R]; 6] {
    let (v, w) = out[..6 * n].split_at_mut(3 * n);
    let (vx, rest) = v.split_at_mut(n);
    let (vy, vz) = rest.split_at_mut(n);
    let (wx, rest) = w.split_at_mut(n);
    let (wy, wz) = rest.split_at_mut(n);
    [vx, vy, vz, wx, wy, wz]
}

/// The first pass of [`jacobian_into`]: each joint's origin `o_i` (rows 0–2 of its column)
/// and axis `z_i` (rows 3–5) in the base frame, parked in `out[..6 n]` until the tool point
/// is known; returns the tool pose (the bits of [`fk`]). [`jacobian_columns`] then makes the
/// Jacobian of them: a search that needs the pose of every trial and the Jacobian of the
/// trials it takes calls the second only for those (inlined into its AVX2 copy).
#[inline(always)]
pub(crate) fn joint_axes_into(chain: &Chain, q: &[f64], out: &mut [f64]) -> Transform {
    check_len(chain, q);
    joint_axes_lanes(chain, q, out)
}

/// [`joint_axes_into`] on `R`'s lanes (`q.len() == chain.n()`, unchecked).
#[inline(always)]
fn joint_axes_lanes<R: Real>(chain: &Chain, q: &[R], out: &mut [R]) -> Transform<R> {
    let n = chain.n();
    let [vx, vy, vz, wx, wy, wz] = six_rows(out, n);
    let mut t = Transform::splat(chain.base());
    for i in 0..n {
        t = chain.joint_to_base(i, &t, q[i]);
        let z = t.z_axis();
        (vx[i], vy[i], vz[i]) = (t.p[0], t.p[1], t.p[2]);
        (wx[i], wy[i], wz[i]) = (z[0], z[1], z[2]);
    }
    t.compose(&Transform::splat(chain.tip_to_tool()))
}

/// The second pass of [`jacobian_into`]: the joints' origins and axes that
/// [`joint_axes_into`] left in `out[..6 n]` turned in place into the Jacobian's columns in
/// `frame`, `tool` the tool pose it returned: the bits of [`jacobian_into`].
#[inline]
pub(crate) fn jacobian_columns(chain: &Chain, tool: &Transform, frame: Frame, out: &mut [f64]) {
    jacobian_columns_lanes(chain, tool, frame, out);
}

/// [`jacobian_columns`] on `R`'s lanes.
#[inline(always)]
fn jacobian_columns_lanes<R: Real>(
    chain: &Chain,
    tool: &Transform<R>,
    frame: Frame,
    out: &mut [R],
) {
    let n = chain.n();
    let [vx, vy, vz, wx, wy, wz] = six_rows(out, n);
    let p = tool.p;
    for (i, joint) in chain.joints().iter().enumerate().take(n) {
        let o = [vx[i], vy[i], vz[i]];
        let z = [wx[i], wy[i], wz[i]];
        let (mut lin, mut ang) = match joint.kind {
            JointKind::Revolute => (cross(z, sub(p, o)), z),
            JointKind::Prismatic => (z, [R::zero(); 3]),
        };
        if frame == Frame::Tool {
            lin = tool.rotate_inv(lin);
            ang = tool.rotate_inv(ang);
        }
        (vx[i], vy[i], vz[i]) = (lin[0], lin[1], lin[2]);
        (wx[i], wy[i], wz[i]) = (ang[0], ang[1], ang[2]);
    }
}

/// The tool twist `[v; ω] = J q̇` in one pass, without forming `J`:
/// `v = ω × p − Σ_R (z_i × o_i) q̇_i + Σ_P z_i q̇_i`, `ω = Σ_R z_i q̇_i`.
/// # Examples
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
/// use robokin::kinematics::ee_velocity;
/// use robokin::Frame;
///
/// // Joint 1 turning at 1 rad/s, the arm stretched along x: the tip (2, 0) moves at (0, 2).
/// let twist = ee_velocity(&chain, &[0.0, 0.0], &[1.0, 0.0], Frame::Base);
/// assert_eq!(twist, [0.0, 2.0, 0.0, 0.0, 0.0, 1.0]);
/// ```
pub fn ee_velocity(chain: &Chain, q: &[f64], qd: &[f64], frame: Frame) -> [f64; 6] {
    check_len(chain, q);
    check_len(chain, qd);
    let mut t = *chain.base();
    let (mut w, mut zxo, mut vp): (Vec3, Vec3, Vec3) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    for (i, (&qi, &qdi)) in q.iter().zip(qd).enumerate() {
        t = chain.joint_to_base(i, &t, qi);
        let z = t.z_axis();
        match chain.joints()[i].kind {
            JointKind::Revolute => {
                w = add(w, scale(z, qdi));
                zxo = add(zxo, scale(cross(z, t.p), qdi));
            }
            JointKind::Prismatic => vp = add(vp, scale(z, qdi)),
        }
    }
    let tool = t.compose(chain.tip_to_tool());
    let mut v = add(sub(cross(w, tool.p), zxo), vp);
    if frame == Frame::Tool {
        v = tool.rotate_inv(v);
        w = tool.rotate_inv(w);
    }
    [v[0], v[1], v[2], w[0], w[1], w[2]]
}

/// Joint torques `τ = Jᵀ F` balancing a wrench `F = [f; m]` applied at the tool origin,
/// written into `out[..n]`. For a revolute joint `τ_i = z_i · ((p − o_i) × f + m)`.
pub fn joint_torques_into(
    chain: &Chain,
    q: &[f64],
    wrench: &[f64; 6],
    frame: Frame,
    out: &mut [f64],
) {
    let tool = fk(chain, q);
    let (mut f, mut m): (Vec3, Vec3) = (
        [wrench[0], wrench[1], wrench[2]],
        [wrench[3], wrench[4], wrench[5]],
    );
    if frame == Frame::Tool {
        f = tool.rotate(f);
        m = tool.rotate(m);
    }
    let mut t = *chain.base();
    for (i, &qi) in q.iter().enumerate() {
        t = chain.joint_to_base(i, &t, qi);
        let z = t.z_axis();
        out[i] = match chain.joints()[i].kind {
            JointKind::Revolute => dot(z, add(cross(sub(tool.p, t.p), f), m)),
            JointKind::Prismatic => dot(z, f),
        };
    }
}

/// The batches: four configurations at a time in SIMD lanes by the lane driver
/// ([`crate::lane_batch`]), in parallel for large batches; each configuration gets the bits of
/// the single call.
mod batched {
    use super::{fk_all_lanes, fk_lanes, jacobian_lanes, Frame};
    use crate::batch::Rows;
    use crate::lane_batch::{run_batch, LaneKernel};
    use crate::lanes::Real;
    use crate::model::Chain;

    /// What a kinematics kernel computes of one configuration.
    #[derive(Clone, Copy)]
    pub(super) enum What {
        Fk,
        FkAll,
        Jacobian(Frame),
    }

    pub(super) struct Kinematics<'a> {
        pub(super) chain: &'a Chain,
        pub(super) what: What,
    }

    impl LaneKernel for Kinematics<'_> {
        type Ws<R: Real> = ();

        fn workspace<R: Real>(&self) {}

        #[inline(always)]
        fn run<R: Real>(&self, _: &mut (), q: &[R], out: &mut [R]) -> u32 {
            let q = &q[..self.chain.n()];
            match self.what {
                What::Fk => fk_lanes(self.chain, q).write_rows(out),
                What::FkAll => fk_all_lanes(self.chain, q, out),
                What::Jacobian(frame) => {
                    jacobian_lanes(self.chain, q, frame, out);
                }
            }
            0
        }
    }

    /// Runs `what` over the configurations of `q` (`n` values each) into `out`.
    pub(super) fn run(chain: &Chain, what: What, q: Rows<'_>, out: &mut [f64]) {
        let n = chain.n();
        let stride = match what {
            What::Fk => 16,
            What::FkAll => 16 * (n + 1),
            What::Jacobian(_) => 6 * n,
        };
        let count = out.len() / stride;
        assert!(
            q.holds(count, n) && out.len() == count * stride,
            "q must hold n values and out {stride} per configuration"
        );
        run_batch(Kinematics { chain, what }, &[(q, n)], out, stride);
    }

    #[cfg(test)]
    mod tests {
        use super::*;
        use crate::lane_batch::three_joint_chain;
        use crate::model::quarter_turn_chain;
        use crate::Transform;

        /// The lane driver's three-joint chain and the chain with every kind of quarter turn,
        /// both with a base and a tool.
        fn test_chains() -> [Chain; 2] {
            let tool = Transform::rot_x(0.4).compose(&Transform::translation([0.1, 0.0, 0.2]));
            [
                three_joint_chain(tool.inverse(), tool),
                quarter_turn_chain(tool.inverse(), tool),
            ]
        }

        /// Both copies of a group (baseline and AVX2) give the bits of single configurations.
        #[test]
        fn both_copies_of_a_group_equal_single_configurations() {
            for chain in &test_chains() {
                let n = chain.n();
                let q: Vec<f64> = (0..4 * n).map(|i| (i as f64 * 0.77).sin() * 2.0).collect();
                for (what, stride) in [
                    (What::Fk, 16),
                    (What::FkAll, 16 * (n + 1)),
                    (What::Jacobian(Frame::Base), 6 * n),
                    (What::Jacobian(Frame::Tool), 6 * n),
                ] {
                    let kernel = Kinematics { chain, what };
                    crate::lane_batch::check_copies(kernel, &[(q[..].into(), n)], stride);
                }
            }
        }

        /// The single call's AVX2 copy ([`super::super::jacobian_into`] on a processor with
        /// AVX2) gives the baseline copy's bits.
        #[test]
        fn both_copies_of_a_single_jacobian_agree() {
            for chain in &test_chains() {
                let n = chain.n();
                for k in 0..50 {
                    let q: Vec<f64> = (0..n)
                        .map(|i| ((k * n + i) as f64 * 0.77).sin() * 3.0)
                        .collect();
                    for frame in [Frame::Base, Frame::Tool] {
                        let (mut one, mut base) = (vec![0.0; 6 * n], vec![0.0; 6 * n]);
                        let t = super::super::jacobian_into(chain, &q, frame, &mut one);
                        let tb = jacobian_lanes(chain, &q, frame, &mut base);
                        let (mut pose, mut pose_base) = ([0.0; 16], [0.0; 16]);
                        t.write_rows(&mut pose);
                        tb.write_rows(&mut pose_base);
                        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                        assert_eq!(bits(&one), bits(&base));
                        assert_eq!(bits(&pose), bits(&pose_base));
                    }
                }
            }
        }
    }
}

/// [`fk`] of every configuration of `q` (`n` values each: a slice, or [`Rows`] strided or
/// broadcast), row-major 4 × 4 into `out` (16 values each), in SIMD lanes and in parallel.
/// Panics if the lengths disagree.
///
/// # Examples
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
/// use robokin::kinematics::{fk, fk_batch};
///
/// // Five configurations of a planar 2R arm: a group of four in lanes, then one alone.
/// let q: Vec<f64> = (0..10).map(|i| 0.3 * i as f64).collect();
/// let mut out = vec![0.0; 5 * 16];
/// fk_batch(&chain, &q, &mut out);
/// let mut one = [0.0; 16];
/// fk(&chain, &q[8..10]).write_rows(&mut one);
/// assert_eq!(out[64..], one);
/// ```
pub fn fk_batch<'a>(chain: &Chain, q: impl Into<Rows<'a>>, out: &mut [f64]) {
    batched::run(chain, batched::What::Fk, q.into(), out);
}

/// [`fk_all_into`] of every configuration of `q` (`n` values each) into `out` (`16 (n + 1)`
/// values each), as [`fk_batch`].
pub fn fk_all_batch<'a>(chain: &Chain, q: impl Into<Rows<'a>>, out: &mut [f64]) {
    batched::run(chain, batched::What::FkAll, q.into(), out);
}

/// [`jacobian_into`] of every configuration of `q` (`n` values each) into `out` (`6 n` values
/// each, row-major), as [`fk_batch`].
pub fn jacobian_batch<'a>(chain: &Chain, q: impl Into<Rows<'a>>, frame: Frame, out: &mut [f64]) {
    batched::run(chain, batched::What::Jacobian(frame), q.into(), out);
}
