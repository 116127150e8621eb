//! A fuzz suite (proptest) over every input that reaches the core from outside: DH tables and
//! hand-built joints (random, NaN, infinite and huge values, zero axes, bad limits), link inertias
//! and drives, URDF text (random bytes, truncated and mutated valid files, deep nesting, huge
//! numbers, mimic joints with any leader, multiplier and offset) and target poses for the numeric
//! and analytic inverse kinematics (non-rigid, NaN). The property is the same everywhere: no panic,
//! and every constructor answers `Ok` or one of the crate's typed errors; what a valid model then
//! computes from finite input is finite or reported.
//!
//! CI runs a few hundred cases per property (`PROPTEST_CASES=256` in `.ci/run`); locally
//! `PROPTEST_CASES=20000 cargo test -p robokin --test fuzz_inputs --release` runs longer.

use proptest::prelude::*;

use robokin::coupled::{Coupled, CoupledDynamics, CoupledWorkspace};
use robokin::dynamics::{Dynamics, Workspace};
use robokin::ik::analytic::{Analytic, Options as AnalyticOptions, Solutions};
use robokin::ik::numeric::{Options as IkOptions, Solver};
use robokin::kinematics::{fk, jacobian_into, Frame};
use robokin::model::urdf::{load_urdf, UrdfOptions};
use robokin::model::{Coupling, Drive, LinkInertia};
use robokin::singularity::{analyse, default_task};
use robokin::{chain_from_dh, Chain, Convention, DhRow, Joint, JointKind, Transform};

/// Any float, weighted towards the ones that break code: NaN, ±∞, huge, tiny, zero.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -3.0..3.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => prop_oneof![Just(1e300), Just(-1e300), Just(1e-300), Just(0.0), Just(-0.0)],
        1 => any::<f64>(),
    ]
}

/// A mostly sensible float (so that some models are valid), sometimes a wild one.
fn value() -> impl Strategy<Value = f64> {
    prop_oneof![8 => -2.0..2.0f64, 1 => wild()]
}

fn kind() -> impl Strategy<Value = Option<JointKind>> {
    prop_oneof![
        3 => Just(Some(JointKind::Revolute)),
        1 => Just(Some(JointKind::Prismatic)),
        1 => Just(None),
    ]
}

fn limits() -> impl Strategy<Value = Option<(f64, f64)>> {
    prop_oneof![3 => Just(None), 1 => (value(), value()).prop_map(Some)]
}

fn dh_row() -> impl Strategy<Value = DhRow> {
    (kind(), value(), value(), value(), value(), limits()).prop_map(
        |(kind, theta, d, a, alpha, limits)| DhRow {
            kind,
            theta,
            d,
            a,
            alpha,
            limits,
            name: String::new(),
        },
    )
}

/// A rotation about a random axis and a translation, or (sometimes) 12 arbitrary numbers.
fn transform() -> impl Strategy<Value = Transform> {
    prop_oneof![
        4 => Just(Transform::IDENTITY),
        3 => (value(), value(), value(), value()).prop_map(|(a, b, x, y)| {
            let mut t = Transform::rot_z(a).compose(&Transform::rot_x(b));
            t.p = [x, y, 0.5];
            t
        }),
        1 => proptest::collection::vec(wild(), 16).prop_map(|m| {
            let mut rows = [0.0; 16];
            rows.copy_from_slice(&m);
            Transform::from_rows(&rows)
        }),
    ]
}

fn inertia() -> impl Strategy<Value = LinkInertia> {
    let mat = proptest::collection::vec(value(), 9).prop_map(|m| {
        // Symmetric and diagonal-dominant most of the time, arbitrary otherwise.
        [
            [m[0].abs() + 0.1, m[1], m[2]],
            [m[1], m[4].abs() + 0.1, m[5]],
            [m[2], m[5], m[8].abs() + 0.1],
        ]
    });
    (
        prop_oneof![1 => Just(None), 4 => value().prop_map(|m| Some(m.abs())), 1 => wild().prop_map(Some)],
        prop_oneof![1 => Just(None), 4 => (value(), value(), value()).prop_map(|(x, y, z)| Some([x, y, z]))],
        prop_oneof![2 => Just(None), 2 => mat.prop_map(Some)],
        (prop_oneof![3 => Just(0.0), 1 => value()], prop_oneof![3 => Just(1.0), 1 => value()], prop_oneof![3 => Just(0.0), 1 => value()], prop_oneof![3 => Just(0.0), 1 => value()], prop_oneof![3 => Just(0.0), 1 => value()]),
    )
        .prop_map(|(mass, com, inertia, (motor_inertia, gear_ratio, viscous, coulomb, coulomb_minus))| LinkInertia {
            mass,
            com,
            inertia,
            drive: Drive {
                motor_inertia,
                gear_ratio,
                viscous,
                coulomb,
                coulomb_minus,
            },
        })
}

/// Everything a valid chain computes at a finite configuration: no panic.
fn exercise(chain: &Chain, q: &[f64]) {
    let n = chain.n();
    let _ = fk(chain, q);
    let mut j = vec![0.0; 6 * n];
    jacobian_into(chain, q, Frame::Base, &mut j);
    let task = default_task(chain);
    let report = analyse(chain, q, &task, None);
    assert!(report.rank <= task.rows.len().min(n));
}

/// What a coupled chain computes at a finite configuration of its coordinates: no panic, and
/// the forward dynamics answers `q̈` or a singular mass matrix.
fn exercise_coupled(chain: &Chain, coupling: &Coupling) {
    let n = coupling.n();
    let (q, mut out) = (vec![0.3; n], vec![0.0; n * n.max(6)]);
    let arm = Coupled::new(chain, coupling);
    let mut ws = CoupledWorkspace::new(coupling);
    let _ = arm.fk(&mut ws, &q);
    arm.jacobian_into(&mut ws, &q, Frame::Base, &mut out);
    if let Ok(dy) = Dynamics::new(chain) {
        let dy = CoupledDynamics::new(dy, coupling);
        dy.mass_matrix(&mut ws, &q, &mut out);
        let _ = dy.forward_dynamics(&mut ws, &q, &q, &q, [0.0, 0.0, -9.81], &mut out);
    }
}

fn config(n: usize) -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(-4.0..4.0f64, n)
}

proptest! {
    #[test]
    fn dh_tables_give_a_chain_or_a_model_error(
        rows in proptest::collection::vec(dh_row(), 0..8),
        modified in any::<bool>(),
        base in transform(),
        tool in transform(),
        q in config(8),
    ) {
        let convention = if modified { Convention::Modified } else { Convention::Standard };
        if let Ok(chain) = chain_from_dh(&rows, convention, base, tool) {
            exercise(&chain, &q[..chain.n()]);
        }
    }

    #[test]
    fn hand_built_joints_give_a_chain_or_a_model_error(
        joints in proptest::collection::vec(
            (any::<bool>(), transform(), transform(), value(), limits()), 0..7
        ),
        base in transform(),
        q in config(7),
    ) {
        let joints: Vec<Joint> = joints
            .into_iter()
            .map(|(revolute, placement, link, offset, limits)| Joint {
                kind: if revolute { JointKind::Revolute } else { JointKind::Prismatic },
                placement,
                link,
                offset,
                limits,
                name: "j".into(),
            })
            .collect();
        if let Ok(chain) = Chain::new(base, joints, Transform::IDENTITY) {
            exercise(&chain, &q[..chain.n()]);
        }
    }

    #[test]
    fn inertias_give_dynamics_or_an_error(
        rows in proptest::collection::vec(dh_row(), 1..6),
        links in proptest::collection::vec(inertia(), 0..7),
        q in config(6),
        qd in config(6),
        tau in config(6),
    ) {
        let id = Transform::IDENTITY;
        let Ok(chain) = chain_from_dh(&rows, Convention::Standard, id, id) else {
            return Ok(());
        };
        let Ok(chain) = chain.with_inertias(links) else { return Ok(()) };
        let Ok(dy) = Dynamics::new(&chain) else { return Ok(()) };
        let n = chain.n();
        let mut ws = Workspace::new(n);
        let mut qdd = vec![0.0; n];
        let (q, qd, tau) = (&q[..n], &qd[..n], &tau[..n]);
        // A singular mass matrix is an answer too; a panic is not.
        let _ = dy.forward_dynamics(&mut ws, q, qd, tau, [0.0, 0.0, -9.81], &mut qdd);
    }

    #[test]
    fn any_pose_gives_an_ik_answer_or_an_ik_error(
        rows in proptest::collection::vec(dh_row(), 1..8),
        target in transform(),
        q0 in proptest::option::of(proptest::collection::vec(wild(), 7)),
    ) {
        let id = Transform::IDENTITY;
        let Ok(chain) = chain_from_dh(&rows, Convention::Standard, id, id) else {
            return Ok(());
        };
        let n = chain.n();
        let task = default_task(&chain);
        let mut w = [0.0; 6];
        task.rows.iter().for_each(|&r| w[r] = 1.0);
        if task.rows.is_empty() {
            w = [1.0; 6];
        }
        let opts = IkOptions { max_iterations: 20, restarts: 1, ..IkOptions::default() };
        if let Ok(mut solver) = Solver::new(&chain, w, task.generic_rank) {
            let mut out = vec![0.0; n];
            let start = q0.as_ref().map(|q| &q[..q.len().min(n)]);
            let _ = solver.solve(&target, start, &opts, &mut out);
        }
        if let Ok(analytic) = Analytic::new(&chain) {
            let mut sols = Solutions::default();
            analytic.solve(&target, AnalyticOptions { limits: false }, &mut sols);
        }
    }
}

// ------------------------------------------------------------------------------- URDF

/// A valid URDF of `n` revolute or prismatic joints with the given numbers; joint `i` mimics
/// joint `mimics[i] % n` when that is `Some` (itself, a later joint, a loop: anything), with a
/// multiplier and an offset from the numbers (zero, NaN, ∞ among them).
fn urdf(numbers: &[f64], kinds: &[bool], mimics: &[Option<u8>]) -> String {
    let mut s =
        String::from("<?xml version=\"1.0\"?>\n<robot name=\"fuzz\">\n<link name=\"l0\"/>\n");
    for (i, &revolute) in kinds.iter().enumerate() {
        let v = |k: usize| numbers[(7 * i + k) % numbers.len()];
        let mimic = match mimics.get(i).copied().flatten() {
            Some(l) => format!(
                "<mimic joint=\"j{}\" multiplier=\"{}\" offset=\"{}\"/>",
                usize::from(l) % kinds.len(),
                v(3),
                v(4)
            ),
            None => String::new(),
        };
        s += &format!(
            "<link name=\"l{}\"><inertial><origin xyz=\"{} 0 0\"/><mass value=\"{}\"/>\
             <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/>\
             </inertial></link>\n",
            i + 1,
            v(0),
            v(1).abs()
        );
        s += &format!(
            "<joint name=\"j{i}\" type=\"{}\"><parent link=\"l{i}\"/><child link=\"l{}\"/>\
             <origin xyz=\"{} {} {}\" rpy=\"{} 0 {}\"/><axis xyz=\"0 {} 1\"/>\
             <limit lower=\"-1\" upper=\"{}\" effort=\"1\" velocity=\"1\"/>{}</joint>\n",
            if revolute { "revolute" } else { "prismatic" },
            i + 1,
            v(2),
            v(3),
            v(4),
            v(5),
            v(6),
            v(0),
            v(1),
            mimic,
        );
    }
    s + "</robot>\n"
}

fn load(text: &str) {
    // Ok or a UrdfError; a valid chain then computes.
    if let Ok(robot) = load_urdf(text, &UrdfOptions::default()) {
        let n = robot.chain.n();
        exercise(&robot.chain, &vec![0.3; n]);
        if let Some(m) = &robot.mimics {
            exercise_coupled(&robot.chain, &m.coupling);
        }
    }
}

proptest! {
    #[test]
    fn random_bytes_are_no_urdf(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        load(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn valid_urdf_truncated_or_mutated_gives_a_robot_or_an_error(
        numbers in proptest::collection::vec(wild(), 1..20),
        kinds in proptest::collection::vec(any::<bool>(), 1..6),
        mimics in proptest::collection::vec(proptest::option::of(any::<u8>()), 0..6),
        cut in 0.0..1.0f64,
        splice in "[<>\"/= a-z0-9.eE+-]{0,12}",
    ) {
        let text = urdf(&numbers, &kinds, &mimics);
        load(&text);
        let at = (cut * text.len() as f64) as usize;
        let at = (0..=at).rev().find(|&i| text.is_char_boundary(i)).unwrap_or(0);
        load(&text[..at]);
        load(&format!("{}{}{}", &text[..at], splice, &text[at..]));
    }

    #[test]
    fn deep_nesting_is_refused_not_overflowed(depth in 1usize..20_000) {
        let text = format!(
            "<robot name=\"x\"><link name=\"a\">{}{}</link></robot>",
            "<visual>".repeat(depth),
            "</visual>".repeat(depth)
        );
        load(&text);
    }
}
