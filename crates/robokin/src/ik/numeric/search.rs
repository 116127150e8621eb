//! One attempt of the search: damped Gauss–Newton steps with Nielsen's damping rule, the
//! box of the joint limits, the null-space pull of a redundant arm.

use super::*;

/// The initial damping relative to the largest diagonal entry of `Jᵀ W J` at the start of an
/// attempt. Madsen, Nielsen and Tingleff suggest a small `τ` for a start believed close to the
/// solution and 10⁻³ or more otherwise; the middle of the limits or a random restart is far
/// from it, and a larger first damping there keeps the first steps short until the gain
/// ratio has shown the linear model to hold. Iterations per target (`examples/ik_search_stats.rs`, default options), τ = 10⁻³
/// → 2·10⁻², both with [`FLAT_GAIN`]: the UR5 14.85 → 13.73 and 18.48 → 17.14 on its two
/// sets of targets, random 6R arms 27.20 → 23.20, random 7R arms 24.47 → 20.13, every
/// target converging. 3·10⁻², 5·10⁻² and 10⁻¹ were within 4 % of 2·10⁻² on every set;
/// 10⁻² up to 8 % and 3·10⁻³ up to 13 % above it.
pub(super) const TAU: f64 = 2e-2;

/// An attempt has stalled when `F` has not halved within this many iterations (see
/// [`Solver::attempt`])...
pub(super) const STALL_WINDOW: usize = 8;

/// ... or `λ` has grown beyond this multiple of `1 + max diag(Jᵀ W J)`...
pub(super) const LAMBDA_MAX: f64 = 1e12;

/// ... or a step was taken, at a damping below [`FLAT_DAMPING`] times the attempt's initial
/// `max diag(Jᵀ W J)` (close to a Gauss–Newton step), whose predicted decrease of `F` was
/// below this fraction of `F`: the linear model itself says that little more is to be had
/// here, a minimum with a residual (a step towards a zero of the error predicts a decrease of
/// about `F`). Such attempts used to run on for the [`STALL_WINDOW`] before their restart.
/// Iterations per target at τ = 10⁻³ (`examples/ik_search_stats.rs`) without → with the test:
/// the UR5 15.29 → 14.85 and 19.77 → 18.48, random 6R arms 30.55 → 27.20, random 7R arms
/// 25.13 → 24.47, every target converging. At τ = 2·10⁻², fractions of 0.02 and 0.1 were
/// within 3 % of 0.05, and the test required on two taken steps in a row saved about two
/// thirds as much as on one.
pub(super) const FLAT_GAIN: f64 = 0.05;

/// See [`FLAT_GAIN`].
pub(super) const FLAT_DAMPING: f64 = 0.1;

/// Below this `F` (an error of about 10⁻⁵), a step whose gain ratio exceeds 3/4 divides `λ`
/// by a further [`GAUSS_NEWTON_DROP`]: the attempt is in the basin of its solution, where
/// Gauss–Newton steps converge quadratically, and Nielsen's factor of at most 3 per step
/// left about one iteration more per solve (UR5 targets, a Python model of the search:
/// 13.7 iterations per converged first attempt before, 13.1 after, the same restarts).
pub(super) const GAUSS_NEWTON_F: f64 = 1e-10;

/// See [`GAUSS_NEWTON_F`].
pub(super) const GAUSS_NEWTON_DROP: f64 = 1e-2;

/// Null-space steps stop when `F` is below this (an error of about 10⁻²).
pub(super) const NULL_SPACE_MIN_F: f64 = 0.5e-4;

/// `[p* − p; log(R* Rᵀ)]`.
#[inline(always)]
pub(super) fn pose_error(target: &Transform, t: &Transform) -> [f64; 6] {
    let (a, b) = (&target.r, &t.r);
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = a[i][0] * b[j][0] + a[i][1] * b[j][1] + a[i][2] * b[j][2];
        }
    }
    let w = rotation_log_series(&m);
    [
        target.p[0] - t.p[0],
        target.p[1] - t.p[1],
        target.p[2] - t.p[2],
        w[0],
        w[1],
        w[2],
    ]
}

/// Projects `x` into the box `[lower, upper]`. A revolute joint whose limits span a full turn
/// or more (`turns`) is first moved by whole turns, the same pose, rather than stopped at a
/// wall it could pass (a UR's ±2π).
/// Returns whether it moved any value.
pub(super) fn clamp_into(x: &mut [f64], lower: &[f64], upper: &[f64], turns: &[bool]) -> bool {
    const TURN: f64 = 2.0 * PI;
    let mut moved = false;
    for (((xi, &lo), &hi), &turn) in x.iter_mut().zip(lower).zip(upper).zip(turns) {
        if *xi > hi || *xi < lo {
            moved = true;
            if turn && *xi > hi {
                *xi -= TURN * ((*xi - hi) / TURN).ceil();
            } else if turn && *xi < lo {
                *xi += TURN * ((lo - *xi) / TURN).ceil();
            }
            *xi = xi.clamp(lo, hi);
        }
    }
    moved
}

/// Whether some `q[i]` is at (or beyond) its limit `lower[i]` or `upper[i]`: the joints
/// that a step may have to hold (see [`Solver::damped_step`]).
#[inline(always)]
fn at_a_limit(q: &[f64], lower: &[f64], upper: &[f64]) -> bool {
    let mut at = false;
    for i in 0..q.len() {
        at |= q[i] <= lower[i] || q[i] >= upper[i];
    }
    at
}

/// Entry `(i, k)` of the symmetric `n × n` matrix `a` of which only the lower triangle is
/// set.
#[inline(always)]
fn sym(a: &[f64], n: usize, i: usize, k: usize) -> f64 {
    if k <= i {
        a[i * n + k]
    } else {
        a[k * n + i]
    }
}

/// How an attempt ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum End {
    Converged,
    Stalled,
    OutOfIterations,
}

impl Solver<'_> {
    /// Position and orientation error norms over the weighted rows.
    pub(super) fn error_norms(&self, e: &[f64; 6]) -> (f64, f64) {
        self.norms(e, true)
    }

    /// The position and orientation norms of `e` on the rows the mask leaves out.
    pub(super) fn off_task_norms(&self, e: &[f64; 6]) -> (f64, f64) {
        self.norms(e, false)
    }

    /// The position and orientation norms of `e` on the weighted rows (`weighted`) or on
    /// the others.
    fn norms(&self, e: &[f64; 6], weighted: bool) -> (f64, f64) {
        let part = |rows: std::ops::Range<usize>| {
            // A fold from +0 (an empty float sum is −0, whose root prints as "-0").
            rows.filter(|&r| (self.weights[r] > 0.0) == weighted)
                .fold(0.0, |s, r| s + e[r] * e[r])
                .sqrt()
        };
        (part(0..3), part(3..6))
    }

    /// The merit `F = ½ eᵀ W e` of `e` and whether both its error norms are at most `tol`.
    /// With unit weights (the full pose) the six squares serve both, summed in the order of
    /// the general case (the same bits).
    #[inline(always)]
    pub(super) fn evaluate(&self, e: &[f64; 6], tol: f64) -> (f64, bool) {
        if self.unit_weights {
            let sq = e.map(|x| x * x);
            let position = sq[0] + sq[1] + sq[2];
            let orientation = sq[3] + sq[4] + sq[5];
            let f = 0.5 * (((position + sq[3]) + sq[4]) + sq[5]);
            return (f, position.sqrt() <= tol && orientation.sqrt() <= tol);
        }
        let f = 0.5 * (0..6).map(|r| self.weights[r] * e[r] * e[r]).sum::<f64>();
        let (pe, oe) = self.error_norms(e);
        (f, pe <= tol && oe <= tol)
    }

    /// `A = Jᵀ W J` (its lower triangle, `k ≤ i`: all that the Cholesky kernel and
    /// [`sym`] read) and `g = Jᵀ W e` from `self.w.jac` (the Jacobian at `self.w.q`) and `e`.
    /// `n` is the chain's joint count (a constant in [`Solver::attempt`]'s copies).
    #[inline(always)]
    pub(super) fn normal_equations(&mut self, n: usize, e: &[f64; 6]) {
        if self.unit_weights {
            // `1 × x` is `x`: the products by the weights fold away.
            self.normal_equations_by(n, e, |_| 1.0);
        } else {
            let w = self.weights;
            self.normal_equations_by(n, e, |r| w[r]);
        }
    }

    /// [`Solver::normal_equations`] with the weight of row `r` `weight(r)`.
    #[inline(always)]
    fn normal_equations_by(&mut self, n: usize, e: &[f64; 6], weight: impl Fn(usize) -> f64) {
        let w = &mut **self.w;
        let jac = &w.jac[..6 * n];
        let (a, g) = (&mut w.a[..n * n], &mut w.g[..n]);
        // Entry by entry, its six row terms `(w_r J_ri) J_rk` summed in a register in the
        // order r = 0..5, with `w_r J_ri` once per joint `i`; the loop over `k` runs over `0..n`
        // with the triangle chosen by a test, so that a constant `n` unrolls it (see `small`).
        for i in 0..n {
            let wj: [f64; 6] = std::array::from_fn(|r| weight(r) * jac[r * n + i]);
            let mut gi = wj[0] * e[0];
            for r in 1..6 {
                gi += wj[r] * e[r];
            }
            g[i] = gi;
            for k in 0..n {
                if k <= i {
                    let mut s = wj[0] * jac[k];
                    for r in 1..6 {
                        s += wj[r] * jac[r * n + k];
                    }
                    a[i * n + k] = s;
                }
            }
        }
    }

    /// The damped step `h = (A + λ I)⁻¹ g`, solved again with the joints held that sit at a
    /// limit and would be pushed through it (the active set of the box constraints), so that
    /// the others still move. `None` when the system is not positive definite, else whether
    /// a joint was held. Reads and writes the lower triangles only. `at_limit`: some joint
    /// of `self.w.q` is at a limit (else none can be held, and none is tested).
    #[inline(always)]
    pub(super) fn damped_step(&mut self, n: usize, lambda: f64, at_limit: bool) -> Option<bool> {
        let w = &mut **self.w;
        let (m, h, held) = (&mut w.m[..n * n], &mut w.h[..n], &mut w.held[..n]);
        let (a, g, q) = (&w.a[..n * n], &w.g[..n], &w.q[..n]);
        let (lower, upper) = (&w.lower[..n], &w.upper[..n]);
        let mut any = false;
        // The entries of `A + λ I`, read by the kernel where it needs them (no copy).
        let damped = |i: usize, k: usize| {
            if i == k {
                a[i * n + i] + lambda
            } else {
                a[i * n + k]
            }
        };
        for pass in 0..2 {
            h.copy_from_slice(g);
            // The inlined kernel, so that a constant `n` unrolls it; `m` takes the factor.
            let solved = if pass == 0 {
                cholesky_solve_entries(|_, i, k| damped(i, k), m, n, h, 0.0) == 0
            } else {
                // The held joints' rows and columns those of the identity, their steps 0.
                for i in (0..n).filter(|&i| held[i]) {
                    h[i] = 0.0;
                }
                let entry = |i: usize, k: usize| match (held[i] || held[k], i == k) {
                    (false, _) => damped(i, k),
                    (true, diagonal) => f64::from(u8::from(diagonal)),
                };
                cholesky_solve_entries(|_, i, k| entry(i, k), m, n, h, 0.0) == 0
            };
            if !solved {
                return None;
            }
            if pass == 0 {
                if !at_limit {
                    break;
                }
                for i in 0..n {
                    held[i] = (q[i] <= lower[i] && h[i] < 0.0) || (q[i] >= upper[i] && h[i] > 0.0);
                    any |= held[i];
                }
                if !any {
                    break;
                }
            }
        }
        Some(any)
    }

    /// The decrease of `F` that the linear model predicts for the step from `self.w.q` to
    /// `self.w.trial`, `L(0) − L(d) = dᵀ g − ½ dᵀ A d` (`d = trial − q`). When `d` is the
    /// damped step `h` itself (`solved`: no clamp, no held joint, no null-space part),
    /// `(A + λ I) h = g` gives `A h = g − λ h` and so `½ (hᵀ g + λ hᵀ h)`: two dot products
    /// instead of a matrix–vector product (the form Madsen, Nielsen and Tingleff give for
    /// the gain ratio's denominator).
    #[inline(always)]
    fn predicted_decrease(&self, n: usize, lambda: f64, solved: bool) -> f64 {
        let (a, g) = (&self.w.a[..n * n], &self.w.g[..n]);
        if solved {
            let h = &self.w.h[..n];
            let (mut hg, mut hh) = (0.0, 0.0);
            for i in 0..n {
                hg += h[i] * g[i];
                hh += h[i] * h[i];
            }
            return 0.5 * (hg + lambda * hh);
        }
        let (trial, q) = (&self.w.trial[..n], &self.w.q[..n]);
        let mut predicted = 0.0;
        for i in 0..n {
            let d = trial[i] - q[i];
            let mut ad = 0.0;
            for k in 0..n {
                ad += sym(a, n, i, k) * (trial[k] - q[k]);
            }
            predicted += d * (g[i] - 0.5 * ad);
        }
        predicted
    }

    /// `self.w.null = ½ N (q_pref − q)` at the current linearisation; false when the projection
    /// cannot be formed (then no null-space step is taken).
    pub(super) fn null_step(&mut self) -> bool {
        let ws = &mut **self.w;
        let n = self.kin.n();
        let (jac, w) = (&ws.jac, &self.weights);
        let mut rows = [0usize; 6];
        let mut m = 0;
        for (r, &wr) in w.iter().enumerate() {
            if wr > 0.0 {
                rows[m] = r;
                m += 1;
            }
        }
        let rows = &rows[..m];
        for (i, d) in ws.null.iter_mut().enumerate() {
            *d = ws.pref[i] - ws.q[i];
            if ws.wraps[i] {
                *d = analytic::wrap(*d);
            }
        }
        // J_W J_Wᵀ + δ I and J_W z.
        let mut trace = 0.0;
        for (a, &ra) in rows.iter().enumerate() {
            ws.y[a] = w[ra].sqrt() * (0..n).map(|i| jac[ra * n + i] * ws.null[i]).sum::<f64>();
            for (b, &rb) in rows.iter().enumerate().take(a + 1) {
                let v = (w[ra] * w[rb]).sqrt()
                    * (0..n)
                        .map(|i| jac[ra * n + i] * jac[rb * n + i])
                        .sum::<f64>();
                ws.jjt[a * m + b] = v;
                ws.jjt[b * m + a] = v;
            }
            trace += ws.jjt[a * m + a];
        }
        let delta = 1e-12 * trace.max(f64::MIN_POSITIVE);
        for a in 0..m {
            ws.jjt[a * m + a] += delta;
        }
        if !cholesky_solve(&mut ws.jjt[..m * m], m, &mut ws.y[..m], 0.0) {
            return false;
        }
        for (i, d) in ws.null.iter_mut().enumerate() {
            let back: f64 = rows
                .iter()
                .enumerate()
                .map(|(a, &r)| w[r].sqrt() * jac[r * n + i] * ws.y[a])
                .sum();
            *d = 0.5 * (*d - back);
        }
        true
    }

    /// One attempt from `self.w.q`; leaves its best configuration in `self.w.q` and returns how it
    /// ended, the iterations used and its merit `F`. An attempt stalls when `F` has not halved
    /// in [`STALL_WINDOW`] iterations or a nearly undamped step predicted little gain
    /// ([`FLAT_GAIN`]); a `polish` (of the best answer of a failed solve) only when it has
    /// stopped falling at all, and takes no null-space steps.
    pub(super) fn attempt(
        &mut self,
        target: &Transform,
        opts: &Options,
        polish: bool,
    ) -> (End, usize, f64) {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2, just checked.
            return unsafe { self.attempt_avx2(target, opts, polish) };
        }
        self.attempt_sized(target, opts, polish)
    }

    /// [`Solver::attempt`] compiled for AVX2: the same code and arithmetic (no fused
    /// multiply–add), so the same bits, in the three-operand encoding without SSE2's
    /// register copies.
    ///
    /// # Safety
    /// Only on a processor with AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn attempt_avx2(
        &mut self,
        target: &Transform,
        opts: &Options,
        polish: bool,
    ) -> (End, usize, f64) {
        self.attempt_sized(target, opts, polish)
    }

    /// [`Solver::attempt`] in the copy for the chain's size.
    #[inline(always)]
    fn attempt_sized(
        &mut self,
        target: &Transform,
        opts: &Options,
        polish: bool,
    ) -> (End, usize, f64) {
        // One copy of the attempt per arm size up to 8 joints, `n` a constant in each: the
        // small loops of the step (normal equations, Cholesky, predicted decrease) unroll and
        // lose their bounds checks (callgrind: see bench/README.md, numeric IK).
        macro_rules! sized {
            ($($k:literal)*) => {
                match self.kin.n() {
                    $($k => self.attempt_n($k, target, opts, polish),)*
                    n => self.attempt_n(n, target, opts, polish),
                }
            };
        }
        sized!(1 2 3 4 5 6 7 8)
    }

    /// [`Solver::attempt`] for a chain of `n` joints.
    #[inline(always)]
    fn attempt_n(
        &mut self,
        n: usize,
        target: &Transform,
        opts: &Options,
        polish: bool,
    ) -> (End, usize, f64) {
        let w = &mut **self.w;
        clamp_into(&mut w.q, &w.lower, &w.upper, &w.turns);
        let mut at_limit = at_a_limit(&w.q[..n], &w.lower[..n], &w.upper[..n]);
        let e = pose_error(target, &self.kin.jacobian(&w.q[..n], &mut w.jac[..6 * n]));
        self.e = e;
        self.normal_equations(n, &e);
        let (mut f, converged) = self.evaluate(&e, opts.tol);
        if converged {
            return (End::Converged, 0, f);
        }
        let max_diag = (0..n).fold(0.0f64, |m, i| m.max(self.w.a[i * n + i]));
        let mut lambda = TAU * max_diag.max(f64::MIN_POSITIVE);
        let lambda_max = LAMBDA_MAX * (1.0 + max_diag);
        let flat_damping = FLAT_DAMPING * max_diag;
        let mut nu = 2.0;
        // F at the start of the current stall window.
        let (mut window_f, mut window_start) = (f, 0);
        // Whether the next trial may carry the null-space step (see the module notes).
        let mut with_null = false;
        for it in 1..=opts.max_iterations {
            let Some(held) = self.damped_step(n, lambda, at_limit) else {
                lambda *= nu;
                nu *= 2.0;
                if lambda > lambda_max {
                    return (End::Stalled, it, f);
                }
                continue;
            };
            let null = with_null && f > NULL_SPACE_MIN_F && self.null_step();
            // The slices once, so that the loops unroll without bounds checks.
            let w = &mut **self.w;
            let (q, h, trial) = (&w.q[..n], &mut w.h[..n], &mut w.trial[..n]);
            if null {
                for (hi, &ni) in h.iter_mut().zip(&w.null[..n]) {
                    *hi += ni;
                }
            }
            for i in 0..n {
                trial[i] = q[i] + h[i];
            }
            let clamped = clamp_into(trial, &w.lower[..n], &w.upper[..n], &w.turns[..n]);
            // The trial's pose, with the joint axes that its Jacobian is made of when the
            // step is taken (rejected and converging trials need none: about a fifth).
            let tool = self.kin.axes(&w.trial[..n], &mut w.jac_trial[..6 * n]);
            let e_trial = pose_error(target, &tool);
            let (f_trial, converged) = self.evaluate(&e_trial, opts.tol);
            if converged {
                let w = &mut **self.w;
                w.q.copy_from_slice(&w.trial);
                self.e = e_trial;
                return (End::Converged, it, f_trial);
            }
            if f_trial < f {
                let predicted = self.predicted_decrease(n, lambda, !(clamped || held || null));
                let rho = if predicted > 0.0 {
                    (f - f_trial) / predicted
                } else {
                    1.0
                };
                let flat = !polish && predicted < FLAT_GAIN * f && lambda < flat_damping;
                lambda *= (1.0 / 3.0f64).max(1.0 - (2.0 * rho - 1.0).powi(3));
                if f_trial < GAUSS_NEWTON_F && rho > 0.75 {
                    lambda *= GAUSS_NEWTON_DROP;
                }
                lambda = lambda.max(f64::MIN_POSITIVE);
                nu = 2.0;
                let w = &mut **self.w;
                std::mem::swap(&mut w.q, &mut w.trial);
                at_limit = at_a_limit(&w.q[..n], &w.lower[..n], &w.upper[..n]);
                self.kin.columns(&tool, &mut w.jac_trial[..6 * n]);
                std::mem::swap(&mut w.jac, &mut w.jac_trial);
                self.e = e_trial;
                self.normal_equations(n, &e_trial);
                f = f_trial;
                with_null = self.redundant && !polish;
                // A stationary point with a residual: nothing left to gain from here.
                let (g, a) = (&self.w.g[..n], &self.w.a[..n * n]);
                let gmax = g.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let scale = (0..n).fold(0.0f64, |m, i| m.max(a[i * n + i])).sqrt();
                if flat || gmax <= 1e-14 * scale * (2.0 * f).sqrt() {
                    return (End::Stalled, it, f);
                }
            } else if null {
                // Retried without the null-space step, at the same damping.
                with_null = false;
            } else {
                lambda *= nu;
                nu *= 2.0;
                if lambda > lambda_max {
                    return (End::Stalled, it, f);
                }
            }
            if f < if polish {
                (1.0 - 1e-9) * window_f
            } else {
                0.5 * window_f
            } {
                (window_f, window_start) = (f, it);
            } else if it - window_start >= STALL_WINDOW {
                return (End::Stalled, it, f);
            }
        }
        (End::OutOfIterations, opts.max_iterations, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{chain_from_dh, Convention, DhRow};

    /// The search's Jacobian in two passes (the axes for every trial, the columns for the
    /// taken ones) is the one-pass Jacobian's, bit for bit, in both frames, and the pose
    /// returned is the forward kinematics'.
    #[test]
    fn the_jacobian_in_two_passes_is_the_one_pass_jacobian() {
        use crate::kinematics::{jacobian_columns, jacobian_into, joint_axes_into};
        let rows: Vec<DhRow> = (0..7)
            .map(|i| DhRow {
                kind: Some(if i == 2 {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                }),
                theta: 0.4 * i as f64 - 1.0,
                d: 0.1 + 0.05 * i as f64,
                a: 0.3 - 0.07 * i as f64,
                alpha: 1.3 - 0.5 * i as f64,
                limits: None,
                name: String::new(),
            })
            .collect();
        let tool = Transform::rot_x(0.4).compose(&Transform::translation([0.1, -0.2, 0.3]));
        let chain = chain_from_dh(&rows, Convention::Standard, tool.inverse(), tool).unwrap();
        let q = [0.3, -1.2, 0.25, 2.0, -0.7, 1.1, 3.0];
        for frame in [Frame::Base, Frame::Tool] {
            let (mut one, mut two) = ([0.0; 42], [0.0; 42]);
            let t1 = jacobian_into(&chain, &q, frame, &mut one);
            let t2 = joint_axes_into(&chain, &q, &mut two);
            jacobian_columns(&chain, &t2, frame, &mut two);
            assert_eq!((one, t1), (two, t2), "{frame:?}");
            assert_eq!(t2, fk(&chain, &q));
        }
    }

    /// For a step the clamp left alone, `½ (hᵀ g + λ hᵀ h)` is `dᵀ g − ½ dᵀ A d` up to the
    /// rounding of the solve, at every damping from Gauss–Newton's to gradient descent's.
    #[test]
    fn the_predicted_decrease_of_a_solved_step_is_the_linear_models() {
        let rows: Vec<DhRow> = [(0.3, 0.2, 1.1), (0.5, -0.1, -0.4), (0.0, 0.4, 0.9)]
            .iter()
            .cycle()
            .take(6)
            .enumerate()
            .map(|(i, &(d, a, alpha))| DhRow {
                kind: Some(JointKind::Revolute),
                theta: 0.3 * i as f64,
                d,
                a,
                alpha,
                limits: None,
                name: String::new(),
            })
            .collect();
        let id = Transform::IDENTITY;
        let chain = chain_from_dh(&rows, Convention::Standard, id, id).unwrap();
        let target = fk(&chain, &[0.5, -0.2, 0.9, 1.4, -0.6, 0.1]);
        let mut s = Solver::new(&chain, [1.0; 6], 6).unwrap();
        s.w.q.copy_from_slice(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
        let w = &mut **s.w;
        let e = pose_error(&target, &s.kin.jacobian(&w.q, &mut w.jac));
        s.normal_equations(6, &e);
        for lambda in [1e-9, 1e-3, 0.1, 10.0] {
            assert_eq!(s.damped_step(6, lambda, true), Some(false));
            for i in 0..6 {
                s.w.trial[i] = s.w.q[i] + s.w.h[i];
            }
            let (solved, general) = (
                s.predicted_decrease(6, lambda, true),
                s.predicted_decrease(6, lambda, false),
            );
            assert!(solved > 0.0, "λ {lambda}: {solved}");
            assert!(
                (solved - general).abs() <= 1e-9 * solved,
                "λ {lambda}: {solved} against {general}"
            );
        }
    }
}

#[cfg(all(test, target_arch = "x86_64"))]
mod avx2_tests {
    use super::*;
    use crate::model::{chain_from_dh, Convention, DhRow};

    /// The AVX2 copy of the attempt (the same code in the three-operand encoding, no fused
    /// multiply–add) ends every attempt as the baseline copy does, bit for bit: random 6R and
    /// redundant 7R arms on the full pose (the null-space pull) and 3R arms on the position,
    /// half of them within limits (the clamp, the held joints), from random starts, searching
    /// and polishing.
    #[test]
    fn the_avx2_attempt_is_the_baseline_attempt() {
        if !std::is_x86_feature_detected!("avx2") {
            return;
        }
        let mut rng = SplitMix64::new(16);
        let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
        let opts = Options::default();
        let mut iterations = 0;
        for k in 0..24 {
            let n = [6, 7, 3][k % 3];
            let limits = (k % 2 == 0).then_some((-2.0, 2.0));
            let rows: Vec<DhRow> = (0..n)
                .map(|_| DhRow {
                    kind: Some(JointKind::Revolute),
                    theta: u(-PI, PI),
                    d: u(-0.5, 0.5),
                    a: u(-0.5, 0.5),
                    alpha: u(-PI, PI),
                    limits,
                    name: String::new(),
                })
                .collect();
            let id = Transform::IDENTITY;
            let chain = chain_from_dh(&rows, Convention::Standard, id, id).unwrap();
            let (weights, rank) = if n == 3 {
                ([1.0, 1.0, 1.0, 0.0, 0.0, 0.0], 3)
            } else {
                ([1.0; 6], 6)
            };
            let mut s = Solver::new(&chain, weights, rank).unwrap();
            for j in 0..10 {
                let goal: Vec<f64> = (0..n).map(|_| u(-1.9, 1.9)).collect();
                let start: Vec<f64> = (0..n).map(|_| u(-1.9, 1.9)).collect();
                let target = fk(&chain, &goal);
                let polish = j % 4 == 3;
                let mut run = |avx2: bool| {
                    s.w.pref.copy_from_slice(&start);
                    s.w.q.copy_from_slice(&start);
                    let end = if avx2 {
                        // SAFETY: the processor has AVX2, checked above.
                        unsafe { s.attempt_avx2(&target, &opts, polish) }
                    } else {
                        s.attempt_sized(&target, &opts, polish)
                    };
                    (end, s.w.q.clone(), s.e)
                };
                let (baseline, avx2) = (run(false), run(true));
                assert_eq!(baseline, avx2, "arm {k}, target {j}");
                iterations += baseline.0 .1;
            }
        }
        // The attempts ran: a few iterations each at least.
        assert!(iterations > 24 * 10 * 3, "{iterations}");
    }
}
