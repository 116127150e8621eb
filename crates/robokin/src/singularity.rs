//! Singularity analysis: rank, singular values, condition, manipulability, the Cartesian
//! directions that are lost and the joint motions that move nothing.
//!
//! Everything is measured on a *task*: a subset of the six rows `[vx vy vz ωx ωy ωz]` of the
//! base-frame Jacobian. A planar arm never moves in vz, ωx, ωy, so those rows say nothing
//! about its singularities; [`default_task`] finds the rows an arm can move in and, for an arm
//! with fewer joints than those directions (a planar 2R: vx vy ωz, two joints), the position
//! rows it positions with. A configuration is singular when the task Jacobian's rank is below
//! the arm's generic rank (its rank at almost every configuration).

use crate::kinematics::{jacobian_into, Frame};
use crate::linalg::{gram_volume, svd};
use crate::model::Chain;
use crate::rng::SplitMix64;
use crate::wide_svd::singular_values;

/// Names of the Jacobian rows.
pub const ROW_NAMES: [&str; 6] = ["vx", "vy", "vz", "ωx", "ωy", "ωz"];

/// The rows a singularity analysis looks at, and the task Jacobian's rank at a generic
/// configuration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Task {
    pub rows: Vec<usize>,
    pub generic_rank: usize,
    /// Every row the arm moves in at some configuration.
    pub spans: Vec<usize>,
}

/// The analysis of one configuration.
#[derive(Clone, Debug)]
pub struct Report {
    pub rank: usize,
    pub generic_rank: usize,
    /// Singular values of the task Jacobian, descending (`min(t, n)` of them).
    pub singular_values: Vec<f64>,
    /// Singular values at or below this count as zero.
    pub tol: f64,
    /// `σ_max / σ_min`, infinite at a rank drop.
    pub condition: f64,
    /// Product of the singular values: `√det(J Jᵀ)`, `|det J|` when square.
    pub manipulability: f64,
    /// Orthonormal 6-vectors (zero outside the task rows) of the task directions the tool
    /// cannot move in at this configuration: the left null space of the task Jacobian.
    pub lost_directions: Vec<[f64; 6]>,
    /// Orthonormal joint velocities that do not move the tool in the task directions.
    pub null_space: Vec<Vec<f64>>,
}

impl Report {
    pub fn is_singular(&self) -> bool {
        self.rank < self.generic_rank
    }
}

/// Number of random configurations that decide an arm's generic behaviour.
const SAMPLES: usize = 12;

/// What the analysis needs of an arm: its coordinates, where to sample them, and its
/// base-frame Jacobian (6 × n, row-major). A [`Chain`]'s joints are its coordinates; a chain
/// whose joints follow others has its own (`crate::coupled::CoupledArm`).
pub trait Arm {
    fn n(&self) -> usize;
    /// Per coordinate, the range random configurations are drawn from.
    fn sample_range(&self, i: usize) -> (f64, f64);
    fn base_jacobian(&self, q: &[f64], out: &mut [f64]);
}

impl Arm for Chain {
    fn n(&self) -> usize {
        Chain::n(self)
    }

    fn sample_range(&self, i: usize) -> (f64, f64) {
        self.joints()[i].sample_range()
    }

    #[inline(always)]
    fn base_jacobian(&self, q: &[f64], out: &mut [f64]) {
        jacobian_into(self, q, Frame::Base, out);
    }
}

/// Deterministic pseudo-random configurations (splitmix64): revolute joints over their
/// limits or [−π, π], prismatic joints over their limits or [−1, 1].
fn sample_configs<A: Arm + ?Sized>(arm: &A) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64::new(0x9E37_79B9_7F4A_7C15);
    (0..SAMPLES)
        .map(|_| {
            (0..arm.n())
                .map(|i| {
                    let (lo, hi) = arm.sample_range(i);
                    lo + (hi - lo) * rng.next_f64()
                })
                .collect()
        })
        .collect()
}

fn select_rows(j: &[f64], n: usize, rows: &[usize]) -> Vec<f64> {
    rows.iter()
        .flat_map(|&r| j[r * n..(r + 1) * n].iter().copied())
        .collect()
}

/// The default rank tolerance, as numerical libraries use: `max(t, n) · ε · σ_max`.
pub fn default_tol(singular_values: &[f64], t: usize, n: usize) -> f64 {
    let smax = singular_values.first().copied().unwrap_or(0.0);
    (t.max(n) as f64) * f64::EPSILON * smax
}

/// The rank tolerance of a task Jacobian taken from the full base-frame Jacobian `j` (6 × n):
/// [`default_tol`], but never below `1e3 · ε · scale`, where `scale` is the largest column
/// norm of `j` (at least 1: a revolute column's angular part is a unit vector, a prismatic
/// one's linear part). A task row of pure round-off (a SCARA's ωx, 1e-17 where its other rows
/// are 1) is zero, whatever its size relative to the other task rows.
pub fn rank_tol(singular_values: &[f64], j: &[f64], rows: &[usize], n: usize) -> f64 {
    let scale = (0..n)
        .map(|c| (0..6).map(|r| j[r * n + c].powi(2)).sum::<f64>().sqrt())
        .fold(1.0f64, f64::max);
    default_tol(singular_values, rows.len(), n).max(1e3 * f64::EPSILON * scale)
}

fn rank_of(s: &[f64], tol: f64) -> usize {
    s.iter().filter(|&&x| x > tol).count()
}

fn sample_jacobians<A: Arm + ?Sized>(arm: &A) -> Vec<Vec<f64>> {
    let n = arm.n();
    sample_configs(arm)
        .iter()
        .map(|q| {
            let mut j = vec![0.0; 6 * n];
            arm.base_jacobian(q, &mut j);
            j
        })
        .collect()
}

fn generic_rank_of(jacobians: &[Vec<f64>], n: usize, rows: &[usize]) -> usize {
    jacobians
        .iter()
        .map(|j| {
            // O(t² n) per sample: a long chain's task takes time linear in its joints.
            let s = singular_values(&select_rows(j, n, rows), rows.len(), n);
            rank_of(&s, rank_tol(&s, j, rows, n))
        })
        .max()
        .unwrap_or(0)
}

/// The task Jacobian's rank at a generic configuration.
pub fn generic_rank<A: Arm + ?Sized>(arm: &A, rows: &[usize]) -> usize {
    generic_rank_of(&sample_jacobians(arm), arm.n(), rows)
}

/// The rows the arm moves in; for an arm with fewer joints than those, the position rows when
/// its joints all serve positioning (planar 2R: vx vy).
pub fn default_task<A: Arm + ?Sized>(arm: &A) -> Task {
    let n = arm.n();
    let jacobians = sample_jacobians(arm);
    let scale = jacobians
        .iter()
        .flatten()
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(1.0);
    let active: Vec<usize> = (0..6)
        .filter(|&r| {
            jacobians
                .iter()
                .any(|j| j[r * n..(r + 1) * n].iter().any(|x| x.abs() > 1e-9 * scale))
        })
        .collect();
    if n < active.len() {
        let position: Vec<usize> = active.iter().copied().filter(|&r| r < 3).collect();
        if !position.is_empty() && generic_rank_of(&jacobians, n, &position) == n {
            return Task {
                rows: position,
                generic_rank: n,
                spans: active,
            };
        }
    }
    let generic_rank = generic_rank_of(&jacobians, n, &active);
    Task {
        rows: active.clone(),
        generic_rank,
        spans: active,
    }
}

/// Flips `v` so that its largest entry (the first, among near-equal ones) is positive: a
/// direction's sign is arbitrary, and a fixed choice makes reports reproducible.
fn with_positive_lead(v: &mut [f64]) {
    let big = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if let Some(lead) = v.iter().find(|x| x.abs() >= big * (1.0 - 1e-9)) {
        if *lead < 0.0 {
            v.iter_mut().for_each(|x| *x = -*x);
        }
    }
}

/// Analyses configuration `q` on `task`; `tol` overrides the rank tolerance.
/// # Examples
///
/// A planar 2R arm, links of length 1 along x (the setup lines are hidden): stretched out
/// (`q2 = 0`) it cannot move its tip along the arm.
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
/// use robokin::singularity::{analyse, default_task};
///
/// let task = default_task(&chain);
/// let report = analyse(&chain, &[0.3, 0.0], &task, None);
/// assert_eq!((report.rank, report.generic_rank), (1, 2));
/// assert!(report.is_singular());
/// // The lost direction is along the arm, (cos 0.3, sin 0.3) in the plane.
/// let d = report.lost_directions[0];
/// assert!((d[0].abs() - 0.3f64.cos()).abs() < 1e-9 && (d[1].abs() - 0.3f64.sin()).abs() < 1e-9);
/// assert_eq!(analyse(&chain, &[0.3, 1.0], &task, None).rank, 2);
/// ```
pub fn analyse<A: Arm + ?Sized>(arm: &A, q: &[f64], task: &Task, tol: Option<f64>) -> Report {
    let n = arm.n();
    let t = task.rows.len();
    let mut j = vec![0.0; 6 * n];
    arm.base_jacobian(q, &mut j);
    let jt = select_rows(&j, n, &task.rows);
    let d = svd(&jt, t, n);
    let tol = tol.unwrap_or_else(|| rank_tol(&d.s, &j, &task.rows, n));
    let rank = rank_of(&d.s, tol);
    let k = d.s.len();
    let condition = if k > 0 && rank == k {
        d.s[0] / d.s[k - 1]
    } else {
        f64::INFINITY
    };
    let lost_directions = (rank..t)
        .map(|c| {
            let mut v = [0.0; 6];
            for (i, &r) in task.rows.iter().enumerate() {
                v[r] = d.u[i * t + c];
            }
            with_positive_lead(&mut v);
            v
        })
        .collect();
    let null_space = (rank..n)
        .map(|c| {
            let mut v: Vec<f64> = (0..n).map(|i| d.v[i * n + c]).collect();
            with_positive_lead(&mut v);
            v
        })
        .collect();
    Report {
        rank,
        generic_rank: task.generic_rank,
        manipulability: d.s.iter().product(),
        singular_values: d.s,
        tol,
        condition,
        lost_directions,
        null_space,
    }
}

/// Manipulability on `rows`: `√det(J Jᵀ)` (t ≤ n) or `√det(Jᵀ J)` (t > n), which is `|det J|`
/// for a square task Jacobian, computed from a QR factorisation so that it is at rounding
/// level at a singularity. `jbuf` holds at least `12 n` values.
pub fn manipulability<A: Arm + ?Sized>(
    arm: &A,
    q: &[f64],
    rows: &[usize],
    jbuf: &mut [f64],
) -> f64 {
    let n = arm.n();
    let t = rows.len();
    let (j, tall) = jbuf.split_at_mut(6 * n);
    arm.base_jacobian(q, j);
    // The task Jacobian in its tall orientation: J_Tᵀ (n × t) when t ≤ n, else J_T (t × n).
    let (m, k) = (t.max(n), t.min(n));
    for (a, &r) in rows.iter().enumerate() {
        for i in 0..n {
            let (row, col) = if t <= n { (i, a) } else { (a, i) };
            tall[row * k + col] = j[r * n + i];
        }
    }
    gram_volume(&mut tall[..m * k], m, k)
}
