//! Analytic inverse kinematics: every solution of `fk(q) = T` for the arm families with a
//! closed form, found from the chain's geometry (which axes are parallel, which intersect),
//! never from a model's name.
//!
//! The chain is read in product-of-exponentials form: at `q = 0` each joint has a unit axis
//! `h_i` and a point `p_i` on it (base coordinates), and `fk(q) = e_1(q_1) ⋯ e_n(q_n) M` with
//! `e_i` the rotation about (translation along) that line and `M = fk(0)`. A target `T` gives
//! `G = T M⁻¹ = e_1 ⋯ e_n`; each family splits `G` into the canonical subproblems of
//! [`super::subproblems`] (Elias & Wen, IK-Geo):
//!
//! - **Cartesian** (only prismatic joints, at most three independent directions): a linear
//!   least-squares solve.
//! - **Planar / SCARA** (two or three revolute axes, all parallel, and at most one prismatic joint
//!   along them): the prismatic joint from the height, the summed angle from the orientation
//!   (SP1), the first two angles from a point on the last axis (SP3, SP1).
//! - **Spherical wrist** (six joints, the last three revolute axes through one point `c`): `G c`
//!   depends on the first three joints only; these come from SP3 + SP2 (axes 1, 2 intersect),
//!   a line–sphere intersection + SP2 (joint 3 prismatic), SP4 + SP3 + SP1 (axes 2, 3 or axes
//!   1, 2 parallel), SP5 (none of these); the wrist from SP4 (q5) and SP1 (q4, q6). Up to 8
//!   solutions. With other prismatic joints among the first three (the SCARA with a full
//!   wrist, the cylindrical and Cartesian arms, see [`Positioner`]): height equations
//!   (linear in the prismatic values), a line–sphere or line–quadric quadratic, SP1–SP3.
//! - **Three parallel axes** (six revolute joints, axes 2, 3, 4 parallel): with axes 5, 6
//!   intersecting (the UR family) q1 and q5 from SP4 each (the components along the parallel
//!   axes are invariant), else both from SP6; q6 and the summed angle from SP1, q2, q3 from
//!   SP3, SP1. Up to 8.
//! - **Waist** (four or five revolute joints: axis 1, then axes 2, 3, 4 parallel, then a
//!   roll): q1 from SP4 (the component along the parallel axes is invariant), the summed
//!   angle from the approach's pitch (SP1; 5R: the roll axis's direction, then q5 by SP1), q2,
//!   q3 from SP3, SP1. Up to 4 solutions, on position, pitch and roll; near the waist axis,
//!   where the position fixes q1 poorly, q1 from the target's yaw.
//! - **Reversed** ([`Order::Reversed`]): a 6R arm in neither family read from its first joint
//!   is read from its last (`fk(q)⁻¹` is the product of the joint motions in reverse order about
//!   the negated axes): a spherical wrist at the base (axes 1, 2, 3 through one point), three
//!   parallel axes 3, 4, 5.
//!
//! Arms with fewer than six joints are solved on the directions they control (planar 2R: the
//! position in the plane); [`Solutions::off_task`] says when `T` differs from every solution's
//! pose in the other directions.
//!
//! Geometry tolerances are relative: two unit axes are parallel when `‖h_i × h_j‖ ≤ 1e-9`,
//! two lines intersect when their distance is at most `1e-9 L`, `L` the largest distance of
//! an axis point or the tool from the base origin (1 if all are 0).
//!
//! Files: this one holds the public types, [`Analytic::solve`] and the collection of solutions;
//! `classify` reads the geometry and finds the family, `reversed` reads a 6R arm from its last
//! joint, `planar` solves the Cartesian, planar/SCARA and RRPR families, `spherical_wrist` the
//! spherical-wrist and 3R-wrist families, `positioning` the spherical-wrist arms positioned with
//! prismatic joints, `three_parallel` the three-parallel-axes family, `waist` the 4R and 5R arms
//! with a waist and three parallel axes, `refine` checks (and Newton-refines) a solution against
//! the pose, and `geometry` has the line and angle helpers they share.

mod classify;
mod general;
pub(crate) mod geometry;
mod planar;
mod positioning;
mod refine;
mod reversed;
mod spherical_wrist;
mod three_parallel;
mod waist;

use super::general6r::General6R;
use super::subproblems::{
    atan2, mat_mul, mat_mul_t, mat_t_mul, mat_t_vec, mat_vec, rot, rot_sin_cos, rotate,
    rotate_sin_cos, sp1, sp1_sin_cos, sp2, sp3, sp4, sp4_toward, sp5, sp6, Angle, Angles, Mat3,
    Sp3, Sp4, Turned,
};
use crate::errors::{ClosedFormError, ModelError};
use crate::kinematics::{fk, jacobian_into, Frame};
use crate::linalg::svd;
use crate::model::{Chain, JointKind};
use crate::spatial::{add, cross, dot, norm, scale, sin_cos, sub, Transform, Vec3};
pub(crate) use geometry::wrap;
use geometry::*;
use planar::Elbow;
pub use positioning::Positioner;
use std::f64::consts::{PI, TAU};
use three_parallel::ParallelAxes;

/// The most joints an analytic family has.
pub const MAX_JOINTS: usize = 6;
/// The most solutions of any family (the general 6R arm: 16).
pub const MAX_SOLUTIONS: usize = 16;

/// `‖h_i × h_j‖` at or below this: parallel axes.
pub const PARALLEL_TOL: f64 = 1e-9;
/// Line distance at or below this times the arm's length scale: intersecting axes.
pub const INTERSECT_TOL: f64 = 1e-9;
/// A reduced arm's pose residual at or below this (times the length scale for positions,
/// radians for orientations) counts as reproduced.
pub const RESIDUAL_TOL: f64 = 1e-9;
/// Solutions closer than this in every joint (radians, or times the length scale) are one.
pub const DUPLICATE_TOL: f64 = 1e-8;

/// A joint motion that does not change the pose at a singular solution; the returned
/// solution is one representative (the free angle 0, or the nearest value within the limits;
/// a waist arm's free q1, the point on its waist axis, takes the target's yaw instead).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Free {
    /// Joint `i` (0-based) does not move the tool.
    Joint(u8),
    /// Only `q_i + q_j` is fixed (wrist axes `i` and `j` aligned).
    Sum(u8, u8),
    /// Only `q_i − q_j` is fixed (the axes aligned but opposite).
    Difference(u8, u8),
    /// The joints of this bit mask move together in a one-parameter self-motion (the UR
    /// wrist axis 6 parallel to axes 2, 3, 4); the solution returned has q4 in the middle of
    /// the range that motion can reach.
    Coupled(u8),
}

/// One solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution {
    pub q: [f64; MAX_JOINTS],
    /// `false`: the least-squares nearest, not an exact solution (the pose is out of reach).
    pub exact: bool,
    /// Free joint motions at a singular pose (at most two: shoulder and wrist).
    pub free: [Option<Free>; 2],
}

/// The solutions of one pose.
#[derive(Clone, Copy, Debug)]
pub struct Solutions {
    pub sol: [Solution; MAX_SOLUTIONS],
    pub count: usize,
    /// Arms with fewer than six joints: the target differs from the solutions' pose in the
    /// directions the arm does not control.
    pub off_task: bool,
}

impl Default for Solutions {
    fn default() -> Self {
        Solutions {
            sol: [Solution {
                q: [0.0; MAX_JOINTS],
                exact: false,
                free: [None; 2],
            }; MAX_SOLUTIONS],
            count: 0,
            off_task: false,
        }
    }
}

impl Solutions {
    pub fn as_slice(&self) -> &[Solution] {
        &self.sol[..self.count]
    }
}

/// How the first three joints of a spherical-wrist arm place the wrist centre.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Position {
    /// Axes 1 and 2 intersect, joint 3 revolute (PUMA-like): SP3 then SP2.
    Intersecting12,
    /// Axes 1 and 2 intersect, joint 3 prismatic (the Stanford arm): a line–sphere
    /// intersection then SP2.
    Intersecting12Prismatic,
    /// Axes 2 and 3 parallel: SP4, SP3, SP1.
    Parallel23,
    /// Axes 1 and 2 parallel: SP4, SP3, SP1.
    Parallel12,
    /// None of these (joint 3 revolute): SP5.
    General,
    /// A prismatic joint among the three, other than `Intersecting12Prismatic`: the SCARA,
    /// cylindrical and Cartesian arms and their variants (see [`Positioner`]).
    Prismatic(Positioner),
}

/// What axes 5 and 6 of an arm with three parallel axes 2, 3, 4 do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tail {
    /// They intersect (the UR family): SP4 for q1, SP4 for q5.
    Intersecting56,
    /// They do not: SP6 for q1 and q5 together.
    General,
}

/// Which end of the chain a 6R family is read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    Forward,
    /// The chain taken backwards (joint 6 first): `fk(q)⁻¹` is the product of the joint motions
    /// in the reverse order, about the reversed axes, so the family's solver runs on the
    /// reversed geometry and the pose's inverse. A spherical wrist at the base (axes 1, 2, 3
    /// through one point), three parallel axes 3, 4, 5.
    Reversed,
}

/// The closed-form families.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    Cartesian,
    /// Parallel revolute axes; with a prismatic joint along them it is a SCARA.
    Planar {
        prismatic: bool,
    },
    /// Six joints, three revolute axes through one point: 4, 5, 6 (forward) or 1, 2, 3
    /// (reversed, where the [`Position`] describes joints 6, 5, 4).
    SphericalWrist(Position, Order),
    /// Six revolute joints, axes 2, 3, 4 parallel (forward) or 3, 4, 5 (reversed, where the
    /// [`Tail`] describes axes 2 and 1).
    ThreeParallel(Tail, Order),
    /// Three revolute axes through one point, on their own: orientation only.
    Wrist,
    /// R R P R: two parallel revolute axes, a prismatic boom normal to them and a roll about
    /// the boom (the assignment's Stanford arm).
    Rrpr,
    /// Four or five revolute joints: a waist (axis 1), three parallel axes 2, 3, 4 not
    /// parallel to it and (`roll`) a fifth axis not parallel to them. On the position, the
    /// approach's pitch and the roll.
    Waist {
        roll: bool,
    },
    /// Six revolute joints in none of the families above: the Raghavan–Roth elimination
    /// ([`crate::ik::general6r`]), up to 16 solutions.
    General6R,
}

impl Family {
    /// A readable name.
    pub fn name(self) -> &'static str {
        match self {
            Family::Cartesian => "cartesian",
            Family::Planar { prismatic: false } => "planar",
            Family::Planar { prismatic: true } => "scara",
            Family::SphericalWrist(pos, Order::Forward) => match pos {
                Position::Intersecting12 => "spherical wrist, axes 1 and 2 intersect",
                Position::Intersecting12Prismatic => {
                    "spherical wrist, axes 1 and 2 intersect, joint 3 prismatic"
                }
                Position::Parallel23 => "spherical wrist, axes 2 and 3 parallel",
                Position::Parallel12 => "spherical wrist, axes 1 and 2 parallel",
                Position::General => "spherical wrist, axes 1, 2, 3 general",
                Position::Prismatic(kind) => kind.name(),
            },
            Family::SphericalWrist(pos, Order::Reversed) => match pos {
                Position::Intersecting12 => "spherical wrist at the base, axes 5 and 6 intersect",
                Position::Intersecting12Prismatic => {
                    "spherical wrist at the base, axes 5 and 6 intersect, joint 4 prismatic"
                }
                Position::Parallel23 => "spherical wrist at the base, axes 4 and 5 parallel",
                Position::Parallel12 => "spherical wrist at the base, axes 5 and 6 parallel",
                Position::General => "spherical wrist at the base, axes 4, 5, 6 general",
                // Only six revolute joints are read backwards.
                Position::Prismatic(kind) => kind.name(),
            },
            Family::ThreeParallel(Tail::Intersecting56, Order::Forward) => {
                "three parallel axes (2, 3, 4), axes 5 and 6 intersect"
            }
            Family::ThreeParallel(Tail::General, Order::Forward) => "three parallel axes (2, 3, 4)",
            Family::ThreeParallel(Tail::Intersecting56, Order::Reversed) => {
                "three parallel axes (3, 4, 5), axes 1 and 2 intersect"
            }
            Family::ThreeParallel(Tail::General, Order::Reversed) => {
                "three parallel axes (3, 4, 5)"
            }
            Family::Wrist => "spherical wrist",
            Family::Rrpr => "RRPR: parallel shoulder axes, boom normal to them, boom roll",
            Family::Waist { roll: false } => {
                "waist + three parallel axes (4R: position and approach pitch)"
            }
            Family::Waist { roll: true } => "waist + three parallel axes + roll (5R)",
            Family::General6R => "general 6R",
        }
    }

    /// Fewer than six joints: solved on the directions the arm controls.
    pub fn reduced(self) -> bool {
        !matches!(
            self,
            Family::SphericalWrist(..) | Family::ThreeParallel(..) | Family::General6R
        )
    }
}

/// Options of a solve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// Drop solutions outside the joint limits (revolute angles are first shifted by ±2π into
    /// them where that helps).
    pub limits: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options { limits: true }
    }
}

/// A chain's analytic solver: its geometry read once, then [`Analytic::solve`] per pose,
/// which allocates nothing.
#[derive(Clone, Debug)]
pub struct Analytic {
    /// The chain's own copy: a solver can be kept (cached) apart from the chain it came from.
    chain: Chain,
    family: Family,
    n: usize,
    revolute: [bool; MAX_JOINTS],
    h: [Vec3; MAX_JOINTS],
    p: [Vec3; MAX_JOINTS],
    /// A unit vector normal to each axis (for SP1 on rotations).
    normal: [Vec3; MAX_JOINTS],
    /// The joint limits, in the solver's order (reversed with the chain, see [`Order`]), for
    /// the representatives of free joints.
    limits: [Option<(f64, f64)>; MAX_JOINTS],
    /// The limits widened by a rounding slack (a value at a limit is not a violation);
    /// infinite without limits.
    bounds: [(f64, f64); MAX_JOINTS],
    /// Every joint revolute with its `bounds` holding [−π, π]: an angle wrapped to (−π, π] is
    /// within them (no limit shift or test in [`Acc::keep`]).
    turn_inside: bool,
    /// [`DUPLICATE_TOL`], times the length scale for prismatic joints.
    duplicate_tol: [f64; MAX_JOINTS],
    m: Transform,
    m_inv: Transform,
    /// The wrist centre, or (three parallel axes) the point of axis 6 nearest to axis 5: their
    /// intersection when they meet.
    c: Vec3,
    /// The intersection of axes 1 and 2 (spherical wrist positions that use it).
    o12: Vec3,
    /// Planar: the revolute joints in order, how many, and the prismatic joint.
    rev: [usize; 3],
    nrev: usize,
    prismatic: Option<usize>,
    /// Cartesian: an orthonormal basis of the joint directions.
    basis: [Vec3; 3],
    length: f64,
    /// Three parallel axes: the SP4 of q5 and the elbow (SP3) of q3, whose vectors are the arm's
    /// constants (set up once, solved per pose).
    sp4_q5: Sp4,
    elbow_q3: Elbow,
    /// Three parallel axes and the waist arms: the arm's other constants.
    parallel: ParallelAxes,
    /// The general 6R solver ([`Family::General6R`] only).
    general: Option<Box<General6R>>,
}

/// The joint values being built, with their flags.
#[derive(Clone, Copy)]
struct Partial {
    q: [f64; MAX_JOINTS],
    exact: bool,
    free: [Option<Free>; 2],
    /// Built only from well-conditioned subproblems (a family that tracks it starts with
    /// `true`): the pose is reproduced to rounding, [`Analytic::refine`] is skipped.
    conditioned: bool,
}

/// The q1 terms of a three-parallel solve (see [`Analytic::shoulder`]).
#[derive(Clone, Copy)]
struct Shoulder {
    r1g: Mat3,
    z1: Vec3,
    r1h2_g: Vec3,
}

impl Partial {
    fn new() -> Partial {
        Partial {
            q: [0.0; MAX_JOINTS],
            exact: true,
            free: [None; 2],
            conditioned: false,
        }
    }

    /// Takes in an SP1's flags.
    fn take(&mut self, a: Angle) {
        self.exact &= a.exact;
        self.conditioned &= a.conditioned;
    }

    fn with_free(mut self, f: Free) -> Partial {
        if self.free[0].is_none() {
            self.free[0] = Some(f);
        } else if self.free[1].is_none() && self.free[0] != Some(f) {
            self.free[1] = Some(f);
        }
        self
    }
}

impl Analytic {
    pub fn family(&self) -> Family {
        self.family
    }

    /// The most solutions a pose can have in this family.
    pub fn max_solutions(&self) -> usize {
        match self.family {
            Family::Cartesian => 1,
            Family::Planar { .. } | Family::Rrpr | Family::Wrist => 2,
            Family::Waist { .. } => 4,
            Family::SphericalWrist(..) | Family::ThreeParallel(..) => 8,
            Family::General6R => MAX_SOLUTIONS,
        }
    }

    /// The representative value of a free joint: 0, or the nearest value within its limits.
    fn rep(&self, i: usize, opts: Options) -> f64 {
        match self.limits[i] {
            Some((lo, hi)) if opts.limits => 0.0f64.clamp(lo, hi),
            _ => 0.0,
        }
    }

    /// A subproblem's angle `j`, or the representative when it is free.
    fn pick(&self, a: &Angles, j: usize, joint: usize, opts: Options, part: &mut Partial) -> f64 {
        part.exact &= a.exact;
        part.conditioned &= a.conditioned;
        if a.free {
            *part = part.with_free(Free::Joint(joint as u8));
            self.rep(joint, opts)
        } else {
            a.theta[j]
        }
    }

    /// Every solution of `fk(q) = t`, into `out`.
    ///
    /// # Examples
    ///
    /// A planar 2R arm, links of length 1 along x (the setup lines are hidden): the tool position
    /// of `q = (0.3, 1.2)` has two solutions, elbow up and down.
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
    /// use robokin::ik::analytic::{Analytic, Options, Solutions};
    /// use robokin::kinematics::fk;
    ///
    /// let solver = Analytic::new(&chain).unwrap();
    /// let mut solutions = Solutions::default();
    /// solver.solve(&fk(&chain, &[0.3, 1.2]), Options::default(), &mut solutions);
    /// let qs: Vec<[f64; 2]> = solutions.as_slice().iter().map(|s| [s.q[0], s.q[1]]).collect();
    /// assert_eq!(qs.len(), 2);
    /// // Elbow down: q1 = 0.3 + 1.2 (the tip direction unchanged), q2 = −1.2.
    /// let near = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9;
    /// assert!(qs.iter().any(|&q| near(q, [0.3, 1.2])));
    /// assert!(qs.iter().any(|&q| near(q, [1.5, -1.2])));
    /// ```
    pub fn solve(&self, t: &Transform, opts: Options, out: &mut Solutions) {
        self.run(t, opts, Goal::All, out);
    }

    /// Whether `fk(q) = t` has an exact solution (within the limits with `opts.limits`): the
    /// same answer as [`Analytic::solve`] giving a solution flagged `exact`, for less work. The
    /// search stops at the first exact solution, and the least-squares candidates of branches
    /// without a real root (which cost a verifying fk each) are checked only when no branch
    /// gave one. `out` holds that solution, or the candidates.
    pub fn reaches(&self, t: &Transform, opts: Options, out: &mut Solutions) -> bool {
        self.run(t, opts, Goal::Any, out);
        out.sol[..out.count].iter().any(|s| s.exact)
    }

    fn run(&self, t: &Transform, opts: Options, goal: Goal, out: &mut Solutions) {
        out.count = 0;
        out.off_task = false;
        let mut g = t.compose(&self.m_inv);
        if self.reversed() {
            g = g.inverse();
        }
        // Only `Goal::Any` defers candidates: `Goal::All` does not fill (or zero) the buffer.
        let mut store;
        let deferred: &mut [Partial] = match goal {
            Goal::All => &mut [],
            Goal::Any => {
                store = [Partial::new(); MAX_SOLUTIONS];
                &mut store
            }
        };
        let mut acc = Acc {
            s: self,
            opts,
            out,
            target: t,
            best_off: 0.0,
            goal,
            deferred,
            waiting: 0,
        };
        match self.family {
            Family::Cartesian => {
                acc.best_off = f64::INFINITY;
                self.cartesian(t, &mut acc);
            }
            Family::Planar { .. } => {
                acc.best_off = f64::INFINITY;
                self.planar(t, &g, &mut acc);
            }
            Family::Wrist => {
                acc.best_off = f64::INFINITY;
                self.wrist(&g.r, 0, Partial::new(), &mut acc);
            }
            Family::Rrpr => {
                acc.best_off = f64::INFINITY;
                self.rrpr(&g, &mut acc);
            }
            Family::Waist { .. } => {
                acc.best_off = f64::INFINITY;
                self.waist(&g, &mut acc);
            }
            Family::SphericalWrist(pos, _) => self.spherical(&g, pos, &mut acc),
            Family::ThreeParallel(tail, _) => self.three_parallel_dispatch(&g, tail, &mut acc),
            Family::General6R => self.general6r(&g, &mut acc),
        }
        acc.settle();
        // Off the task when no solution reproduces the other directions.
        let best_off = acc.best_off;
        out.off_task = best_off > RESIDUAL_TOL;
        // Branches without a real solution give least-squares candidates: they are answers
        // only when nothing is exact.
        let solutions = &out.sol[..out.count];
        if let Some(first) = solutions.iter().position(|s| !s.exact) {
            if solutions.iter().any(|s| s.exact) {
                // The exact ones from the first candidate on moved up (those before it stay).
                let mut k = first;
                for i in first..out.count {
                    if out.sol[i].exact {
                        out.sol[k] = out.sol[i];
                        k += 1;
                    }
                }
                out.count = k;
            }
        }
    }
}

/// What a solve looks for.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Goal {
    /// Every solution ([`Analytic::solve`]).
    All,
    /// One exact solution ([`Analytic::reaches`]).
    Any,
}

/// Collects solutions: angles wrapped, limits applied, duplicates merged.
struct Acc<'s, 'o> {
    s: &'s Analytic,
    opts: Options,
    out: &'o mut Solutions,
    target: &'o Transform,
    /// The smallest off-task residual of a reduced arm's solutions so far.
    best_off: f64,
    goal: Goal,
    /// [`Goal::Any`]: the 6-joint candidates from branches without a real root, checked by
    /// [`Acc::settle`] only when no branch gives an exact solution.
    /// `MAX_SOLUTIONS` slots for [`Goal::Any`], none for [`Goal::All`].
    deferred: &'o mut [Partial],
    waiting: usize,
}

impl Acc<'_, '_> {
    /// [`Goal::Any`] has its answer: the families stop branching.
    fn done(&self) -> bool {
        self.goal == Goal::Any && self.out.sol[..self.out.count].iter().any(|s| s.exact)
    }

    /// Adds a solution; a reduced arm's is exact (and on the task) by its pose residual.
    #[inline(always)]
    fn push(&mut self, part: Partial) {
        if self.goal == Goal::Any {
            if self.done() {
                return;
            }
            if !part.exact && !self.s.family.reduced() && self.waiting < self.deferred.len() {
                self.deferred[self.waiting] = part;
                self.waiting += 1;
                return;
            }
        }
        self.keep(part);
    }

    /// [`Goal::Any`] without an exact solution yet: the deferred candidates, in their order.
    fn settle(&mut self) {
        for i in 0..std::mem::take(&mut self.waiting) {
            if self.done() {
                return;
            }
            self.keep(self.deferred[i]);
        }
    }

    /// Wraps the revolute angles of `q` to (−π, π] and, with `opts.limits`, shifts them by a
    /// turn into the limits where that helps: whether every joint is then within them.
    #[inline]
    fn within_limits(&self, q: &mut [f64; MAX_JOINTS]) -> bool {
        let s = self.s;
        let joints = q.iter_mut().zip(&s.revolute).zip(&s.bounds).take(s.n);
        for ((qi, &revolute), &(lo, hi)) in joints {
            if revolute {
                *qi = wrap(*qi);
                if self.opts.limits {
                    if *qi < lo {
                        *qi += TAU;
                    } else if *qi > hi {
                        *qi -= TAU;
                    }
                }
            }
            if self.opts.limits && (*qi < lo || *qi > hi) {
                return false;
            }
        }
        true
    }

    /// A solution kept: wrapped, within the limits, not a repeat; the common path (an exact
    /// 6-joint solution of conditioned subproblems, limits holding a turn) is kept short, the
    /// rest out of line.
    #[inline(always)]
    fn keep(&mut self, mut part: Partial) {
        let s = self.s;
        if s.reversed() {
            part = part.reversed();
        }
        if s.family.reduced() || !part.conditioned {
            self.check(&mut part);
        }
        let q = &mut part.q;
        if s.turn_inside {
            // Every wrapped angle is within the limits: no shift, no test.
            for qi in &mut q[..s.n] {
                *qi = wrap(*qi);
            }
        } else if !self.within_limits(q) {
            return;
        }
        // Two solutions part at the first subproblem whose roots they take differently, on
        // both their paths; on a conditioned path its roots are at least 2 CONDITION_MIN apart
        // (far beyond DUPLICATE_TOL), so only a solution off such a path can repeat another.
        if !part.conditioned && self.merged(&part.q, part.exact) {
            return;
        }
        let out = &mut *self.out;
        if out.count < MAX_SOLUTIONS {
            out.sol[out.count] = Solution {
                q: part.q,
                exact: part.exact,
                free: part.free,
            };
            out.count += 1;
        }
    }

    /// The pose check of a solution not built from conditioned subproblems only: a reduced
    /// arm's residual on and off its task, a 6-joint arm's refinement.
    #[inline(never)]
    fn check(&mut self, part: &mut Partial) {
        let s = self.s;
        if s.family.reduced() {
            let (task, off) = s.residual(self.target, &part.q[..s.n]);
            part.exact = task <= RESIDUAL_TOL;
            self.best_off = self.best_off.min(off);
        } else {
            part.exact = s.refine(self.target, &mut part.q);
        }
    }

    /// Whether `q` repeats a solution kept (within [`DUPLICATE_TOL`] in every joint); that one
    /// then takes its `exact`.
    #[inline(never)]
    fn merged(&mut self, q: &[f64; MAX_JOINTS], exact: bool) -> bool {
        let s = self.s;
        let same = |a: &[f64; MAX_JOINTS]| {
            (0..s.n).all(|i| {
                let d = (a[i] - q[i]).abs();
                let tol = s.duplicate_tol[i];
                // Whole turns apart only beyond a half turn: most pairs skip the rounding.
                d <= tol || (s.revolute[i] && d > PI && minus_turns(d).abs() <= tol)
            })
        };
        let out = &mut *self.out;
        match out.sol[..out.count].iter_mut().find(|x| same(&x.q)) {
            Some(prev) => {
                prev.exact |= exact;
                true
            }
            None => false,
        }
    }
}
