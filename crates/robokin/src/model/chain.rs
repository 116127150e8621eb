use super::inertial::{about_point, rotate_inertia, Body, LinkInertia};
use super::JointToParent;
use super::ModelError;
use crate::lanes::{splat, Real};
use crate::spatial::{with_turn, CosSin, FixedTurn, Transform, Turn, Vec3, RIGID_TOL};

/// How a joint moves along its local z axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about z by `q + offset`.
    Revolute,
    /// Translation along z by `q + offset`.
    Prismatic,
}

impl JointKind {
    /// `'R'` or `'P'`.
    pub fn letter(self) -> char {
        match self {
            JointKind::Revolute => 'R',
            JointKind::Prismatic => 'P',
        }
    }
}

/// One joint of the chain form: a fixed `placement` (from link frame `i − 1`, or the base, to
/// this joint's frame before it moves) followed by a motion along/about that frame's z axis.
///
/// `link` maps the joint's moving frame to the user's link frame `i` (a standard-DH frame sits
/// at the far end of its link, a URDF child frame may have another orientation). The hot paths
/// never apply it: [`Chain::new`] folds it into the next joint's placement and the tool.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub kind: JointKind,
    pub placement: Transform,
    pub link: Transform,
    pub offset: f64,
    pub limits: Option<(f64, f64)>,
    pub name: String,
}

/// Where random values of a coordinate of `kind` with `limits` are drawn from: its limits
/// when both are finite and distinct, else [−π, π] (revolute) or [−1, 1] (prismatic).
pub fn sample_range(kind: JointKind, limits: Option<(f64, f64)>) -> (f64, f64) {
    match (limits, kind) {
        (Some((lo, hi)), _) if lo.is_finite() && hi.is_finite() && hi > lo => (lo, hi),
        (_, JointKind::Revolute) => (-std::f64::consts::PI, std::f64::consts::PI),
        (_, JointKind::Prismatic) => (-1.0, 1.0),
    }
}

impl Joint {
    /// Where random configurations of this joint are drawn from: its limits when both are
    /// finite and distinct, else [−π, π] (revolute) or [−1, 1] (prismatic).
    pub fn sample_range(&self) -> (f64, f64) {
        sample_range(self.kind, self.limits)
    }

    /// The same joint moving the other way: `M(−q + offset)` in place of `M(q + offset)`
    /// (the Robotics Toolbox's `flip`; the Kinova Jaco's joints need it). As
    /// `Rz(−φ) = Rx(π) Rz(φ) Rx(π)` and `Tz(−s) = Rx(π) Tz(s) Rx(π)`, it is the joint with
    /// `placement · Rx(π)`, offset `−offset` and `Rx(π) · link`: the chain form and every
    /// algorithm on it stay as they are, and the link frames (with their inertial data) do not
    /// move.
    pub fn flipped(self) -> Joint {
        let half_turn = Transform::rot_x(std::f64::consts::PI);
        Joint {
            placement: self.placement.compose(&half_turn),
            link: half_turn.compose(&self.link),
            offset: -self.offset,
            ..self
        }
    }

    /// A joint moving about (or along) an arbitrary unit `axis` of the frame `origin`, as a
    /// URDF joint does: the axis is rotated onto z and the rotation undone in `link`, so the
    /// child frame is `origin · Rot(axis, q)` exactly.
    pub fn about_axis(
        kind: JointKind,
        origin: Transform,
        axis: Vec3,
        offset: f64,
        limits: Option<(f64, f64)>,
        name: String,
    ) -> Result<Joint, ModelError> {
        // Scaled by the largest entry first, so that huge finite axes do not overflow.
        let big = axis.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if !big.is_finite() || big == 0.0 {
            return Err(ModelError::BadAxis { name, axis });
        }
        let axis = axis.map(|x| x / big);
        let align = Transform::align_z_to(crate::spatial::scale(
            axis,
            1.0 / crate::spatial::norm(axis),
        ));
        Ok(Joint {
            kind,
            placement: origin.compose(&align),
            link: align.inverse(),
            offset,
            limits,
            name,
        })
    }
}

/// Checks a joint's range `[lower, upper]` on its own, before a chain exists (the one check
/// of limits; [`Chain::new`] uses it too): `lower <= upper`, neither NaN, `lower < ∞` and
/// `upper > −∞` (infinite ends mean no limit on that side).
///
/// # Examples
///
/// ```
/// use robokin::model::{check_limits, ModelError};
///
/// assert!(check_limits(-1.0, 1.0).is_ok());
/// assert!(check_limits(f64::NEG_INFINITY, f64::INFINITY).is_ok());
/// let err = check_limits(1.0, 0.0).unwrap_err();
/// assert!(matches!(err, ModelError::Limits { lower, upper } if lower == 1.0 && upper == 0.0));
/// assert_eq!(
///     err.to_string(),
///     "qlim must satisfy lower <= upper (and lower < inf < upper), got (1.0, 0.0)"
/// );
/// assert!(check_limits(f64::NAN, 1.0).is_err() && check_limits(f64::INFINITY, f64::INFINITY).is_err());
/// ```
pub fn check_limits(lower: f64, upper: f64) -> Result<(), ModelError> {
    // Written so that a NaN fails every comparison.
    if lower <= upper && lower < f64::INFINITY && upper > f64::NEG_INFINITY {
        Ok(())
    } else {
        Err(ModelError::Limits { lower, upper })
    }
}

/// A fixed step between two joints. Most steps of DH arms are `Tx(a) Rx(α) Tz(d)`, which a
/// frame can be moved by with 40 % fewer operations than by a general transform, and most of
/// those have α ∈ {0, ±π/2} (to rounding), where `Rx(α)` only permutes two axes with a sign.
#[derive(Clone, Debug, PartialEq)]
enum Step {
    /// `Tx(a) Rx(α) Tz(d)`; `p = (a, −sin α · d, cos α · d)`, the step's origin.
    Dh {
        a: f64,
        alpha: FixedTurn,
        d: f64,
        p: Vec3,
    },
    General(Transform),
}

impl Step {
    /// Recognises `Tx(a) Rx(α) Tz(d)` (to rounding), α ∈ {0, ±π/2, π} exactly
    /// ([`FixedTurn::of`], to the same rounding); anything else stays general.
    fn new(t: Transform) -> Step {
        let r = &t.r;
        let tiny = 4.0 * f64::EPSILON;
        let rot_x = (r[0][0] - 1.0).abs() <= tiny
            && [r[0][1], r[0][2], r[1][0], r[2][0]]
                .iter()
                .all(|x| x.abs() <= tiny);
        if !rot_x {
            return Step::General(t);
        }
        let alpha = FixedTurn::of(r[1][1], r[2][1], tiny);
        let (ca, sa) = alpha.cos_sin();
        // Tx(a) Rx(α) Tz(d) has p = (a, −sin α · d, cos α · d).
        let d = -sa * t.p[1] + ca * t.p[2];
        let scale = 1.0 + t.p.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let fits = (r[1][2] + sa).abs() <= tiny
            && (r[2][2] - ca).abs() <= tiny
            && (t.p[1] + sa * d).abs() <= tiny * scale
            && (t.p[2] - ca * d).abs() <= tiny * scale;
        if fits {
            Step::Dh {
                a: t.p[0],
                alpha,
                d,
                p: [t.p[0], -sa * d, ca * d],
            }
        } else {
            Step::General(t)
        }
    }
}

/// The one chain form: `base · Π_i (placement_i · M_i(q_i) · link_i) · tool`.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    base: Transform,
    joints: Vec<Joint>,
    tool: Transform,
    /// `link_{i−1} · placement_i`: from joint `i − 1`'s moving frame to joint `i`'s.
    steps: Vec<Step>,
    /// `link_n · tool`: the tool frame in the last joint's moving frame.
    tip_to_tool: Transform,
    /// Each link's inertial data and drive as given (all empty for a kinematic model).
    inertias: Vec<LinkInertia>,
    /// The same in the moving frames, or which link lacks what the dynamics need.
    bodies: Result<Vec<Body>, ModelError>,
    /// The links whose inertia violates the triangle inequality, each with the inequality.
    inertia_warnings: Vec<String>,
}

impl Chain {
    /// Validates and builds a chain. `tool` maps the last link frame (or the base, for a chain
    /// without joints) to the tool frame.
    ///
    /// # Examples
    ///
    /// One revolute joint at the base and a tool 1 along the link's x axis:
    ///
    /// ```
    /// use robokin::kinematics::fk;
    /// use robokin::{Chain, Joint, JointKind, Transform};
    ///
    /// let joint = Joint {
    ///     kind: JointKind::Revolute,
    ///     placement: Transform::IDENTITY,
    ///     link: Transform::IDENTITY,
    ///     offset: 0.0,
    ///     limits: Some((-3.0, 3.0)),
    ///     name: "shoulder".into(),
    /// };
    /// let tool = Transform::translation([1.0, 0.0, 0.0]);
    /// let chain = Chain::new(Transform::IDENTITY, vec![joint], tool).unwrap();
    /// let p = fk(&chain, &[std::f64::consts::FRAC_PI_2]).p;
    /// assert!(p[0].abs() < 1e-12 && (p[1] - 1.0).abs() < 1e-12);
    /// ```
    pub fn new(base: Transform, joints: Vec<Joint>, tool: Transform) -> Result<Chain, ModelError> {
        base.check_rigid(RIGID_TOL).map_err(ModelError::Base)?;
        tool.check_rigid(RIGID_TOL).map_err(ModelError::Tool)?;
        for (i, j) in joints.iter().enumerate() {
            let (joint, name) = (i + 1, || j.name.clone());
            j.placement
                .check_rigid(RIGID_TOL)
                .map_err(|source| ModelError::Placement {
                    joint,
                    name: name(),
                    source,
                })?;
            j.link
                .check_rigid(RIGID_TOL)
                .map_err(|source| ModelError::LinkFrame {
                    joint,
                    name: name(),
                    source,
                })?;
            if !j.offset.is_finite() {
                return Err(ModelError::BadOffset {
                    joint,
                    name: name(),
                    offset: j.offset,
                });
            }
            if let Some((lower, upper)) = j.limits {
                check_limits(lower, upper).map_err(|_| ModelError::BadLimits {
                    joint,
                    name: name(),
                    lower,
                    upper,
                })?;
            }
        }
        let mut steps = Vec::with_capacity(joints.len());
        let mut prev_link = Transform::IDENTITY;
        for j in &joints {
            steps.push(Step::new(prev_link.compose(&j.placement)));
            prev_link = j.link;
        }
        let tip_to_tool = prev_link.compose(&tool);
        let inertias = vec![LinkInertia::default(); joints.len()];
        let mut chain = Chain {
            base,
            joints,
            tool,
            steps,
            tip_to_tool,
            inertias: Vec::new(),
            bodies: Ok(Vec::new()),
            inertia_warnings: Vec::new(),
        };
        chain.bodies = chain.bodies_of(&inertias);
        chain.inertias = inertias;
        Ok(chain)
    }

    /// The same chain with inertial data and drives, one per joint (validated: see
    /// [`LinkInertia::check`]; triangle-inequality violations are kept as
    /// [`Chain::inertia_warnings`]).
    pub fn with_inertias(mut self, inertias: Vec<LinkInertia>) -> Result<Chain, ModelError> {
        if inertias.len() != self.n() {
            return Err(ModelError::InertiaCount {
                given: inertias.len(),
                joints: self.n(),
            });
        }
        for (i, l) in inertias.iter().enumerate() {
            l.check().map_err(|source| ModelError::Inertia {
                link: i + 1,
                name: self.joints[i].name.clone(),
                source,
            })?;
        }
        self.inertia_warnings = (0..inertias.len())
            .filter_map(|i| {
                let w = inertias[i].triangle_violation()?;
                Some(format!("link {} ('{}'): {w}", i + 1, self.joints[i].name))
            })
            .collect();
        self.bodies = self.bodies_of(&inertias);
        self.inertias = inertias;
        Ok(self)
    }

    /// The same chain with joint `i` moving the other way where `flip[i]` is set
    /// ([`Joint::flipped`]), its inertial data kept.
    ///
    /// # Examples
    ///
    /// ```
    /// use robokin::kinematics::fk;
    /// use robokin::{Chain, Joint, JointKind, Transform};
    ///
    /// let joint = Joint {
    ///     kind: JointKind::Revolute,
    ///     placement: Transform::IDENTITY,
    ///     link: Transform::IDENTITY,
    ///     offset: 0.0,
    ///     limits: None,
    ///     name: "shoulder".into(),
    /// };
    /// let tool = Transform::translation([1.0, 0.0, 0.0]);
    /// let chain = Chain::new(Transform::IDENTITY, vec![joint], tool).unwrap();
    /// let flipped = chain.clone().with_flips(&[true]).unwrap();
    /// let (a, b) = (fk(&chain, &[-0.4]), fk(&flipped, &[0.4]));
    /// assert!((0..3).all(|k| (a.p[k] - b.p[k]).abs() < 1e-15));
    /// ```
    pub fn with_flips(self, flip: &[bool]) -> Result<Chain, ModelError> {
        if flip.len() != self.n() {
            return Err(ModelError::FlipCount {
                given: flip.len(),
                joints: self.n(),
            });
        }
        if !flip.contains(&true) {
            return Ok(self);
        }
        let joints = self
            .joints
            .into_iter()
            .zip(flip)
            .map(|(j, &f)| if f { j.flipped() } else { j })
            .collect();
        Chain::new(self.base, joints, self.tool)?.with_inertias(self.inertias)
    }

    /// Maps each link's data from the user's link frame into its joint's moving frame:
    /// `c' = L c`, `I' = R I Rᵀ` with `link_i = (R, p) = L`.
    fn bodies_of(&self, inertias: &[LinkInertia]) -> Result<Vec<Body>, ModelError> {
        let mut bodies = Vec::with_capacity(inertias.len());
        for (i, (l, j)) in inertias.iter().zip(&self.joints).enumerate() {
            let Some(mass) = l.mass else {
                return Err(ModelError::NoMass {
                    link: i + 1,
                    name: j.name.clone(),
                });
            };
            let Some(com) = l.com else {
                return Err(ModelError::NoCom {
                    link: i + 1,
                    name: j.name.clone(),
                });
            };
            let ic = l.inertia.unwrap_or([[0.0; 3]; 3]);
            let inertia = rotate_inertia(&j.link.r, &ic);
            let com = j.link.compose(&Transform::translation(com)).p;
            bodies.push(Body {
                mass,
                com,
                inertia,
                inertia_at_joint: about_point(&inertia, mass, com),
                armature: l.drive.reflected_inertia(),
                viscous: l.drive.viscous,
                coulomb: l.drive.coulomb,
                coulomb_minus: l.drive.coulomb_minus,
            });
        }
        Ok(bodies)
    }

    /// The links whose inertia is outside the triangle inequality (a model from the wild:
    /// it computes, but is no rigid body), each naming the link and the inequality.
    pub fn inertia_warnings(&self) -> &[String] {
        &self.inertia_warnings
    }

    /// The links' inertial data as given.
    pub fn inertias(&self) -> &[LinkInertia] {
        &self.inertias
    }

    /// The links in the moving frames, or an error naming the first link without enough data.
    pub fn bodies(&self) -> Result<&[Body], &ModelError> {
        self.bodies.as_deref()
    }

    /// The last joint's moving frame in the base at `q` (`q.len() == n`): the forward
    /// kinematics without the tool. A loop, not a fold: a closure left out of line would run
    /// the AVX2 copy's lane operations as calls (`crate::lanes::Avx4`, tests/test_codegen.py).
    #[inline(always)]
    pub(crate) fn last_frame<R: Real>(&self, q: &[R]) -> Transform<R> {
        let mut t = Transform::splat(self.base());
        for (i, &qi) in q.iter().enumerate() {
            t = self.joint_to_base(i, &t, qi);
        }
        t
    }

    /// Joint `i`'s moving frame in the base (Pinocchio's `oMi`), from joint `i − 1`'s moving
    /// frame in the base, `parent_to_base` (`chain.base()` for `i = 0`):
    /// `parent_to_base · joint_to_parent(i, q)`.
    #[inline(always)]
    pub fn joint_to_base<R: Real>(
        &self,
        i: usize,
        parent_to_base: &Transform<R>,
        q: R,
    ) -> Transform<R> {
        let j = &self.joints[i];
        let x = q + j.offset;
        let t = parent_to_base;
        if R::LANES == 1 {
            // On `f64`, the α branches meet after the DH step (aba 6,076 instructions a call
            // against 6,228 with the turn by θ in each branch, jacobian 1,491 against 1,538).
            let at = match &self.steps[i] {
                &Step::Dh { a, alpha, d, .. } => with_turn!(alpha, |turn| t.then_dh(a, turn, d)),
                Step::General(g) => t.compose(&Transform::splat(g)),
            };
            return match j.kind {
                JointKind::Revolute => at.then_rot_z(x),
                JointKind::Prismatic => at.then_trans_z(x),
            };
        }
        // On lanes, the joint's motion inside each α's branch: what leaves a branch is computed
        // there, so the branches do not end in register moves to meet (as the permuted columns
        // of a bare DH step did: fk-lanes 607 against 590). The same operations either way.
        match (&self.steps[i], j.kind) {
            (&Step::Dh { a, alpha, d, .. }, JointKind::Revolute) => {
                let (s, c) = Real::sin_cos(x);
                with_turn!(alpha, |turn| t
                    .then_dh(a, turn, d)
                    .then_turn_z(CosSin { c, s }))
            }
            (&Step::Dh { a, alpha, d, .. }, JointKind::Prismatic) => {
                with_turn!(alpha, |turn| t.then_dh(a, turn, d).then_trans_z(x))
            }
            (Step::General(g), JointKind::Revolute) => {
                t.compose(&Transform::splat(g)).then_rot_z(x)
            }
            (Step::General(g), JointKind::Prismatic) => {
                t.compose(&Transform::splat(g)).then_trans_z(x)
            }
        }
    }

    /// Joint `i`'s moving frame in joint `i − 1`'s moving frame (Pinocchio's `liMi`; for
    /// `i = 0`, in the frame that `chain.base()` places in the base): the factor
    /// [`Chain::joint_to_base`] multiplies by, for algorithms that work in each link's own
    /// frame.
    #[inline(always)]
    pub fn joint_to_parent<R: Real>(&self, i: usize, q: R) -> JointToParent<R> {
        let j = &self.joints[i];
        let x = q + j.offset;
        match (&self.steps[i], j.kind) {
            (&Step::Dh { alpha, p, .. }, JointKind::Revolute) => {
                let (s, c) = Real::sin_cos(x);
                JointToParent::Dh {
                    c,
                    s,
                    alpha,
                    p: splat(p),
                }
            }
            (&Step::Dh { a, alpha, d, .. }, JointKind::Prismatic) => {
                let (py, pz) = with_turn!(alpha, |turn| turn.turn_w(x + d));
                JointToParent::Dh {
                    c: R::splat(1.0),
                    s: R::zero(),
                    alpha,
                    p: [R::splat(a), py, pz],
                }
            }
            (Step::General(t), JointKind::Revolute) => {
                JointToParent::General(Transform::splat(t).then_rot_z(x))
            }
            (Step::General(t), JointKind::Prismatic) => {
                JointToParent::General(Transform::splat(t).then_trans_z(x))
            }
        }
    }

    /// Replaces joint `i`'s placement in place, without allocating (the free-joint solver of
    /// [`crate::ik::redundant`] moves the placement after a locked joint per value). The
    /// caller keeps `placement` rigid: it is a product of this chain's rigid transforms.
    pub(crate) fn set_placement(&mut self, i: usize, placement: Transform) {
        let prev_link = if i == 0 {
            Transform::IDENTITY
        } else {
            self.joints[i - 1].link
        };
        self.joints[i].placement = placement;
        self.steps[i] = Step::new(prev_link.compose(&placement));
    }

    /// The tool frame in the last joint's moving frame (in the base frame for a chain without
    /// joints): `fk(q) = joint_to_base(n − 1, …) · tip_to_tool()`.
    #[inline]
    pub fn tip_to_tool(&self) -> &Transform {
        &self.tip_to_tool
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.joints.len()
    }

    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    pub fn base(&self) -> &Transform {
        &self.base
    }

    pub fn tool(&self) -> &Transform {
        &self.tool
    }

    /// The joint letters, e.g. `"RRPR"`.
    pub fn joint_types(&self) -> String {
        self.joints.iter().map(|j| j.kind.letter()).collect()
    }
}

/// A chain for the lane tests whose DH steps take every turn of α: π/2, 0, −π/2, π and a
/// general 0.7 (modified DH, so that row i's α is joint i's step), revolute and prismatic.
#[cfg(test)]
pub(crate) fn quarter_turn_chain(base: Transform, tool: Transform) -> Chain {
    use crate::{chain_from_dh, Convention, DhRow};
    use std::f64::consts::{FRAC_PI_2, PI};
    let rows: Vec<DhRow> = [
        (JointKind::Revolute, FRAC_PI_2),
        (JointKind::Prismatic, 0.0),
        (JointKind::Revolute, -FRAC_PI_2),
        (JointKind::Revolute, PI),
        (JointKind::Prismatic, 0.7),
    ]
    .iter()
    .enumerate()
    .map(|(i, &(kind, alpha))| DhRow {
        kind: Some(kind),
        // (a prismatic joint's θ turns its frame after the step: a general step)
        theta: if kind == JointKind::Revolute {
            0.3
        } else {
            0.0
        },
        d: 0.2 - 0.05 * i as f64,
        a: 0.1 * i as f64,
        alpha,
        limits: None,
        name: String::new(),
    })
    .collect();
    chain_from_dh(&rows, Convention::Modified, base, tool).expect("a valid table")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{sub, FixedTurn};
    use std::f64::consts::{FRAC_PI_2, PI};

    /// A joint placed by `Tx(a) Rx(α) Tz(d)`, its link frame the identity.
    fn dh_joint(kind: JointKind, a: f64, alpha: f64, d: f64) -> Joint {
        let placement = Transform::translation([a, 0.0, 0.0])
            .compose(&Transform::rot_x(alpha))
            .compose(&Transform::translation([0.0, 0.0, d]));
        Joint {
            kind,
            placement,
            link: Transform::IDENTITY,
            offset: 0.1,
            limits: None,
            name: String::new(),
        }
    }

    fn chain_of(joints: Vec<Joint>) -> Chain {
        let base = Transform::rot_z(0.3).compose(&Transform::translation([0.1, -0.2, 0.3]));
        Chain::new(base, joints, Transform::translation([0.0, 0.0, 0.1])).unwrap()
    }

    #[test]
    fn quarter_turns_are_recognised_to_rounding_only() {
        let alphas = [FRAC_PI_2, 0.0, -FRAC_PI_2, PI, 0.3, FRAC_PI_2 + 1e-9];
        let joints = alphas
            .iter()
            .map(|&al| dh_joint(JointKind::Revolute, 0.4, al, 0.2))
            .collect();
        let chain = chain_of(joints);
        let kinds: Vec<FixedTurn> = chain
            .steps
            .iter()
            .map(|s| match s {
                Step::Dh { alpha, .. } => *alpha,
                Step::General(_) => panic!("every step is a DH step"),
            })
            .collect();
        assert_eq!(
            &kinds[..4],
            &[
                FixedTurn::Quarter,
                FixedTurn::Zero,
                FixedTurn::QuarterBack,
                FixedTurn::Half
            ]
        );
        // The lane tests' chain takes every kind of turn.
        let id = Transform::IDENTITY;
        let lanes: Vec<String> = quarter_turn_chain(id, id)
            .steps
            .iter()
            .map(|s| match s {
                Step::Dh { alpha, .. } => format!("{alpha:?}"),
                Step::General(_) => "General".into(),
            })
            .collect();
        assert_eq!(lanes[..4], ["Quarter", "Zero", "QuarterBack", "Half"]);
        assert!(lanes[4].starts_with("Other"), "{lanes:?}");
        // Other angles keep the cosine and sine as computed (today's bits).
        for (k, al) in kinds[4..].iter().zip(&alphas[4..]) {
            let r = Transform::rot_x(*al).r;
            assert_eq!(
                *k,
                FixedTurn::Other {
                    c: r[1][1],
                    s: r[2][1]
                }
            );
        }
        // The exact turn recovers the table's d exactly, and the origin is (a, −d, 0).
        match &chain.steps[0] {
            Step::Dh { a, d, p, .. } => {
                assert_eq!((*a, *d), (0.4, 0.2));
                assert_eq!(*p, [0.4, -0.2, 0.0]);
            }
            Step::General(_) => unreachable!(),
        }
    }

    /// Each step's fast form against the full products of its placement and motion, for
    /// every kind of α and both joint kinds.
    #[test]
    fn fast_steps_equal_the_full_products() {
        let alphas = [0.0, FRAC_PI_2, -FRAC_PI_2, PI, 0.7];
        let mut joints = Vec::new();
        for (k, &al) in alphas.iter().enumerate() {
            for kind in [JointKind::Revolute, JointKind::Prismatic] {
                joints.push(dh_joint(
                    kind,
                    0.3 - 0.1 * k as f64,
                    al,
                    0.05 * k as f64 - 0.1,
                ));
            }
        }
        let chain = chain_of(joints);
        let mut parent = *chain.base();
        for (i, j) in chain.joints().iter().enumerate() {
            let q = 0.37 * i as f64 - 1.3;
            let motion = match j.kind {
                JointKind::Revolute => Transform::rot_z(q + j.offset),
                JointKind::Prismatic => Transform::translation([0.0, 0.0, q + j.offset]),
            };
            let local = j.placement.compose(&motion);
            let full = parent.compose(&local);
            let fast = chain.joint_to_base(i, &parent, q);
            let near = |a: Vec3, b: Vec3| sub(a, b).iter().all(|x| x.abs() < 1e-14);
            assert!(near(fast.p, full.p), "joint {i}: {fast:?} {full:?}");
            for r in 0..3 {
                assert!(near(fast.r[r], full.r[r]), "joint {i}: {fast:?} {full:?}");
            }
            let x = chain.joint_to_parent(i, q);
            assert!(near(x.p(), local.p), "joint {i}");
            let v = [0.3, -1.1, 0.8];
            assert!(near(x.rotate(v), local.rotate(v)), "joint {i}");
            assert!(near(x.rotate_inv(v), local.rotate_inv(v)), "joint {i}");
            parent = fast;
        }
    }
}
