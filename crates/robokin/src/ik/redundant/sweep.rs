//! The closed-form solution of a redundant arm nearest a preferred configuration `q0`: the
//! free joint swept outward from `q0`'s own value, the exact solutions within the limits
//! at each value handed to the caller's distance (see [`Redundant::sweep`]).
//!
//! A solution at the value `v` is at least `(v − v0)²` from `q0` in the distance
//! `Σ (q_i − q0_i)²` (revolute joints of a turn or more: at least `wrap(v − v0)²`), so the
//! coarse sweep outward stops at the first value whose bound reaches the best distance found.
//! With `f(v)` the least distance of the solutions at `v` (∞ without one), it visits:
//!
//! 1. `v0` itself, then `v0 ± δ/32`, `± δ/8`, `± δ/2` (q0's own branch can end at a fold of
//!    the self-motion just beside `v0`, where the swept joint turns back), then `v0 ± k δ` for
//!    `k = 1, 2, …` with `δ` = [`COARSE`] of the joint's range, each value only while the
//!    bound is below the best distance and the value in the range;
//! 2. when that found nothing, the whole range at `δ / 8` (poses reachable on a narrow window
//!    of the free joint);
//! 3. around the best value `v*` so far, a pattern search: `v* ± h / 2`, `h` the step that
//!    found it, then `v* ± h / 4` around the best of those, … ([`HALVINGS`] rounds of two
//!    solves, down to `h / 512`): the local minimum of the distance along the self-motion
//!    near `v*`, to that resolution (the least distance over the branches is continuous but
//!    has kinks where the nearest branch changes, which the search does not mind).
//!
//! The answer is the nearest solution among the values visited: near `q0` (a tracking start)
//! a handful of solves, from a distant `q0` two dozen.

use super::*;
use crate::kinematics::fk;
use crate::rng::SplitMix64;
use std::f64::consts::{PI, TAU};

/// The sample poses by which [`Redundant::for_arm`] picks the free joint.
const PICK_POSES: usize = 64;

/// The coarse step as a share of the free joint's range: 1/12 (0.48 rad for the Panda's q5).
pub const COARSE: f64 = 1.0 / 12.0;
/// The short steps tried around `v0` first, as shares of the coarse step.
const LADDER: [f64; 3] = [1.0 / 32.0, 1.0 / 8.0, 1.0 / 2.0];
/// The fine step of the whole-range sweep, as a share of the coarse one.
const FINE: f64 = 1.0 / 8.0;
/// Rounds of the pattern search around the best value (two solves each): the step ends at
/// `h / 2⁹`.
pub const HALVINGS: usize = 8;
/// The most values the coarse sweep remembers (`2 / COARSE + 1` visit the whole range).
const SEEN: usize = 32;

impl Redundant {
    /// The free-joint solver `robot.ik` sweeps on a 7-joint arm: of the joints whose locked
    /// chain has a closed form on the whole pose other than the general 6R elimination (tens
    /// of times slower per value), the one whose locked chain, at the middle of the joint's
    /// range, solves the most of [`PICK_POSES`] poses of random configurations within the
    /// limits (a fixed stream: the choice depends on the arm only); ties go to the lower
    /// index. `None` when no joint qualifies. The Panda gets q5 (71 % of random poses at
    /// q5's middle against 37 % for q7), the KUKA iiwa and LWR4 q3 (96 %).
    pub fn for_arm(chain: &Chain) -> Option<Redundant> {
        if chain.n() != MAX_FREE_JOINTS {
            return None;
        }
        let mut rng = SplitMix64::new(0);
        let mut q = [0.0; MAX_FREE_JOINTS];
        let poses: Vec<Transform> = (0..PICK_POSES)
            .map(|_| {
                for (x, joint) in q.iter_mut().zip(chain.joints()) {
                    let (lo, hi) = joint.sample_range();
                    *x = lo + (hi - lo) * rng.next_f64();
                }
                fk(chain, &q)
            })
            .collect();
        let mut out = FreeSolutions::default();
        let mut best: Option<(usize, Redundant)> = None;
        for j in 0..chain.n() {
            let Ok(solver) = Redundant::new(chain, j) else {
                continue;
            };
            if solver.family().reduced() || solver.family() == Family::General6R {
                continue;
            }
            let (lo, hi) = chain.joints()[j].sample_range();
            let v = 0.5 * (lo + hi);
            let score = poses
                .iter()
                .filter(|t| {
                    solver
                        .solve(t, v, Options { limits: true }, &mut out)
                        .is_ok()
                        && out.as_slice().iter().any(|s| s.exact)
                })
                .count();
            if best.as_ref().is_none_or(|(b, _)| score > *b) {
                best = Some((score, solver));
            }
        }
        best.map(|(_, solver)| solver)
    }

    /// The range a sweep covers: the free joint's limits, or a turn centred on `v0` for an
    /// unlimited revolute joint (the sampling range for a prismatic one).
    fn sweep_range(&self, v0: f64) -> (f64, f64) {
        let joint = &self.chain.joints()[self.joint];
        match (joint.limits, joint.kind) {
            (Some((lo, hi)), _) if lo.is_finite() && hi.is_finite() => (lo, hi),
            (None, JointKind::Revolute) => (v0 - PI, v0 + PI),
            _ => joint.sample_range(),
        }
    }

    /// Sweeps the free joint outward from `v0` (as the module's text says) and hands every exact
    /// solution within the limits of the pose `t`, as a whole configuration (`n` values), to
    /// `visit`, which returns its distance to the caller's preference (and keeps the nearest).
    /// `turns`: the free joint's value counts modulo whole turns in that distance. True when some
    /// value gave a solution. `out` is the scratch of the solves.
    ///
    /// # Examples
    ///
    /// A 3R planar arm (links of length 1), joint 2 free: the solution nearest `q0` (Euclidean
    /// distance) of a tool point, found without a numeric search (the setup lines are hidden).
    ///
    /// ```
    /// # use robokin::{chain_from_dh, Convention, DhRow, JointKind, Transform};
    /// # let row = DhRow {
    /// #     kind: Some(JointKind::Revolute),
    /// #     theta: 0.0,
    /// #     d: 0.0,
    /// #     a: 1.0,
    /// #     alpha: 0.0,
    /// #     limits: Some((-3.0, 3.0)),
    /// #     name: String::new(),
    /// # };
    /// # let (rows, id) = (vec![row.clone(), row.clone(), row], Transform::IDENTITY);
    /// # let chain = chain_from_dh(&rows, Convention::Standard, id, id).unwrap();
    /// use robokin::ik::redundant::{FreeSolutions, Redundant};
    /// use robokin::kinematics::fk;
    ///
    /// let solver = Redundant::new(&chain, 1).unwrap();
    /// let q = [0.3, 0.4, -0.5];
    /// let t = fk(&chain, &q);
    /// let q0 = [0.35, 0.3, -0.45];
    /// let (mut best, mut best_d) = (vec![], f64::INFINITY);
    /// let found = solver.sweep(&t, q0[1], false, &mut FreeSolutions::default(), |s| {
    ///     let d: f64 = s.iter().zip(&q0).map(|(a, b)| (a - b) * (a - b)).sum();
    ///     if d < best_d {
    ///         (best, best_d) = (s.to_vec(), d);
    ///     }
    ///     d
    /// });
    /// assert!(found);
    /// // Every solution reproduces the tool point, and the nearest is at least as near as q.
    /// let p = fk(&chain, &best).p;
    /// assert!((p[0] - t.p[0]).abs() < 1e-9 && (p[1] - t.p[1]).abs() < 1e-9);
    /// let dq: f64 = q.iter().zip(&q0).map(|(a, b)| (a - b) * (a - b)).sum();
    /// assert!(best_d <= dq + 1e-6);
    /// ```
    pub fn sweep(
        &self,
        t: &Transform,
        v0: f64,
        turns: bool,
        out: &mut FreeSolutions,
        mut visit: impl FnMut(&[f64]) -> f64,
    ) -> bool {
        let (lo, hi) = self.sweep_range(v0);
        let c = v0.clamp(lo, hi);
        let delta = (hi - lo) * COARSE;
        let n = self.n();
        let mut seen = [(f64::NAN, f64::INFINITY); SEEN];
        let mut count = 0;
        // f(v): the least distance of the exact solutions at v, each handed to `visit`.
        let mut at = |v: f64| -> f64 {
            if let Some(&(_, f)) = seen[..count].iter().find(|(x, _)| *x == v) {
                return f;
            }
            let mut least = f64::INFINITY;
            // A value without a family for the locked chain has no solution.
            if (lo..=hi).contains(&v) && self.solve(t, v, Options { limits: true }, out).is_ok() {
                for s in out.as_slice().iter().filter(|s| s.exact) {
                    least = least.min(visit(&s.q[..n]));
                }
            }
            if count < SEEN {
                seen[count] = (v, least);
                count += 1;
            }
            least
        };
        // The least distance any solution at `v` can have.
        let bound = |v: f64| {
            let dv = if turns { wrap_turn(v - v0) } else { v - v0 };
            dv * dv
        };
        // 1. Outward from v0: a ladder of short steps (a fold of the self-motion next to q0,
        // where q0's branch ends, is seen), then the coarse step, while the bound allows.
        let mut best = (c, at(c));
        for step in LADDER.map(|x| x * delta) {
            for v in [c + step, c - step] {
                if bound(v) < best.1 {
                    let f = at(v);
                    if f < best.1 {
                        best = (v, f);
                    }
                }
            }
        }
        for k in 1.. {
            let (up, down) = (c + k as f64 * delta, c - k as f64 * delta);
            if (up > hi && down < lo) || bound(up).min(bound(down)) >= best.1 {
                break;
            }
            for v in [up, down] {
                let f = at(v);
                if f < best.1 {
                    best = (v, f);
                }
            }
        }
        // 2. Nothing: the whole range, finer.
        let mut h = delta;
        if !best.1.is_finite() {
            h = delta * FINE;
            let steps = ((hi - lo) / h).ceil() as usize;
            for i in 0..=steps {
                let v = (lo + i as f64 * h).min(hi);
                let f = at(v);
                if f < best.1 {
                    best = (v, f);
                }
            }
            if !best.1.is_finite() {
                return false;
            }
        }
        // 3. Around the best value: a pattern search, the step halved each round.
        let mut step = h / 2.0;
        for _ in 0..HALVINGS {
            let centre = best.0;
            for v in [centre + step, centre - step] {
                let f = at(v);
                if f < best.1 {
                    best = (v, f);
                }
            }
            step /= 2.0;
        }
        true
    }
}

/// `x` moved by whole turns into [−π, π].
fn wrap_turn(x: f64) -> f64 {
    x - TAU * (x / TAU).round()
}
