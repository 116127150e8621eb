//! The free-joint solver (`robokin::ik::redundant`) against the chain locked and classified
//! afresh at every value (`lock_joint` + `Analytic::new`, the definition), and the numeric
//! solver's closed-form answer by a free joint (`Solver::with_free_joint`). The arms: a KUKA
//! iiwa-type SRS arm with random base and tool, locked at its first, elbow and last joints,
//! and a random 7R arm (a UR-type 6R arm with a joint inserted), base and tool random.

use robokin::ik::analytic::{Analytic, Options, Solutions};
use robokin::ik::numeric::{weights_of_rows, Options as NumericOptions, Solver};
use robokin::ik::redundant::{lock_joint, FreeSolutions, Redundant};
use robokin::kinematics::fk;
use robokin::rng::SplitMix64;
use robokin::spatial::Transform;
use robokin::Chain;
use std::f64::consts::{FRAC_PI_2, PI};

mod common;
use common::{chain, row, R};
#[allow(dead_code)]
#[path = "../benches/common/seven.rs"]
mod seven;

fn uniform(rng: &mut SplitMix64, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.next_f64()
}

/// A random rigid transform: rotation from a random unit quaternion, translation in [−0.3, 0.3]³.
fn random_pose(rng: &mut SplitMix64) -> Transform {
    let mut q = [0.0; 4];
    for x in &mut q {
        *x = uniform(rng, -1.0, 1.0);
    }
    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    let [w, x, y, z] = q.map(|v| v / n);
    let r = [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ];
    let p = [0, 1, 2].map(|_| uniform(rng, -0.3, 0.3));
    Transform { r, p }
}

/// The iiwa 14 (`benches/common/seven.rs`: d = 0.36, 0.42, 0.40, 0.126 m, KUKA's limits)
/// between a random base and tool.
fn srs(rng: &mut SplitMix64) -> Chain {
    chain(&seven::iiwa_rows(), random_pose(rng), random_pose(rng))
}

/// A UR5-like 6R arm with a random joint inserted before joint `at` (0-based), no limits.
fn ur_plus_one(rng: &mut SplitMix64, at: usize) -> Chain {
    let mut rows = vec![
        row(R, 0.0, 0.089, 0.0, FRAC_PI_2),
        row(R, 0.0, 0.0, -0.425, 0.0),
        row(R, 0.0, 0.0, -0.392, 0.0),
        row(R, 0.0, 0.109, 0.0, FRAC_PI_2),
        row(R, 0.0, 0.095, 0.0, -FRAC_PI_2),
        row(R, 0.0, 0.082, 0.0, 0.0),
    ];
    let extra = row(
        R,
        uniform(rng, -PI, PI),
        uniform(rng, 0.0, 0.2),
        uniform(rng, 0.0, 0.2),
        uniform(rng, -PI, PI),
    );
    rows.insert(at, extra);
    chain(&rows, random_pose(rng), random_pose(rng))
}

/// A configuration within the sampling range of each joint (the limits, or a turn).
fn random_q(rng: &mut SplitMix64, chain: &Chain) -> [f64; 7] {
    std::array::from_fn(|i| {
        let (lo, hi) = chain.joints()[i].sample_range();
        uniform(rng, lo, hi)
    })
}

/// The solver's solutions at `value` equal those of the chain locked and classified afresh.
fn same_as_fresh(chain: &Chain, joint: usize, rng: &mut SplitMix64) {
    let solver = Redundant::new(chain, joint).unwrap();
    let mut out = FreeSolutions::default();
    let mut fresh = Solutions::default();
    let n = chain.n();
    for _ in 0..40 {
        let q = random_q(rng, chain);
        let t = fk(chain, &q);
        // The generating value, then another (a pose the free joint reaches differently).
        for value in [q[joint], uniform(rng, -PI, PI)] {
            solver
                .solve(&t, value, Options { limits: false }, &mut out)
                .unwrap();
            let locked = Analytic::new(&lock_joint(chain, joint, value).unwrap()).unwrap();
            assert_eq!(locked.family(), solver.family(), "joint {joint} at {value}");
            locked.solve(&t, Options { limits: false }, &mut fresh);
            assert_eq!(out.count, fresh.count, "joint {joint} at {value}");
            for (ours, theirs) in out.as_slice().iter().zip(fresh.as_slice()) {
                assert_eq!(ours.exact, theirs.exact);
                assert_eq!(ours.q[joint], value);
                let rest = (0..n).filter(|&i| i != joint).map(|i| ours.q[i]);
                for (a, b) in rest.zip(theirs.q) {
                    // The same branch, to the rounding of the moved pose.
                    let d = (a - b + PI).rem_euclid(2.0 * PI) - PI;
                    assert!(d.abs() < 1e-9, "joint {joint} at {value}: {a} vs {b}");
                }
            }
        }
    }
}

#[test]
fn a_solve_at_any_value_equals_the_chain_locked_afresh() {
    let mut rng = SplitMix64::new(17);
    for joint in [0, 2, 4, 6] {
        let arm = srs(&mut rng);
        same_as_fresh(&arm, joint, &mut rng);
    }
    for at in 0..7 {
        let arm = ur_plus_one(&mut rng, at);
        // Locked at the inserted joint, the rest is the three-parallel family again.
        same_as_fresh(&arm, at, &mut rng);
    }
}

#[test]
fn the_sweep_answers_the_numeric_solver_with_the_nearest_closed_form() {
    let mut rng = SplitMix64::new(5);
    let arm = srs(&mut rng);
    let free = Redundant::for_arm(&arm).expect("an SRS arm has a free joint");
    assert_eq!(free.joint(), 2, "the elbow joint q3 solves the most poses");
    let mut solver = Solver::new(&arm, weights_of_rows(&[0, 1, 2, 3, 4, 5]), 6)
        .unwrap()
        .with_free_joint(&free);
    let opts = NumericOptions::default();
    let mut out = [0.0; 7];
    let mut answered = 0;
    for _ in 0..200 {
        let q = random_q(&mut rng, &arm);
        let t = fk(&arm, &q);
        // Started at the generating configuration: that is the nearest solution.
        let r = solver.solve(&t, Some(&q), &opts, &mut out).unwrap();
        assert!(r.success() && r.closed_form && r.iterations == 0, "{r:?}");
        let d = q
            .iter()
            .zip(&out)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(d < 1e-9, "{q:?} {out:?}");
        // From the middle of the limits: an exact solution within them.
        let r = solver.solve(&t, None, &opts, &mut out).unwrap();
        assert!(r.success(), "{r:?}");
        answered += usize::from(r.closed_form);
        for (x, j) in out.iter().zip(arm.joints()) {
            let (lo, hi) = j.limits.unwrap();
            assert!((lo..=hi).contains(x));
        }
        let reached = fk(&arm, &out);
        let dp = (0..3)
            .map(|i| (reached.p[i] - t.p[i]).abs())
            .fold(0.0, f64::max);
        assert!(dp < 1e-10);
    }
    // The sweep finds a solution within the limits for nearly every reachable pose.
    assert!(answered >= 195, "{answered} of 200 by the closed form");
}

#[test]
fn one_scratch_serves_several_solvers() {
    // The locked solver cached in the scratch belongs to its solver: another joint (or arm)
    // at the same value gets its own.
    let mut rng = SplitMix64::new(3);
    let arm = srs(&mut rng);
    let (a, b) = (
        Redundant::new(&arm, 2).unwrap(),
        Redundant::new(&arm, 4).unwrap(),
    );
    let q = random_q(&mut rng, &arm);
    let t = fk(&arm, &q);
    let (mut shared, mut own) = (FreeSolutions::default(), FreeSolutions::default());
    let opts = Options { limits: false };
    a.solve(&t, 0.3, opts, &mut shared).unwrap();
    b.solve(&t, 0.3, opts, &mut shared).unwrap();
    b.solve(&t, 0.3, opts, &mut own).unwrap();
    assert_eq!(shared.as_slice(), own.as_slice());
    assert!(shared.as_slice().iter().all(|s| s.q[4] == 0.3));
}
