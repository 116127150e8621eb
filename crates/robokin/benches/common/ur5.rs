//! The UR5 (Universal Robots' published DH values) as a bare chain, shared by the criterion
//! benchmark and the instruction-count workload.

use robokin::model::LinkInertia;
use robokin::{chain_from_dh, Chain, Convention, DhRow, JointKind, Transform};
use std::f64::consts::FRAC_PI_2;

pub fn ur5() -> Chain {
    let d = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823];
    let a = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0];
    let alpha = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    let rows: Vec<DhRow> = (0..6)
        .map(|i| DhRow {
            kind: Some(JointKind::Revolute),
            theta: 0.0,
            d: d[i],
            a: a[i],
            alpha: alpha[i],
            limits: None,
            name: format!("q{}", i + 1),
        })
        .collect();
    chain_from_dh(
        &rows,
        Convention::Standard,
        Transform::IDENTITY,
        Transform::IDENTITY,
    )
    .expect("the UR5 table is valid")
}

/// The UR5 with Universal Robots' masses and centres of mass, each link's inertia that of a
/// uniform ball of radius 5 cm about its centre of mass (as bench/bench_dynamics.py's).
#[allow(dead_code)]
pub fn ur5_inertial() -> Chain {
    let mass = [3.7, 8.393, 2.33, 1.219, 1.219, 0.1879];
    let com = [
        [0.0, -0.02561, 0.00193],
        [0.2125, 0.0, 0.11336],
        [0.15, 0.0, 0.0265],
        [0.0, -0.0018, 0.01634],
        [0.0, 0.0018, 0.01634],
        [0.0, 0.0, -0.001159],
    ];
    let links = (0..6)
        .map(|i| {
            let j = 0.4 * mass[i] * 0.05 * 0.05;
            LinkInertia {
                mass: Some(mass[i]),
                com: Some(com[i]),
                inertia: Some([[j, 0.0, 0.0], [0.0, j, 0.0], [0.0, 0.0, j]]),
                ..LinkInertia::default()
            }
        })
        .collect();
    ur5()
        .with_inertias(links)
        .expect("the UR5's inertial data are valid")
}
