//! Numeric inverse kinematics: damped least squares (Levenberg–Marquardt) on the one chain form.
//!
//! The error of a configuration `q` against a target pose `(R*, p*)` is the 6-vector
//! `e = [p* − p(q); log(R* R(q)ᵀ)]`, the orientation part a rotation vector in the base frame,
//! so the base-frame Jacobian `J` (rows `[v; ω]`) is its derivative to first order
//! (`de ≈ −J dq`). With weights `W = diag(w)` (the mask) the solver minimises
//! `F(q) = ½ eᵀ W e` by steps `h` solving
//!
//! ```text
//! (Jᵀ W J + λ I) h = Jᵀ W e
//! ```
//!
//! by Cholesky. `λ` is adapted by Nielsen's gain-ratio rule (K. Madsen, H. B. Nielsen,
//! O. Tingleff, *Methods for non-linear least squares problems*, 2nd ed., DTU 2004, eq. 3.14 and
//! algorithm 3.16): `λ₀ = τ · max diag(Jᵀ W J)`, `τ = 2·10⁻²` (a start far from the solution,
//! `search::TAU`); a step that lowers `F` is taken and
//! `λ ← λ · max(1/3, 1 − (2ρ − 1)³)`, with `ρ` the actual over the predicted decrease of `F`;
//! a step that does not is refused and `λ ← λ ν`, `ν ← 2 ν`. Once `F < 10⁻¹⁰` a taken step
//! with `ρ > 3/4` divides `λ` by a further 100 (`search::GAUSS_NEWTON_F`). Far from a solution this is
//! gradient descent, near one Gauss–Newton, so the last digits come quadratically and the
//! default tolerance of 10⁻¹⁰ (metres and radians) costs a step or two more than 10⁻³.
//!
//! Redundant arms (more joints than the task's generic rank, e.g. a Panda on a full pose) add
//! a null-space step towards a preferred configuration `q_pref` (the start `q0`, or the middle
//! of the joint limits): `h += ½ N (q_pref − q)` with `N = I − J_Wᵀ (J_W J_Wᵀ + δ I)⁻¹ J_W`
//! (`J_W = W^½ J` on the weighted rows, `δ` a rounding-level regulariser), which moves along
//! the self-motion of the task to first order. The pull is a preference, not a constraint: it
//! acts while the error is above 10⁻² and only after a step that was taken (a trial it spoils is
//! retried without it), so the last digits come from pure Gauss–Newton steps.
//!
//! Joint limits: every trial configuration is projected into the limits (a clamp); a joint at
//! a limit that the step would push through is held and the step solved again for the others
//! (the active set of the box), and a revolute joint whose limits span a turn or more (a UR's
//! ±2π) passes a limit by a whole turn, the same pose, rather than stopping at it. An attempt
//! ends converged (both error norms at most `tol`), stalled (the gradient vanishes, `λ` grows
//! without a successful step, `F` has not halved in 8 iterations, or a nearly undamped step
//! predicted a decrease below 5 % of `F`: a minimum with a residual) or out of iterations;
//! then the solver restarts from a random configuration within the limits (unlimited revolute
//! joints in [−π, π], prismatic in [−1, 1]) drawn from a splitmix64 stream started afresh from
//! the seed at each solve, so a target always gets the same answer, alone or in a batch. When
//! no attempt converges, the best one is polished: followed until `F` stops falling at all, to
//! the least-squares minimum, the closest the arm gets. Unlimited revolute joints of the answer
//! are wrapped into (−π, π]. Nothing is allocated per solve: [`Solver`] holds the scratch,
//! and a new solver takes the vectors its thread's last one left, refilled only when they
//! were filled for other joints (`work`). On a processor with AVX2 an attempt runs in a copy
//! compiled for it, with the same arithmetic and so the same bits.
//!
//! Given the arm's closed form ([`Solver::with_closed_form`]), a full-pose target is first
//! answered by it: the exact solution within the limits nearest the preference, no search.
//!
//! Files: this one has the options, the checks, the [`Solver`] and its restarts; `search`
//! has one attempt (the steps, the damping, the limits, the null-space pull); `work` the
//! vectors.

mod search;
mod work;

use super::analytic::{self, Analytic, Solutions};
use super::redundant::{FreeSolutions, Redundant};
use crate::coupled::{Coupled, CoupledWorkspace};
pub use crate::errors::IkError;
use crate::errors::InputError;
use crate::kinematics::{fk, jacobian_columns, joint_axes_into, Frame};
use crate::linalg::{cholesky_solve, cholesky_solve_entries};
use crate::model::{sample_range, Chain, JointKind};
use crate::rng::SplitMix64;
use crate::spatial::{rotation_log_series, Transform, RIGID_TOL};
use search::*;
use std::f64::consts::PI;
use std::mem::ManuallyDrop;
use work::Work;

/// Why a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Position and orientation errors (on the masked rows) are both at most `tol`.
    Converged,
    /// Some attempt was still making progress when its iterations ran out.
    MaxIterations,
    /// Every attempt ended at a least-squares minimum with a non-zero residual: the target is
    /// out of reach (within the joint limits), as far as the restarts could tell.
    Unreachable,
}

impl Status {
    /// Every status, in the order of [`Status::code`].
    pub const ALL: [Status; 3] = [
        Status::Converged,
        Status::MaxIterations,
        Status::Unreachable,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::MaxIterations => "max_iterations",
            Status::Unreachable => "unreachable",
        }
    }

    /// A small integer for array outputs: the index in [`Status::ALL`].
    pub fn code(self) -> u8 {
        self as u8
    }
}

/// Settings of a solve.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Success when `‖e_pos‖ ≤ tol` and `‖e_ori‖ ≤ tol` (metres, radians).
    pub tol: f64,
    /// Iterations (trial steps, each one forward kinematics) per attempt.
    pub max_iterations: usize,
    /// Attempts from random configurations after the first.
    pub restarts: usize,
    /// Seed of the restart stream; each solve starts the stream afresh.
    pub seed: u64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tol: 1e-10,
            max_iterations: 100,
            restarts: 50,
            seed: 0,
        }
    }
}

impl Options {
    /// Checks that `tol` is a finite number > 0 and `max_iterations` at least 1.
    pub fn check(&self) -> Result<(), IkError> {
        if !(self.tol.is_finite() && self.tol > 0.0) {
            return Err(IkError::Tolerance { tol: self.tol });
        }
        if self.max_iterations == 0 {
            return Err(IkError::NoIterations);
        }
        Ok(())
    }
}

/// What a solve found; the configuration itself is written into the caller's slice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    pub status: Status,
    /// Iterations over all attempts.
    pub iterations: usize,
    /// Attempts made (1 + restarts used); 0 when the closed form answered.
    pub attempts: usize,
    /// The configuration is the arm's closed-form solution nearest `q0` (see
    /// [`Solver::with_closed_form`]), not the end of a numeric search.
    pub closed_form: bool,
    /// `‖p* − p‖` over the masked position rows.
    pub position_error: f64,
    /// `‖log(R* Rᵀ)‖` over the masked orientation rows.
    pub orientation_error: f64,
    /// The answer misses the target by more than `tol` in a direction the mask leaves out
    /// (the rows of weight 0, position and orientation each by its norm): the residual
    /// outside the task, e.g. a planar arm's target off its plane.
    pub off_task: bool,
}

impl Outcome {
    pub fn success(&self) -> bool {
        self.status == Status::Converged
    }
}

/// Checks that a target is a rigid transform (finite, rotation orthonormal with det +1).
pub fn check_target(t: &Transform) -> Result<(), IkError> {
    t.check_rigid(RIGID_TOL).map_err(IkError::Target)
}

/// Checks that the chain has joints to solve for.
pub fn check_joints(chain: &Chain) -> Result<(), IkError> {
    if chain.n() == 0 {
        return Err(IkError::NoJoints);
    }
    Ok(())
}

/// Checks mask weights: finite, non-negative, not all zero.
pub fn check_weights(w: &[f64; 6]) -> Result<(), IkError> {
    // `0 ≤ x < ∞` as two comparisons (false for a NaN), in one plain loop.
    let (mut valid, mut any) = (true, false);
    for &x in w {
        valid &= (0.0..f64::INFINITY).contains(&x);
        any |= x > 0.0;
    }
    if !(valid && any) {
        return Err(IkError::Weights { weights: *w });
    }
    Ok(())
}

/// Weights 1 on `rows` (Jacobian rows 0–5), 0 elsewhere: the mask of a task.
pub fn weights_of_rows(rows: &[usize]) -> [f64; 6] {
    let mut w = [0.0; 6];
    for &r in rows {
        w[r] = 1.0;
    }
    w
}

/// What the search evaluates: a chain's kinematics, or a coupled chain's (mimic joints,
/// [`crate::coupled`]) with its scratch.
enum Kinematics<'c> {
    Chain(&'c Chain),
    Coupled(Coupled<'c>, Box<CoupledWorkspace>),
}

impl Kinematics<'_> {
    #[inline(always)]
    fn n(&self) -> usize {
        match self {
            Kinematics::Chain(c) => c.n(),
            Kinematics::Coupled(c, _) => c.n(),
        }
    }

    #[inline(always)]
    fn fk(&mut self, q: &[f64]) -> Transform {
        match self {
            Kinematics::Chain(c) => fk(c, q),
            Kinematics::Coupled(c, ws) => c.fk(ws, q),
        }
    }

    /// The base-frame Jacobian into `out`; returns the tool pose.
    #[inline(always)]
    fn jacobian(&mut self, q: &[f64], out: &mut [f64]) -> Transform {
        match self {
            // The two passes of `jacobian_into` (the same bits), inlined where the search is.
            Kinematics::Chain(c) => {
                let tool = joint_axes_into(c, q, out);
                jacobian_columns(c, &tool, Frame::Base, out);
                tool
            }
            Kinematics::Coupled(c, ws) => c.jacobian_into(ws, q, Frame::Base, out),
        }
    }

    /// The tool pose, and in `out` what [`Kinematics::columns`] makes the base-frame
    /// Jacobian of: a chain's joint axes and origins, a coupled chain's Jacobian itself.
    #[inline(always)]
    fn axes(&mut self, q: &[f64], out: &mut [f64]) -> Transform {
        match self {
            Kinematics::Chain(c) => joint_axes_into(c, q, out),
            Kinematics::Coupled(c, ws) => c.jacobian_into(ws, q, Frame::Base, out),
        }
    }

    /// Completes the Jacobian in `out` (`6 n` values) that [`Kinematics::axes`] began (`tool`
    /// its pose).
    #[inline(always)]
    fn columns(&self, tool: &Transform, out: &mut [f64]) {
        if let Kinematics::Chain(c) = self {
            // The chain's joint count is `out`'s: a caller's constant size reaches the loop.
            assert_eq!(6 * c.n(), out.len(), "a column of six rows per joint");
            jacobian_columns(c, tool, Frame::Base, out);
        }
    }
}

/// A numeric IK solver for one chain and mask, with its scratch: make one per thread and
/// call [`Solver::solve`] for each target.
pub struct Solver<'c> {
    kin: Kinematics<'c>,
    weights: [f64; 6],
    /// Every weight is 1 (the full pose, the default mask): the step and the merit skip
    /// the products by them.
    unit_weights: bool,
    /// The error `[p* − p; log(R* Rᵀ)]` at `self.w.q` as the last attempt left it, and at
    /// `self.w.best` (`None` when it is not known: the closed form's answer).
    e: [f64; 6],
    e_best: Option<[f64; 6]>,
    /// More joints than the task's generic rank: steer the null space towards `pref`.
    redundant: bool,
    /// The vectors (see [`work`]), handed to the thread's next solver on drop.
    w: ManuallyDrop<Box<Work>>,
    /// The arm's closed form, used for full-pose targets (see [`Solver::with_closed_form`]).
    closed_form: Option<ClosedForm<'c>>,
    /// The scratch of a free-joint sweep ([`Solver::with_free_joint`] only).
    free_solutions: Option<Box<FreeSolutions>>,
}

/// A closed form of the whole arm, or of the arm by a free joint.
#[derive(Clone, Copy)]
enum ClosedForm<'c> {
    Arm(&'c Analytic),
    Free(&'c Redundant),
}

impl<'c> Solver<'c> {
    /// A solver for `chain` with mask `weights` (one per row `[vx vy vz ωx ωy ωz]`);
    /// `task_rank` is the generic rank of the Jacobian on the weighted rows (see
    /// [`crate::singularity::generic_rank`]), which decides whether the arm is redundant.
    pub fn new(chain: &'c Chain, weights: [f64; 6], task_rank: usize) -> Result<Self, IkError> {
        check_joints(chain)?;
        let joint = |i: usize| (chain.joints()[i].kind, chain.joints()[i].limits);
        Solver::with(Kinematics::Chain(chain), joint, weights, task_rank)
    }

    /// A solver for a coupled chain's coordinates (`q_full = G q + c`: mimic joints), each
    /// of `kind` with `limits` (`coordinates[i]`); otherwise as [`Solver::new`].
    pub fn coupled(
        arm: Coupled<'c>,
        coordinates: &[(JointKind, Option<(f64, f64)>)],
        weights: [f64; 6],
        task_rank: usize,
    ) -> Result<Self, IkError> {
        assert_eq!(
            coordinates.len(),
            arm.n(),
            "one kind and range per coordinate"
        );
        let ws = Box::new(CoupledWorkspace::new(arm.coupling()));
        let joint = |i: usize| coordinates[i];
        Solver::with(Kinematics::Coupled(arm, ws), joint, weights, task_rank)
    }

    /// The solver of `kin`, whose coordinate `i` has the kind and limits `joint(i)`.
    fn with(
        kin: Kinematics<'c>,
        joint: impl Fn(usize) -> (JointKind, Option<(f64, f64)>),
        weights: [f64; 6],
        task_rank: usize,
    ) -> Result<Self, IkError> {
        check_weights(&weights)?;
        let n = kin.n();
        Ok(Solver {
            kin,
            weights,
            unit_weights: weights == [1.0; 6],
            e: [0.0; 6],
            e_best: None,
            redundant: n > task_rank,
            w: Work::for_joints(n, &joint),
            closed_form: None,
            free_solutions: None,
        })
    }

    /// Answers with the closed form where it applies: of `analytic`'s exact solutions within
    /// the limits, the one nearest `q0` (least `Σ (q_i − q0_i)²`, revolute joints shifted by
    /// whole turns towards `q0` where the limits allow). It applies when the family solves the
    /// whole pose and the mask weighs all six rows; otherwise, and when the target has no
    /// exact solution (out of reach), the numeric search runs as without it. `analytic` must
    /// be this solver's chain's.
    pub fn with_closed_form(mut self, analytic: &'c Analytic) -> Self {
        let full_pose = !analytic.family().reduced() && self.weights.iter().all(|&w| w > 0.0);
        if full_pose {
            self.closed_form = Some(ClosedForm::Arm(analytic));
            self.w.solutions.get_or_insert_with(Box::default);
        }
        self
    }

    /// Answers with the closed form of a redundant arm by its free joint where it applies
    /// (as [`Solver::with_closed_form`]; the locked chain's family solves the whole pose): the
    /// free joint swept outward from `q0`'s value ([`Redundant::sweep`]), of the exact
    /// solutions within the limits at every value visited the one nearest `q0` in the same
    /// distance. When the sweep finds none, the numeric search runs as without it.
    /// `redundant` must be this solver's chain's.
    pub fn with_free_joint(mut self, redundant: &'c Redundant) -> Self {
        let full_pose = !redundant.family().reduced() && self.weights.iter().all(|&w| w > 0.0);
        if full_pose {
            self.closed_form = Some(ClosedForm::Free(redundant));
            self.free_solutions = Some(Box::default());
        }
        self
    }

    /// The closed-form solution of `target` nearest `self.w.pref` into `self.w.best`; false when
    /// there is none (no closed form here, or no exact solution within the limits).
    fn nearest_closed_form(&mut self, target: &Transform) -> bool {
        let w = &mut **self.w;
        let mut best_d = f64::INFINITY;
        let mut near = Nearest {
            pref: &w.pref,
            lower: &w.lower,
            upper: &w.upper,
            turns: &w.turns,
            wraps: &w.wraps,
            trial: &mut w.trial,
            best: &mut w.best,
        };
        match self.closed_form {
            None => return false,
            Some(ClosedForm::Arm(analytic)) => {
                let solutions = w.solutions.as_deref_mut().expect("made with the form");
                analytic.solve(target, analytic::Options { limits: true }, solutions);
                for sol in solutions.as_slice().iter().filter(|s| s.exact) {
                    near.visit(&sol.q[..w.q.len()], &mut best_d);
                }
            }
            Some(ClosedForm::Free(redundant)) => {
                let j = redundant.joint();
                let scratch = self
                    .free_solutions
                    .as_deref_mut()
                    .expect("set with the form");
                let turns = w.turns[j] || w.wraps[j];
                redundant.sweep(target, w.pref[j], turns, scratch, |q| {
                    near.visit(q, &mut best_d)
                });
            }
        }
        best_d.is_finite()
    }

    /// Solves for `target` from `q0` (default: the middle of the limits), writing the best
    /// configuration found into `out[..n]`. An unreachable target is not an error: it ends
    /// with [`Status::Unreachable`] and the configuration of least error.
    ///
    /// # Examples
    ///
    /// A planar 2R arm, links of length 1 along x (the setup lines are hidden): solved for the tool position `(1, 1)` (mask: rows x, y).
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
    /// use robokin::ik::numeric::{weights_of_rows, Options, Solver};
    /// use robokin::kinematics::fk;
    ///
    /// let mut solver = Solver::new(&chain, weights_of_rows(&[0, 1]), 2).unwrap();
    /// let target = Transform::translation([1.0, 1.0, 0.0]);
    /// let mut q = [0.0; 2];
    /// let outcome = solver.solve(&target, Some(&[0.2, 1.0]), &Options::default(), &mut q).unwrap();
    /// assert!(outcome.success());
    /// let p = fk(&chain, &q).p;
    /// assert!((p[0] - 1.0).abs() < 1e-9 && (p[1] - 1.0).abs() < 1e-9);
    /// // Started near the elbow-up solution, it finds q = (0, π/2).
    /// assert!(q[0].abs() < 1e-9 && (q[1] - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    /// ```
    pub fn solve(
        &mut self,
        target: &Transform,
        q0: Option<&[f64]>,
        opts: &Options,
        out: &mut [f64],
    ) -> Result<Outcome, IkError> {
        let n = self.kin.n();
        check_target(target)?;
        opts.check()?;
        if out.len() < n {
            return Err(InputError::Length {
                what: "the output",
                expected: n,
                got: out.len(),
            }
            .into());
        }
        match q0 {
            Some(q0) if q0.len() != n => {
                return Err(InputError::Length {
                    what: "q0",
                    expected: n,
                    got: q0.len(),
                }
                .into());
            }
            Some(q0) if q0.iter().any(|x| !x.is_finite()) => {
                return Err(InputError::NotFinite {
                    what: "q0",
                    expected: n,
                }
                .into());
            }
            Some(q0) => self.w.pref.copy_from_slice(q0),
            None => {
                let w = &mut **self.w;
                w.pref.copy_from_slice(&w.middle);
            }
        }
        // Nothing of an earlier solve is read: the best configuration starts as a new
        // solver's, whatever the vectors last held (see `work`).
        self.w.best.fill(0.0);
        let closed_form = self.nearest_closed_form(target);
        self.e_best = None;
        if closed_form {
            let (pe, oe, off_task) = self.finish(target, opts.tol, out);
            if pe <= opts.tol && oe <= opts.tol {
                return Ok(Outcome {
                    status: Status::Converged,
                    iterations: 0,
                    attempts: 0,
                    closed_form: true,
                    position_error: pe,
                    orientation_error: oe,
                    off_task,
                });
            }
            // A tolerance below the closed form's rounding: the search starts from it.
        }
        let mut rng = SplitMix64::new(opts.seed);
        let (mut iterations, mut best_f, mut out_of_iterations) = (0, f64::INFINITY, false);
        let mut attempts = 0;
        let mut converged = false;
        while attempts <= opts.restarts {
            let w = &mut **self.w;
            if attempts == 0 {
                let start = if closed_form { &w.best } else { &w.pref };
                w.q.copy_from_slice(start);
            } else {
                for (qi, &(lo, hi)) in w.q.iter_mut().zip(&w.sample) {
                    *qi = lo + (hi - lo) * rng.next_f64();
                }
            }
            attempts += 1;
            let (end, used, f) = self.attempt(target, opts, false);
            iterations += used;
            if f < best_f || end == End::Converged {
                best_f = f;
                let w = &mut **self.w;
                w.best.copy_from_slice(&w.q);
                self.e_best = Some(self.e);
            }
            match end {
                End::Converged => {
                    converged = true;
                    break;
                }
                End::OutOfIterations => out_of_iterations = true,
                End::Stalled => {}
            }
        }
        if !converged {
            // The attempts give up on slow progress; the best of them is followed to its
            // least-squares minimum, the closest the arm gets.
            let w = &mut **self.w;
            w.q.copy_from_slice(&w.best);
            let (end, used, f) = self.attempt(target, opts, true);
            iterations += used;
            if f <= best_f {
                let w = &mut **self.w;
                w.best.copy_from_slice(&w.q);
                self.e_best = Some(self.e);
            }
            converged = end == End::Converged;
        }
        let (pe, oe, off_task) = self.finish(target, opts.tol, out);
        let status = if converged {
            Status::Converged
        } else if out_of_iterations {
            Status::MaxIterations
        } else {
            Status::Unreachable
        };
        Ok(Outcome {
            status,
            iterations,
            attempts,
            closed_form: false,
            position_error: pe,
            orientation_error: oe,
            off_task,
        })
    }

    /// Writes `self.w.best` into `out`, unlimited revolute joints wrapped into (−π, π], and
    /// returns its error norms and whether it is off the task by more than `tol`. The error
    /// is the search's own at `best` (`self.e_best`: the tool pose of the same forward pass)
    /// unless the wrap moved a joint or it is not known; then a forward kinematics.
    fn finish(&mut self, target: &Transform, tol: f64, out: &mut [f64]) -> (f64, f64, bool) {
        let mut wrapped = false;
        let w = &mut **self.w;
        for (i, x) in w.best.iter_mut().enumerate() {
            if w.wraps[i] {
                let y = analytic::wrap(*x);
                wrapped |= y != *x;
                *x = y;
            }
        }
        out[..self.w.best.len()].copy_from_slice(&self.w.best);
        let e = match self.e_best {
            Some(e) if !wrapped => e,
            _ => pose_error(target, &self.kin.fk(&self.w.best)),
        };
        let (pe, oe) = self.error_norms(&e);
        let (po, oo) = self.off_task_norms(&e);
        (pe, oe, po > tol || oo > tol)
    }
}

/// The distance of the closed form's answers to the preference: least `Σ (q_i − q0_i)²`,
/// revolute joints of a turn or more (or unlimited) moved by whole turns towards `q0` where
/// the limits allow.
struct Nearest<'a> {
    pref: &'a [f64],
    lower: &'a [f64],
    upper: &'a [f64],
    turns: &'a [bool],
    wraps: &'a [bool],
    trial: &'a mut [f64],
    best: &'a mut [f64],
}

impl Nearest<'_> {
    /// Takes `q` (shifted) into `best` when nearer than `best_d`, which it then lowers;
    /// returns the distance of `q`.
    fn visit(&mut self, q: &[f64], best_d: &mut f64) -> f64 {
        let mut d = 0.0;
        for (i, &qi) in q.iter().enumerate() {
            let mut x = qi;
            if self.turns[i] || self.wraps[i] {
                // Whole turns towards the preference, as far as the limits allow.
                let turns = ((self.pref[i] - x) / (2.0 * PI)).round();
                let shifted = x + 2.0 * PI * turns;
                if shifted >= self.lower[i] && shifted <= self.upper[i] {
                    x = shifted;
                }
            }
            self.trial[i] = x;
            d += (x - self.pref[i]) * (x - self.pref[i]);
        }
        if d < *best_d {
            *best_d = d;
            self.best.copy_from_slice(self.trial);
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::jacobian_into;
    use crate::model::{chain_from_dh, Convention, DhRow};

    #[test]
    fn the_base_jacobian_is_minus_the_derivative_of_the_error() {
        let rows: Vec<DhRow> = [(0.3, 0.2, 1.1), (0.5, -0.1, -0.4), (0.0, 0.4, 0.9)]
            .iter()
            .map(|&(d, a, alpha)| DhRow {
                kind: Some(JointKind::Revolute),
                theta: 0.2,
                d,
                a,
                alpha,
                limits: None,
                name: String::new(),
            })
            .collect();
        let chain = chain_from_dh(
            &rows,
            Convention::Standard,
            Transform::IDENTITY,
            Transform::IDENTITY,
        )
        .unwrap();
        // At a target near the current pose, de/dq = −J up to O(|e|): central differences.
        let q = [0.4, -0.7, 1.2];
        let target = fk(&chain, &[0.4 + 1e-7, -0.7, 1.2 - 1e-7]);
        let mut jac = [0.0; 18];
        jacobian_into(&chain, &q, Frame::Base, &mut jac);
        let h = 1e-6;
        for i in 0..3 {
            let (mut up, mut down) = (q, q);
            up[i] += h;
            down[i] -= h;
            let eu = pose_error(&target, &fk(&chain, &up));
            let ed = pose_error(&target, &fk(&chain, &down));
            for r in 0..6 {
                let d = (eu[r] - ed[r]) / (2.0 * h);
                assert!(
                    (d + jac[r * 3 + i]).abs() < 1e-6,
                    "row {r} joint {i}: {d} vs {}",
                    jac[r * 3 + i]
                );
            }
        }
    }

    #[test]
    fn limits_a_turn_apart_are_passed_by_a_turn() {
        let (lo, hi) = ([-2.0 * PI, -1.0], [2.0 * PI, 1.0]);
        let mut x = [2.0 * PI + 0.5, 1.5];
        clamp_into(&mut x, &lo, &hi, &[true, false]);
        assert!((x[0] - 0.5).abs() < 1e-15 && x[1] == 1.0, "{x:?}");
        let mut x = [-4.0 * PI - 7.0, -1.5];
        clamp_into(&mut x, &lo, &hi, &[true, false]);
        // The first value inside: three turns up.
        assert!(
            (x[0] - (2.0 * PI - 7.0)).abs() < 1e-14 && x[1] == -1.0,
            "{x:?}"
        );
    }
}
