//! Two 7-joint arms as bare chains for the instruction-count workload: the Franka Panda
//! (modified DH and joint limits from Franka's "Robot and interface specifications", flange
//! 0.107 m as the tool, as the zoo's `panda.toml`) and the KUKA LBR iiwa 14 R820 (standard DH,
//! d = 0.36, 0.42, 0.40, 0.126 m, KUKA's limits ±170°, ±120°, ±170°, ±120°, ±170°, ±120°, ±175°).

use robokin::{chain_from_dh, Chain, Convention, DhRow, JointKind, Transform};
use std::f64::consts::{FRAC_PI_2, PI};

fn row(d: f64, a: f64, alpha: f64, limits: (f64, f64)) -> DhRow {
    DhRow {
        kind: Some(JointKind::Revolute),
        theta: 0.0,
        d,
        a,
        alpha,
        limits: Some(limits),
        name: String::new(),
    }
}

pub fn panda() -> Chain {
    let l = 2.8973;
    let rows = [
        row(0.333, 0.0, 0.0, (-l, l)),
        row(0.0, 0.0, -FRAC_PI_2, (-1.7628, 1.7628)),
        row(0.316, 0.0, FRAC_PI_2, (-l, l)),
        row(0.0, 0.0825, FRAC_PI_2, (-3.0718, -0.0698)),
        row(0.384, -0.0825, -FRAC_PI_2, (-l, l)),
        row(0.0, 0.0, FRAC_PI_2, (-0.0175, 3.7525)),
        row(0.0, 0.088, FRAC_PI_2, (-l, l)),
    ];
    let tool = Transform::translation([0.0, 0.0, 0.107]);
    chain_from_dh(&rows, Convention::Modified, Transform::IDENTITY, tool)
        .expect("the Panda's table is valid")
}

/// The iiwa's DH rows (standard convention, KUKA's limits).
pub fn iiwa_rows() -> Vec<DhRow> {
    let deg = PI / 180.0;
    let dims = [
        (0.36, -FRAC_PI_2, 170.0),
        (0.0, FRAC_PI_2, 120.0),
        (0.42, FRAC_PI_2, 170.0),
        (0.0, -FRAC_PI_2, 120.0),
        (0.4, -FRAC_PI_2, 170.0),
        (0.0, FRAC_PI_2, 120.0),
        (0.126, 0.0, 175.0),
    ];
    dims.iter()
        .map(|&(d, alpha, lim)| row(d, 0.0, alpha, (-lim * deg, lim * deg)))
        .collect()
}

pub fn iiwa() -> Chain {
    let id = Transform::IDENTITY;
    chain_from_dh(&iiwa_rows(), Convention::Standard, id, id).expect("the iiwa's table is valid")
}
