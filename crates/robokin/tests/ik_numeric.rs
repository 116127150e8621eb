//! Numeric IK on its own: random DH arms (6R, 7R), limits, masks, redundancy, singular and
//! unreachable targets. The targets come from forward kinematics of random configurations,
//! so a solution exists; the check is `fk(ik(T)) = T`.

use robokin::ik::numeric::{weights_of_rows, Options, Solver, Status};
use robokin::kinematics::fk;
use robokin::rng::SplitMix64;
use robokin::singularity::default_task;
use robokin::spatial::{rotation_log, Transform};
use robokin::{Chain, DhRow};
use std::f64::consts::PI;

mod common;
use common::{planar_2r, row, std_chain, R};

fn uniform(rng: &mut SplitMix64, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.next_f64()
}

/// A random revolute standard-DH arm: link lengths and offsets in [−0.5, 0.5], twists in
/// [−π, π], optional symmetric limits.
fn random_arm(rng: &mut SplitMix64, n: usize, limits: Option<f64>) -> Chain {
    let rows: Vec<DhRow> = (0..n)
        .map(|i| {
            let (theta, d) = (uniform(rng, -PI, PI), uniform(rng, -0.5, 0.5));
            let (a, alpha) = (uniform(rng, -0.5, 0.5), uniform(rng, -PI, PI));
            DhRow {
                limits: limits.map(|l| (-l, l)),
                name: format!("q{}", i + 1),
                ..row(R, theta, d, a, alpha)
            }
        })
        .collect();
    std_chain(&rows)
}

fn random_q(rng: &mut SplitMix64, chain: &Chain) -> Vec<f64> {
    chain
        .joints()
        .iter()
        .map(|j| {
            let (lo, hi) = j.sample_range();
            uniform(rng, lo, hi)
        })
        .collect()
}

fn solver(chain: &Chain) -> Solver<'_> {
    let task = default_task(chain);
    Solver::new(chain, weights_of_rows(&task.rows), task.generic_rank).unwrap()
}

/// Position and orientation distance of two poses, computed here from scratch.
fn distance(a: &Transform, b: &Transform) -> (f64, f64) {
    let dp = (0..3)
        .map(|i| (a.p[i] - b.p[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    // a.r · b.rᵀ
    let m =
        a.r.map(|ra| b.r.map(|rb| ra[0] * rb[0] + ra[1] * rb[1] + ra[2] * rb[2]));
    let w = rotation_log(&m);
    (dp, (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt())
}

/// Solves `per_arm` targets on each of `arms` random arms; returns the success count.
fn sweep(n: usize, arms: usize, per_arm: usize, limits: Option<f64>) -> (usize, usize) {
    let mut rng = SplitMix64::new(n as u64 * 1000 + 7);
    let opts = Options::default();
    let (mut ok, mut total) = (0, 0);
    for _ in 0..arms {
        let chain = random_arm(&mut rng, n, limits);
        let mut s = solver(&chain);
        let mut q = vec![0.0; n];
        for _ in 0..per_arm {
            let target = fk(&chain, &random_q(&mut rng, &chain));
            let out = s.solve(&target, None, &opts, &mut q).unwrap();
            total += 1;
            if out.success() {
                let (dp, dr) = distance(&fk(&chain, &q), &target);
                assert!(dp <= 1e-10 && dr <= 1e-10, "{dp:e} {dr:e}");
                assert!(out.position_error <= 1e-10 && out.orientation_error <= 1e-10);
                ok += 1;
            }
            for (qi, j) in q.iter().zip(chain.joints()) {
                if let Some((lo, hi)) = j.limits {
                    assert!(*qi >= lo && *qi <= hi, "{qi} outside [{lo}, {hi}]");
                } else {
                    assert!(*qi > -PI && *qi <= PI, "{qi} not wrapped");
                }
            }
        }
    }
    (ok, total)
}

#[test]
fn random_6r_arms_reach_poses_of_random_configurations() {
    let (ok, total) = sweep(6, 50, 20, None);
    assert!(ok * 1000 >= total * 999, "{ok} of {total}");
}

#[test]
fn random_7r_arms_reach_poses_of_random_configurations() {
    let (ok, total) = sweep(7, 50, 20, None);
    assert!(ok * 1000 >= total * 999, "{ok} of {total}");
}

/// Limits of ±2 rad on every joint leave few solutions inside, in small basins: the restarts
/// find them in 99 % of the cases, and no answer, solved or not, leaves the limits.
#[test]
fn limited_arms_stay_within_their_limits() {
    let (ok, total) = sweep(6, 20, 20, Some(2.0));
    assert!(ok * 100 >= total * 99, "{ok} of {total}");
}

#[test]
fn planar_arm_solves_position_only_by_its_default_mask() {
    let chain = planar_2r(0.7, 0.4);
    let task = default_task(&chain);
    assert_eq!(task.rows, vec![0, 1]);
    let mut s = solver(&chain);
    // Any orientation of the target: only x and y count.
    let mut target = Transform::rot_x(0.4);
    target.p = [0.5, 0.6, 0.3];
    let mut q = [0.0; 2];
    let out = s.solve(&target, None, &Options::default(), &mut q).unwrap();
    assert_eq!(out.status, Status::Converged);
    let t = fk(&chain, &q);
    assert!((t.p[0] - 0.5).abs() <= 1e-10 && (t.p[1] - 0.6).abs() <= 1e-10);
    assert_eq!(out.orientation_error, 0.0);
}

#[test]
fn singular_target_of_a_stretched_arm_converges() {
    let chain = planar_2r(0.7, 0.4);
    let target = fk(&chain, &[0.3, 0.0]);
    let mut s = solver(&chain);
    let mut q = [0.0; 2];
    let out = s
        .solve(&target, Some(&[1.0, 0.5]), &Options::default(), &mut q)
        .unwrap();
    assert_eq!(out.status, Status::Converged, "{out:?}");
    assert!((q[0] - 0.3).abs() < 1e-4 && q[1].abs() < 1e-4, "{q:?}");
}

#[test]
fn unreachable_targets_end_with_a_status_and_the_closest_configuration() {
    let chain = planar_2r(0.7, 0.4);
    let mut target = Transform::IDENTITY;
    target.p = [1.5, 0.0, 0.0];
    let mut s = solver(&chain);
    let mut q = [0.0; 2];
    let opts = Options {
        restarts: 3,
        ..Options::default()
    };
    let out = s.solve(&target, Some(&[0.5, 0.5]), &opts, &mut q).unwrap();
    assert_eq!(out.status, Status::Unreachable, "{out:?}");
    assert!(!out.success() && out.attempts == 4);
    // The closest point is the stretched arm pointing at the target, 1.5 − 1.1 away.
    assert!((out.position_error - 0.4).abs() < 1e-6, "{out:?}");
    assert!(q[0].abs() < 1e-3 && q[1].abs() < 1e-3, "{q:?}");

    // A full pose out of reach of a 6R arm.
    let mut rng = SplitMix64::new(5);
    let arm = random_arm(&mut rng, 6, None);
    let mut s = solver(&arm);
    let mut target = fk(&arm, &random_q(&mut rng, &arm));
    target.p = [10.0, -3.0, 2.0];
    let mut q = [0.0; 6];
    let out = s.solve(&target, None, &opts, &mut q).unwrap();
    assert_eq!(out.status, Status::Unreachable, "{out:?}");
    assert!(q.iter().all(|x| x.is_finite()) && out.position_error.is_finite());
    assert!(out.position_error > 5.0);
}

#[test]
fn redundant_arms_prefer_solutions_near_q0() {
    // The same targets solved with and without the null-space pull: with it, the answers lie
    // closer to q0 on average. The self-motion of a 7R arm is one-dimensional, so even the
    // nearest solution to a q0 scattered around one of them is only about √(6/7) ≈ 0.93 as
    // far as that one. q0 lies within ±1 rad of a solution: at ±0.3 the damped steps alone
    // (each the least change of q for its decrease, from q0) already end about as near as
    // with the pull (without 0.416, with 0.414, the first damping 2·10⁻² of max diag
    // JᵀWJ; 0.45 and 0.42 at 10⁻³); at ±1 the pull's answers are 1.44 from q0 on
    // average against 1.58 without it.
    let opts = Options::default();
    let mut mean = [0.0; 2];
    for (k, rank) in [6usize, 7].into_iter().enumerate() {
        let mut rng = SplitMix64::new(99);
        let mut count = 0;
        for _ in 0..20 {
            let chain = random_arm(&mut rng, 7, None);
            let task = default_task(&chain);
            assert_eq!(task.generic_rank, 6);
            let mut s = Solver::new(&chain, weights_of_rows(&task.rows), rank).unwrap();
            let mut q = vec![0.0; 7];
            for _ in 0..20 {
                let truth = random_q(&mut rng, &chain);
                let q0: Vec<f64> = truth
                    .iter()
                    .map(|x| x + uniform(&mut rng, -1.0, 1.0))
                    .collect();
                let out = s
                    .solve(&fk(&chain, &truth), Some(&q0), &opts, &mut q)
                    .unwrap();
                assert!(out.success());
                let d2: f64 = q
                    .iter()
                    .zip(&q0)
                    .map(|(a, b)| ((a - b + PI).rem_euclid(2.0 * PI) - PI).powi(2))
                    .sum();
                mean[k] += d2.sqrt();
                count += 1;
            }
        }
        mean[k] /= count as f64;
    }
    assert!(
        mean[0] < 0.97 * mean[1],
        "with {} without {}",
        mean[0],
        mean[1]
    );
}

#[test]
fn seeded_restarts_are_reproducible() {
    let mut rng = SplitMix64::new(11);
    let arm = random_arm(&mut rng, 6, Some(2.5));
    let target = fk(&arm, &random_q(&mut rng, &arm));
    let mut s = solver(&arm);
    let (mut a, mut b) = ([0.0; 6], [0.0; 6]);
    let opts = Options {
        seed: 42,
        ..Options::default()
    };
    let ra = s.solve(&target, None, &opts, &mut a).unwrap();
    let rb = s.solve(&target, None, &opts, &mut b).unwrap();
    assert_eq!((ra, a), (rb, b));
}

#[test]
fn bad_targets_and_options_are_errors() {
    let chain = planar_2r(1.0, 1.0);
    let mut s = solver(&chain);
    let mut q = [0.0; 2];
    let mut skewed = Transform::IDENTITY;
    skewed.r[0][1] = 0.5;
    assert!(s.solve(&skewed, None, &Options::default(), &mut q).is_err());
    let mut nan = Transform::IDENTITY;
    nan.p[2] = f64::NAN;
    assert!(s.solve(&nan, None, &Options::default(), &mut q).is_err());
    let bad_tol = Options {
        tol: 0.0,
        ..Options::default()
    };
    assert!(s
        .solve(&Transform::IDENTITY, None, &bad_tol, &mut q)
        .is_err());
    assert!(s
        .solve(
            &Transform::IDENTITY,
            Some(&[0.0]),
            &Options::default(),
            &mut q
        )
        .is_err());
    assert!(Solver::new(&chain, [0.0; 6], 2).is_err());
    let no_joints = std_chain(&[]);
    assert!(Solver::new(&no_joints, [1.0; 6], 0).is_err());
    assert!(Solver::new(&chain, [1.0, f64::NAN, 0.0, 0.0, 0.0, 0.0], 2).is_err());
}

#[test]
fn a_target_off_the_task_is_reported() {
    // Issue 18, item 10: a planar 2R (task x, y) reaches the projection of a target 5 m above
    // its plane; the task error is zero, the rest of the pose is not, and `off_task` says so.
    let chain = planar_2r(1.0, 1.0);
    let mut s = solver(&chain);
    let mut q = [0.0; 2];
    let in_plane = fk(&chain, &[0.3, 1.1]);
    let out = s
        .solve(&in_plane, None, &Options::default(), &mut q)
        .unwrap();
    assert!(out.success() && !out.off_task, "{out:?}");
    for dz in [5.0, 1e-9] {
        let mut lifted = in_plane;
        lifted.p[2] += dz;
        let out = s.solve(&lifted, None, &Options::default(), &mut q).unwrap();
        assert!(out.success() && out.off_task, "{dz}: {out:?}");
        assert!(out.position_error <= 1e-10 && fk(&chain, &q).p[2] == 0.0);
    }
    // 1e-9 off the plane is within a tolerance of 1e-8.
    let mut lifted = in_plane;
    lifted.p[2] += 1e-9;
    let loose = Options {
        tol: 1e-8,
        ..Options::default()
    };
    assert!(!s.solve(&lifted, None, &loose, &mut q).unwrap().off_task);
}

/// A new solver takes the vectors its thread's last one left (`ik::numeric::work`): after the
/// solvers of other arms (more or fewer joints, with and without limits), each answer is bit
/// for bit that of a solver in a fresh thread, which allocates its own.
#[test]
fn a_solver_after_others_of_its_thread_answers_as_a_fresh_one() {
    let mut rng = SplitMix64::new(23);
    let arms = [
        random_arm(&mut rng, 6, Some(2.5)),
        random_arm(&mut rng, 7, None),
        random_arm(&mut rng, 3, Some(1.0)),
        random_arm(&mut rng, 6, None),
    ];
    let targets: Vec<Transform> = arms.iter().map(|a| fk(a, &random_q(&mut rng, a))).collect();
    let solve = |k: usize| {
        let mut q = vec![0.0; arms[k].n()];
        let r = solver(&arms[k])
            .solve(&targets[k], None, &Options::default(), &mut q)
            .unwrap();
        (r, q)
    };
    let fresh: Vec<_> = (0..arms.len())
        .map(|k| std::thread::scope(|s| s.spawn(|| solve(k)).join().unwrap()))
        .collect();
    for round in 0..2 {
        for (k, expected) in fresh.iter().enumerate() {
            assert_eq!(&solve(k), expected, "arm {k}, round {round}");
        }
    }
}

/// The error norms an outcome reports are those of the configuration it returns (the search
/// keeps the error of its best configuration instead of a last forward kinematics): on arms
/// with limits and without (whose answers are wrapped into (−π, π]), converged or not, the
/// position error bit for bit and the orientation error to its rounding, against the pose of
/// the returned configuration computed here.
#[test]
fn the_reported_errors_are_those_of_the_answer() {
    let mut rng = SplitMix64::new(41);
    let planar = planar_2r(1.0, 0.8);
    let mut arms: Vec<Chain> = (0..6)
        .map(|k| random_arm(&mut rng, 6 + k % 2, [None, Some(2.0), Some(7.0)][k % 3]))
        .collect();
    arms.push(planar);
    let (mut unlimited, mut failed) = (0, 0);
    for chain in &arms {
        let mut s = solver(chain);
        let mut q = vec![0.0; chain.n()];
        for k in 0..30 {
            let mut target = fk(chain, &random_q(&mut rng, chain));
            if k % 5 == 4 {
                // Out of reach: the attempts stall and the best is polished.
                target.p[0] += 3.0;
            }
            let out = s.solve(&target, None, &Options::default(), &mut q).unwrap();
            failed += usize::from(!out.success());
            unlimited += usize::from(chain.joints()[0].limits.is_none());
            let pose = fk(chain, &q);
            let (dp, dr) = distance(&pose, &target);
            if chain.n() == 2 {
                // The planar arm's mask: x and y only.
                let d =
                    ((target.p[0] - pose.p[0]).powi(2) + (target.p[1] - pose.p[1]).powi(2)).sqrt();
                assert_eq!(out.position_error, d);
                assert_eq!(out.orientation_error, 0.0);
                continue;
            }
            assert_eq!(out.position_error, dp, "{out:?}");
            assert!(
                (out.orientation_error - dr).abs() <= 1e-15 * dr,
                "{} against {dr}",
                out.orientation_error
            );
        }
    }
    assert!(
        failed >= 30 && unlimited >= 60,
        "{failed} failed, {unlimited} unlimited"
    );
}
