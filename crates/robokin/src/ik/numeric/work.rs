//! The solver's vectors, and a spare set of them per thread: a [`Solver`] made for one pose
//! (as the bindings make one per call) takes the vectors its thread's last solver left, sized
//! and filled afresh, instead of allocating twenty of them (callgrind, one Python call of
//! `robot.ik`: about 7,000 of its instructions were `malloc`, `calloc` and `free`).

use super::*;
use std::cell::Cell;

/// The per-joint (`n`), Jacobian (`6 n`) and matrix (`n²`) vectors of a [`Solver`].
#[derive(Default)]
pub(super) struct Work {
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
    /// The closed form's solutions ([`Solver::with_closed_form`]), made once per thread and
    /// kept with the vectors: a solver without a closed form neither fills nor moves them
    /// (`hot_loop ik`: about 300 instructions a solve went to their 1.3 kB).
    pub(super) solutions: Option<Box<Solutions>>,
}

thread_local! {
    /// The vectors of the thread's last dropped solver (empty before the first).
    static SPARE: Cell<Work> = Cell::new(Work::default());
}

/// `v` as `vec![x; len]` would make it, in its own storage when that is large enough.
fn refill<T: Clone>(v: &mut Vec<T>, len: usize, x: T) {
    v.clear();
    v.resize(len, x);
}

impl Work {
    /// The vectors for `n` coordinates, coordinate `i` of the kind and limits `joint(i)`,
    /// every value set as by a new allocation: the limits, their middle (also the
    /// preference), the kinds of joint, zeros elsewhere. Reuses the thread's spare vectors.
    pub(super) fn for_joints(
        n: usize,
        joint: impl Fn(usize) -> (JointKind, Option<(f64, f64)>),
    ) -> Work {
        let mut w = SPARE.try_with(Cell::take).unwrap_or_default();
        refill(&mut w.lower, n, f64::NEG_INFINITY);
        refill(&mut w.upper, n, f64::INFINITY);
        refill(&mut w.wraps, n, false);
        refill(&mut w.turns, n, false);
        refill(&mut w.middle, n, 0.0);
        w.sample.clear();
        for i in 0..n {
            let (kind, limits) = joint(i);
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
        w.pref.clone_from(&w.middle);
        for v in [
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
        w
    }
}

impl Drop for Solver<'_> {
    /// Leaves the vectors to the thread's next solver.
    fn drop(&mut self) {
        let w = std::mem::take(&mut self.w);
        // At the thread's exit the spare may be gone already: the vectors are freed then.
        let _ = SPARE.try_with(|s| s.set(w));
    }
}
