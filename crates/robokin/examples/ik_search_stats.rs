//! How the numeric search spends its iterations, for tuning it (deterministic, unlike timing):
//! `cargo run --release --example ik_search_stats -p robokin`. With the default options, a
//! solver made per target as the bindings make one for one pose, it prints for each set of
//! targets the iterations per target, the share of targets that needed a restart (more than
//! one attempt) and the share of the iterations those targets took, and the success rate:
//!
//! - `ur5`: the UR5 at the 1,000 configurations of `hot_loop ik` (spread over [−2π, 2π]);
//! - `ur5b`: the UR5 at 2,000 uniform random configurations in [−2π, 2π] (its limits);
//! - `r6`, `r7`: ten random revolute standard-DH arms of 6 and 7 joints (d, a in [−0.5, 0.5],
//!   twist and offset in [−π, π], no limits), 100 uniform random configurations in [−π, π]
//!   each.
//!
//! Everything is drawn from one splitmix64 stream (seed 7), so the figures repeat exactly.
//! With an argument `FILE`, every answer (status, iterations, the configuration and the two
//! error norms, the floats as their bits in hexadecimal) is also written there, one target a
//! line: two builds give the same answers when their files are the same.

use robokin::ik::numeric::{weights_of_rows, Options, Solver};
use robokin::kinematics::fk;
use robokin::rng::SplitMix64;
use robokin::{chain_from_dh, Chain, Convention, DhRow, JointKind, Transform};
use std::f64::consts::{PI, TAU};

#[path = "../benches/common/ur5.rs"]
mod common;

/// A revolute standard-DH arm of `n` joints with random lengths, twists and offsets.
fn random_arm(rng: &mut SplitMix64, n: usize) -> Chain {
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
    let rows: Vec<DhRow> = (0..n)
        .map(|_| DhRow {
            kind: Some(JointKind::Revolute),
            d: u(-0.5, 0.5),
            a: u(-0.5, 0.5),
            alpha: u(-PI, PI),
            theta: u(-PI, PI),
            limits: None,
            name: String::new(),
        })
        .collect();
    let id = Transform::IDENTITY;
    chain_from_dh(&rows, Convention::Standard, id, id).expect("the random rows are valid")
}

/// `count` configurations of `n` joints, uniform in [−half, half].
fn uniform(rng: &mut SplitMix64, count: usize, n: usize, half: f64) -> Vec<Vec<f64>> {
    (0..count)
        .map(|_| {
            (0..n)
                .map(|_| (2.0 * rng.next_f64() - 1.0) * half)
                .collect()
        })
        .collect()
}

/// Totals over a set of targets.
#[derive(Default)]
struct Tally {
    targets: usize,
    iterations: usize,
    restarted: usize,
    restarted_iterations: usize,
    converged: usize,
}

impl Tally {
    /// Solves the poses of `qs` on `chain`, one solver per target; appends a line per
    /// answer to `answers` when given (see the module notes).
    fn run(&mut self, chain: &Chain, qs: &[Vec<f64>], answers: &mut Option<String>) {
        let task = robokin::singularity::default_task(chain);
        let weights = weights_of_rows(&task.rows);
        let opts = Options::default();
        let mut out = vec![0.0; chain.n()];
        for q in qs {
            let mut solver =
                Solver::new(chain, weights, task.generic_rank).expect("the arm has joints");
            let r = solver
                .solve(&fk(chain, q), None, &opts, &mut out)
                .expect("the target is a rigid pose");
            if let Some(answers) = answers {
                let bits: Vec<String> = out
                    .iter()
                    .chain(&[r.position_error, r.orientation_error])
                    .map(|x| format!("{:016x}", x.to_bits()))
                    .collect();
                answers.push_str(&format!(
                    "{} {} {}\n",
                    r.status.name(),
                    r.iterations,
                    bits.join(" ")
                ));
            }
            self.targets += 1;
            self.iterations += r.iterations;
            self.converged += usize::from(r.success());
            if r.attempts > 1 {
                self.restarted += 1;
                self.restarted_iterations += r.iterations;
            }
        }
    }

    fn print(&self, label: &str) {
        let share = |a: usize, b: usize| 100.0 * a as f64 / b.max(1) as f64;
        println!(
            "{label:<5} {:>6} targets: {:6.2} iterations per target, restarted {:5.1} % \
             (their iterations {:4.1} % of all), converged {:5.1} %",
            self.targets,
            self.iterations as f64 / self.targets.max(1) as f64,
            share(self.restarted, self.targets),
            share(self.restarted_iterations, self.iterations),
            share(self.converged, self.targets),
        );
    }
}

fn main() {
    let dump = std::env::args().nth(1);
    let mut answers = dump.as_ref().map(|_| String::new());
    let ur5 = common::ur5();
    // hot_loop's configurations.
    let hot: Vec<Vec<f64>> = (0..1000)
        .map(|k| {
            (0..6)
                .map(|j| (((6 * k + j) * 7919) % 12566) as f64 * 1e-3 - TAU)
                .collect()
        })
        .collect();
    let mut tally = Tally::default();
    tally.run(&ur5, &hot, &mut answers);
    tally.print("ur5");
    let mut rng = SplitMix64::new(7);
    let mut tally = Tally::default();
    tally.run(&ur5, &uniform(&mut rng, 2000, 6, TAU), &mut answers);
    tally.print("ur5b");
    for n in [6, 7] {
        let mut tally = Tally::default();
        for _ in 0..10 {
            let arm = random_arm(&mut rng, n);
            let qs = uniform(&mut rng, 100, n, PI);
            tally.run(&arm, &qs, &mut answers);
        }
        tally.print(&format!("r{n}"));
    }
    if let (Some(path), Some(answers)) = (dump, answers) {
        std::fs::write(&path, answers).expect("the answers' file can be written");
    }
}
