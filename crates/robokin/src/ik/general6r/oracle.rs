//! A dense multi-start Newton search for the solutions of a six-joint chain's pose: the
//! independent oracle of the general 6R tests (issue #17: "the solution set equals the set
//! of distinct converged solutions of a dense multi-start numeric search").
//!
//! Nothing of the elimination is used: the pose and the Jacobian are the chain's own
//! ([`jacobian_into`], base frame, rows `[v; ω]` at the tool origin). From each start `q` (uniform
//! in each joint's [`Joint::sample_range`](crate::Joint::sample_range), a seeded stream: the joint
//! limits, for a prismatic joint the box of its slide, which should be finite, as the Python
//! binding requires), Newton steps solve `J Δq = e` exactly (6 × 6, partial pivoting),
//! `e = (p* − p, log(R* Rᵀ))`, each step clamped to [`MAX_STEP`] in its largest joint and halved until the
//! error `max(‖p* − p‖, ‖log(R* Rᵀ)‖)` (metres, radians) decreases. A start that does not decrease,
//! or is still far from the pose after some steps (outside every basin of quadratic convergence,
//! see [`ABANDON`]), is abandoned; one at or below the tolerance is a solution. The distinct
//! solutions (revolute angles wrapped to `(−π, π]`, prismatic coordinates as they are: Newton steps
//! may leave the start box) are kept.
//!
//! # Examples
//!
//! ```
//! # use robokin::{chain_from_dh, Convention, DhRow, JointKind, Transform};
//! # let dh = [(0.2, 0.3, 0.7), (0.1, 0.4, 1.1), (-0.1, 0.3, 0.5)];
//! # let dh = [dh[0], dh[1], dh[2], (0.3, 0.2, 1.2), (0.1, 0.2, 0.9), (0.1, 0.1, 0.4)];
//! # let rows: Vec<DhRow> = dh.iter().map(|&(d, a, alpha)| DhRow {
//! #     kind: Some(JointKind::Revolute), theta: 0.0, d, a, alpha, limits: None, name: String::new(),
//! # }).collect();
//! # let id = Transform::IDENTITY;
//! # let chain = chain_from_dh(&rows, Convention::Standard, id, id).unwrap();
//! use robokin::ik::general6r::oracle::{search, Found, Search};
//! use robokin::kinematics::fk;
//!
//! let q = [0.3, -1.2, 0.8, 2.0, -0.4, 1.1];
//! let mut found = Found::default();
//! search(&chain, &fk(&chain, &q), Search { starts: 2_000, seed: 1, tol: 1e-12 }, &mut found);
//! let near = |s: &[f64; 6]| s.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-8);
//! assert!(found.as_slice().iter().any(near));
//! ```

use crate::kinematics::jacobian_into;
use crate::model::{Chain, JointKind};
use crate::rng::SplitMix64;
use crate::spatial::{rotation_log, Transform};
use crate::Frame;
use std::f64::consts::{PI, TAU};

/// The most distinct solutions kept a pose (a 6R pose has at most 16).
pub const MAX_FOUND: usize = 64;

/// Newton steps at most from one start.
pub const ITERATIONS: usize = 30;
/// After `ABANDON[k].0` steps a start whose error is still above `ABANDON[k].1` (metres,
/// radians) is dropped: inside a basin of quadratic convergence the error falls from 1e-2 to
/// rounding in four steps.
pub const ABANDON: [(usize, f64); 3] = [(5, 1e-1), (8, 1e-2), (16, 1e-6)];
/// The largest joint change of one step (radians, or metres for a prismatic joint).
pub const MAX_STEP: f64 = 0.7;
/// Two solutions closer than this in every joint (modulo 2π for revolute joints) are one.
pub const SAME: f64 = 1e-7;

/// How to search: `starts` random starts from the stream of `seed`; a result whose error is
/// at most `tol` is a solution.
#[derive(Clone, Copy, Debug)]
pub struct Search {
    pub starts: usize,
    pub seed: u64,
    pub tol: f64,
}

/// The distinct solutions found, and how many starts converged.
#[derive(Clone, Debug)]
pub struct Found {
    pub q: [[f64; 6]; MAX_FOUND],
    pub count: usize,
    pub converged: usize,
}

impl Default for Found {
    fn default() -> Self {
        Found {
            q: [[0.0; 6]; MAX_FOUND],
            count: 0,
            converged: 0,
        }
    }
}

impl Found {
    pub fn as_slice(&self) -> &[[f64; 6]] {
        &self.q[..self.count]
    }
}

/// The error `(p* − p, log(R* Rᵀ))` of `t` against `target`, and its size.
fn residual(target: &Transform, t: &Transform) -> ([f64; 6], f64) {
    let dp: [f64; 3] = std::array::from_fn(|i| target.p[i] - t.p[i]);
    let rel: [[f64; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| (0..3).map(|k| target.r[i][k] * t.r[j][k]).sum())
    });
    let w = rotation_log(&rel);
    let norm = |v: [f64; 3]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let size = norm(dp).max(norm(w));
    ([dp[0], dp[1], dp[2], w[0], w[1], w[2]], size)
}

/// Solves `a x = b` (6 × 6, row-major) in place into `b` by Gaussian elimination with partial
/// pivoting; false when a pivot is zero or not finite.
fn solve6(a: &mut [f64; 36], b: &mut [f64; 6]) -> bool {
    for c in 0..6 {
        let p = (c..6)
            .max_by(|&i, &j| a[6 * i + c].abs().total_cmp(&a[6 * j + c].abs()))
            .unwrap_or(c);
        let pivot = a[6 * p + c];
        if pivot == 0.0 || !pivot.is_finite() {
            return false;
        }
        if p != c {
            for k in 0..6 {
                a.swap(6 * p + k, 6 * c + k);
            }
            b.swap(p, c);
        }
        for r in c + 1..6 {
            let f = a[6 * r + c] / pivot;
            for k in c..6 {
                a[6 * r + k] -= f * a[6 * c + k];
            }
            b[r] -= f * b[c];
        }
    }
    for c in (0..6).rev() {
        let s: f64 = (c + 1..6).map(|k| a[6 * c + k] * b[k]).sum();
        b[c] = (b[c] - s) / a[7 * c];
    }
    b.iter().all(|x| x.is_finite())
}

/// Newton's iteration from `q`: the solution it converges to, or `None`.
fn descend(chain: &Chain, target: &Transform, tol: f64, mut q: [f64; 6]) -> Option<[f64; 6]> {
    let mut jac = [0.0; 36];
    let (mut e, mut size) = residual(target, &jacobian_into(chain, &q, Frame::Base, &mut jac));
    for step in 0..ITERATIONS {
        if size <= tol {
            return Some(q);
        }
        if ABANDON
            .iter()
            .any(|&(at, above)| step == at && size > above)
        {
            return None;
        }
        let mut a = jac;
        let mut d = e;
        if !solve6(&mut a, &mut d) {
            return None;
        }
        let big = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if big > MAX_STEP {
            d.iter_mut().for_each(|x| *x *= MAX_STEP / big);
        }
        // Halved until the error decreases (the first try nearly always does: its Jacobian,
        // computed with the pose, is the next step's).
        let mut improved = false;
        for _ in 0..4 {
            let next: [f64; 6] = std::array::from_fn(|i| q[i] + d[i]);
            let mut jn = [0.0; 36];
            let (en, sn) = residual(target, &jacobian_into(chain, &next, Frame::Base, &mut jn));
            if sn < size {
                (q, jac, e, size) = (next, jn, en, sn);
                improved = true;
                break;
            }
            d.iter_mut().for_each(|x| *x *= 0.5);
        }
        if !improved {
            break;
        }
    }
    (size <= tol).then_some(q)
}

/// The distinct solutions of `fk(q) = target` that the search of `opts` finds, into `out`. A
/// chain of other than six joints finds none.
pub fn search(chain: &Chain, target: &Transform, opts: Search, out: &mut Found) {
    out.count = 0;
    out.converged = 0;
    if chain.n() != 6 {
        return;
    }
    let joints = chain.joints();
    let ranges: [(f64, f64); 6] = std::array::from_fn(|i| joints[i].sample_range());
    let revolute: [bool; 6] = std::array::from_fn(|i| joints[i].kind == JointKind::Revolute);
    let mut rng = SplitMix64::new(opts.seed);
    for _ in 0..opts.starts {
        let start: [f64; 6] = std::array::from_fn(|i| {
            let (lo, hi) = ranges[i];
            lo + (hi - lo) * rng.next_f64()
        });
        let Some(mut q) = descend(chain, target, opts.tol, start) else {
            continue;
        };
        out.converged += 1;
        for (x, &r) in q.iter_mut().zip(&revolute) {
            if r {
                *x = PI - (PI - *x).rem_euclid(TAU);
            }
        }
        let same = |s: &[f64; 6]| {
            (0..6).all(|i| {
                let d = (s[i] - q[i]).abs();
                let d = if revolute[i] { d.min(TAU - d) } else { d };
                d <= SAME
            })
        };
        if out.count < MAX_FOUND && !out.as_slice().iter().any(same) {
            out.q[out.count] = q;
            out.count += 1;
        }
    }
}
