//! The solver's vectors, and a spare set of them per thread: a [`Solver`] made for one pose
//! (as the bindings make one per call) takes the vectors its thread's last solver left
//! instead of allocating twenty of them (callgrind, one Python call of `robot.ik`: about
//! 7,000 of its instructions were `malloc`, `calloc` and `free`), boxed, so that making and
//! dropping a solver moves a pointer, not the vectors' headers, and keyed by the joints they
//! were filled for, so that a solver of the same joints (the usual case: one robot, a call a
//! pose) refills nothing.

use super::*;
use std::cell::Cell;
use std::mem::ManuallyDrop;

/// The per-joint (`n`), Jacobian (`6 n`) and matrix (`n²`) vectors of a [`Solver`], and the
/// null-space projection's small system.
pub(super) struct Work {
    /// The kind and limits of each coordinate that the vectors below were filled for.
    joints: Vec<(JointKind, Option<(f64, f64)>)>,
    /// Clamp bounds (±inf where a joint has no limit) and the range of random restarts.
    pub(super) lower: Vec<f64>,
    pub(super) upper: Vec<f64>,
    pub(super) sample: Vec<(f64, f64)>,
    /// Unlimited revolute joints, whose answer is wrapped into (−π, π].
    pub(super) wraps: Vec<bool>,
    /// Revolute joints with limits at least a turn apart (see `clamp_into`).
    pub(super) turns: Vec<bool>,
    /// The middle of the limits (0 without): the start and preference when no q0 is given.
    pub(super) middle: Vec<f64>,
    pub(super) pref: Vec<f64>,
    pub(super) q: Vec<f64>,
    pub(super) trial: Vec<f64>,
    pub(super) best: Vec<f64>,
    pub(super) jac: Vec<f64>,
    pub(super) jac_trial: Vec<f64>,
    pub(super) a: Vec<f64>,
    pub(super) m: Vec<f64>,
    pub(super) g: Vec<f64>,
    pub(super) h: Vec<f64>,
    /// Joints held at a limit in the current step.
    pub(super) held: Vec<bool>,
    /// The null-space step.
    pub(super) null: Vec<f64>,
    /// The `m × m` system of the null-space projection (`m ≤ 6` weighted rows) and its
    /// right-hand side.
    pub(super) jjt: [f64; 36],
    pub(super) y: [f64; 6],
    /// The closed form's solutions ([`Solver::with_closed_form`]), made once per thread and
    /// kept with the vectors: a solver without a closed form neither fills nor moves them
    /// (`hot_loop ik`: about 300 instructions a solve went to their 1.3 kB).
    pub(super) solutions: Option<Box<Solutions>>,
}

impl Default for Work {
    fn default() -> Self {
        Work {
            joints: Vec::new(),
            lower: Vec::new(),
            upper: Vec::new(),
            sample: Vec::new(),
            wraps: Vec::new(),
            turns: Vec::new(),
            middle: Vec::new(),
            pref: Vec::new(),
            q: Vec::new(),
            trial: Vec::new(),
            best: Vec::new(),
            jac: Vec::new(),
            jac_trial: Vec::new(),
            a: Vec::new(),
            m: Vec::new(),
            g: Vec::new(),
            h: Vec::new(),
            held: Vec::new(),
            null: Vec::new(),
            jjt: [0.0; 36],
            y: [0.0; 6],
            solutions: None,
        }
    }
}

thread_local! {
    /// The vectors of the thread's last dropped solver (none before the first).
    static SPARE: Cell<Option<Box<Work>>> = const { Cell::new(None) };
}

/// `v` as `vec![x; len]` would make it, in its own storage when that is large enough.
fn refill<T: Clone>(v: &mut Vec<T>, len: usize, x: T) {
    v.clear();
    v.resize(len, x);
}

impl Work {
    /// The vectors for `n` coordinates, coordinate `i` of the kind and limits `joint(i)`: the
    /// limits, their middle, the kinds of joint, and every other vector of its length. Takes
    /// the thread's spare vectors, refilled only when they were filled for other joints. A
    /// solve writes every scratch value before it reads it (as a solver solving target after
    /// target does), so what an earlier solve left there is never read.
    pub(super) fn for_joints(
        n: usize,
        joint: impl Fn(usize) -> (JointKind, Option<(f64, f64)>),
    ) -> ManuallyDrop<Box<Work>> {
        let mut w = SPARE
            .try_with(Cell::take)
            .ok()
            .flatten()
            .unwrap_or_default();
        let same = w.joints.len() == n && (0..n).all(|i| w.joints[i] == joint(i));
        if !same {
            w.fill(n, joint);
        }
        ManuallyDrop::new(w)
    }

    /// Sets every vector for `n` coordinates of kinds and limits `joint(i)`.
    fn fill(&mut self, n: usize, joint: impl Fn(usize) -> (JointKind, Option<(f64, f64)>)) {
        let w = self;
        w.joints.clear();
        w.joints.extend((0..n).map(&joint));
        refill(&mut w.lower, n, f64::NEG_INFINITY);
        refill(&mut w.upper, n, f64::INFINITY);
        refill(&mut w.wraps, n, false);
        refill(&mut w.turns, n, false);
        refill(&mut w.middle, n, 0.0);
        w.sample.clear();
        for (i, &(kind, limits)) in w.joints.iter().enumerate() {
            match limits {
                Some((lo, hi)) => {
                    (w.lower[i], w.upper[i]) = (lo, hi);
                    w.turns[i] = kind == JointKind::Revolute && hi - lo >= 2.0 * PI;
                    if lo.is_finite() && hi.is_finite() {
                        w.middle[i] = 0.5 * (lo + hi);
                    } else {
                        w.middle[i] = 0.0f64.clamp(lo, hi);
                    }
                }
                None => w.wraps[i] = kind == JointKind::Revolute,
            }
            w.sample.push(sample_range(kind, limits));
        }
        for v in [
            &mut w.pref,
            &mut w.q,
            &mut w.trial,
            &mut w.best,
            &mut w.g,
            &mut w.h,
            &mut w.null,
        ] {
            refill(v, n, 0.0);
        }
        for v in [&mut w.jac, &mut w.jac_trial] {
            refill(v, 6 * n, 0.0);
        }
        for v in [&mut w.a, &mut w.m] {
            refill(v, n * n, 0.0);
        }
        refill(&mut w.held, n, false);
    }
}

impl Drop for Solver<'_> {
    /// Leaves the vectors to the thread's next solver.
    fn drop(&mut self) {
        // SAFETY: `self.w` is not used after this, and its drop glue does nothing (a
        // `ManuallyDrop`): the box is moved out once.
        let w = unsafe { ManuallyDrop::take(&mut self.w) };
        // At the thread's exit the spare may be gone already: the vectors are freed then.
        let _ = SPARE.try_with(|s| s.set(Some(w)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{chain_from_dh, Convention, DhRow};

    /// A spatial 3R arm, every joint within `limits`.
    fn arm(limits: Option<(f64, f64)>) -> Chain {
        let rows: Vec<DhRow> = [(0.3, 0.2, 1.1), (0.1, 0.5, -0.4), (0.0, 0.4, 0.9)]
            .iter()
            .map(|&(d, a, alpha)| DhRow {
                kind: Some(JointKind::Revolute),
                theta: 0.2,
                d,
                a,
                alpha,
                limits,
                name: String::new(),
            })
            .collect();
        let id = Transform::IDENTITY;
        chain_from_dh(&rows, Convention::Standard, id, id).unwrap()
    }

    /// A solver takes the vectors its thread's last solver left; made for other joints
    /// between two solves of the same arm, it refills them: the arm's answer is the same
    /// bits, within its own limits, and the other arm's solve is that of a fresh thread.
    #[test]
    fn spare_vectors_are_refilled_for_other_joints() {
        let (limited, free) = (arm(Some((-0.5, 1.2))), arm(None));
        let target = fk(&limited, &[0.4, -0.3, 0.9]);
        let solve = |chain: &Chain| {
            let mut q = [0.0; 3];
            let mut s = Solver::new(chain, [1.0, 1.0, 1.0, 0.0, 0.0, 0.0], 3).unwrap();
            let r = s.solve(&target, None, &Options::default(), &mut q).unwrap();
            (r, q)
        };
        let first = solve(&limited);
        assert!(first.0.success() && first.1.iter().all(|x| (-0.5..=1.2).contains(x)));
        // On a thread of its own, the unlimited arm's solve starts from empty vectors.
        let fresh = std::thread::scope(|s| s.spawn(|| solve(&free)).join().unwrap());
        assert_eq!(solve(&free), fresh);
        assert_eq!(solve(&limited), first);
    }
}
