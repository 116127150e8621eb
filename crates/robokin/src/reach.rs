//! Reachability counts: for each voxel centre `c_v` and each rotation `R_k` of an orientation
//! set, whether the analytic inverse kinematics has an exact solution within the joint limits
//! of the pose `T_vk = [R_k c_v; 0 1]` (python/robokin/reach/ builds the maps on this).
//!
//! A pose is reached when the solver returns a solution flagged `exact` (it reproduces the
//! pose to [`RESIDUAL_TOL`] on the arm's task directions; see [`Analytic::solve`]) that lies
//! within the limits when `limits` is set. Every voxel is one unit of work: its orientations
//! are solved in order on one thread, so a voxel's numbers do not depend on how the voxels are
//! split into batches or threads (maps are the same bit for bit on one core or a cluster).
//!
//! [`RESIDUAL_TOL`]: crate::ik::analytic::RESIDUAL_TOL

use crate::batch::for_each_config;
use crate::ik::analytic::{Analytic, Options, Solutions};
use crate::singularity::manipulability;
use crate::spatial::Transform;
use crate::Chain;

/// What [`reached`] computes per voxel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReachOptions {
    /// Only solutions within the joint limits count.
    pub limits: bool,
    /// Also the manipulability `w = √det(J_T J_Tᵀ)` on the task rows: per voxel the sum over
    /// the reached orientations of the largest `w` among the pose's solutions, and the
    /// solution of the largest `w` over all of them.
    pub manipulability: bool,
}

impl Default for ReachOptions {
    fn default() -> Self {
        ReachOptions {
            limits: true,
            manipulability: false,
        }
    }
}

impl ReachOptions {
    /// Values per voxel in the output of [`reached`] for `k` rotations and an arm of `n`
    /// joints: `k` flags, then with the manipulability `Σ w` and `q_best[0..n]`.
    pub fn stride(self, k: usize, n: usize) -> usize {
        if self.manipulability {
            k + 1 + n
        } else {
            k
        }
    }
}

/// Per-thread buffers: the solutions of a pose and a Jacobian.
struct Scratch {
    sols: Solutions,
    jbuf: Vec<f64>,
}

/// For each voxel centre `centres[3 v..3 v + 3]` (base frame, metres) and each rotation
/// `rotations[9 k..9 k + 9]` (row-major), whether the pose `[R_k c_v; 0 1]` has an exact
/// analytic solution (within the limits with `opts.limits`). Writes
/// [`ReachOptions::stride`] values per voxel into `out`: a flag (1 reached, 0 not) per
/// rotation, then with `opts.manipulability` the sum over the reached rotations of the
/// largest manipulability among each pose's solutions, and the configuration of the largest
/// over all (NaN when nothing is reached). `rows` are the task rows of the manipulability.
/// Voxels run in parallel, as every batch ([`for_each_config`]).
///
/// ```
/// use robokin::ik::analytic::Analytic;
/// use robokin::reach::{reached, ReachOptions};
/// use robokin::{chain_from_dh, Convention, DhRow, JointKind, Transform};
/// let row = |a: f64| DhRow { kind: Some(JointKind::Revolute), theta: 0.0, d: 0.0, a,
///     alpha: 0.0, limits: None, name: String::new() };
/// let (base, tool) = (Transform::IDENTITY, Transform::IDENTITY);
/// let chain = chain_from_dh(&[row(1.0), row(0.5)], Convention::Standard, base, tool).unwrap();
/// let solver = Analytic::new(&chain).unwrap();
/// let identity = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
/// // r = 1.2 lies in the annulus [0.5, 1.5] of this planar 2R, r = 2 does not.
/// let centres = [1.2, 0.0, 0.0, 2.0, 0.0, 0.0];
/// let mut out = [0.0; 2];
/// reached(&chain, &solver, &centres, &identity, &[0, 1], ReachOptions::default(), &mut out);
/// assert_eq!(out, [1.0, 0.0]);
/// ```
pub fn reached(
    chain: &Chain,
    solver: &Analytic,
    centres: &[f64],
    rotations: &[f64],
    rows: &[usize],
    opts: ReachOptions,
    out: &mut [f64],
) {
    let n = chain.n();
    let k = rotations.len() / 9;
    let stride = opts.stride(k, n);
    let voxels = centres.len() / 3;
    let solve = Options {
        limits: opts.limits,
    };
    let init = || Scratch {
        sols: Solutions::default(),
        jbuf: vec![0.0; 12 * n.max(1)],
    };
    for_each_config(voxels, out, stride, init, |s, v, o| {
        let c = [centres[3 * v], centres[3 * v + 1], centres[3 * v + 2]];
        let (flags, rest) = o.split_at_mut(k);
        let (mut total, mut best) = (0.0, f64::NEG_INFINITY);
        if opts.manipulability {
            rest[1..].fill(f64::NAN);
        }
        for (flag, r) in flags.iter_mut().zip(rotations.chunks_exact(9)) {
            // T = [R c; 0 1].
            let t = Transform {
                r: [[r[0], r[1], r[2]], [r[3], r[4], r[5]], [r[6], r[7], r[8]]],
                p: c,
            };
            if !opts.manipulability {
                *flag = f64::from(u8::from(solver.reaches(&t, solve, &mut s.sols)));
                continue;
            }
            solver.solve(&t, solve, &mut s.sols);
            let mut exact = s.sols.as_slice().iter().filter(|x| x.exact).peekable();
            *flag = f64::from(u8::from(exact.peek().is_some()));
            if *flag == 0.0 {
                continue;
            }
            // The best solution of this orientation: w_k = max over its solutions.
            let mut top = f64::NEG_INFINITY;
            for sol in exact {
                let w = manipulability(chain, &sol.q[..n], rows, &mut s.jbuf);
                top = top.max(w);
                if w > best {
                    best = w;
                    rest[1..].copy_from_slice(&sol.q[..n]);
                }
            }
            total += top;
        }
        if opts.manipulability {
            rest[0] = total;
        }
    });
}
