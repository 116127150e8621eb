//! A fixed workload for instruction counting, which, unlike timing, is repeatable on a busy
//! machine: `valgrind --tool=callgrind target/release/examples/hot_loop fk 20000` (or
//! `jacobian`, `ik_all`). Runs the UR5 kernel on `count` pseudo-random configurations (`ik_all`:
//! their poses, computed before the loop) and prints a checksum.

use robokin::ik::analytic::{Analytic, Options, Solutions};
use robokin::kinematics::{fk, jacobian_into};
use robokin::{Frame, Transform};

#[path = "../benches/common/ur5.rs"]
mod common;
use common::ur5;

fn main() {
    let mut args = std::env::args().skip(1);
    let what = args.next().unwrap_or_else(|| "fk".into());
    let count: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(20_000);
    let chain = ur5();
    // Joint values spread over [−2π, 2π], as random configurations of a UR are.
    let q: Vec<f64> = (0..6 * count)
        .map(|i| ((i * 7919) % 12566) as f64 * 1e-3 - std::f64::consts::TAU)
        .collect();
    let mut j = [0.0; 36];
    let mut checksum = 0.0;
    if what == "ik_all" {
        let solver = Analytic::new(&chain).expect("the UR5 has a closed form");
        let poses: Vec<Transform> = q.chunks(6).map(|qk| fk(&chain, qk)).collect();
        let mut sols = Solutions::default();
        for t in &poses {
            solver.solve(t, Options::default(), &mut sols);
            checksum += sols.as_slice().iter().map(|s| s.q[0]).sum::<f64>();
        }
        println!("{what} x {count}: checksum {checksum}");
        return;
    }
    for k in 0..count {
        let qk = &q[6 * k..6 * k + 6];
        checksum += match what.as_str() {
            "jacobian" => {
                jacobian_into(&chain, qk, Frame::Base, &mut j);
                j[7]
            }
            _ => fk(&chain, qk).p[0],
        };
    }
    println!("{what} x {count}: checksum {checksum}");
}
