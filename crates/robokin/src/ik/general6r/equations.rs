//! The fourteen Raghavan–Roth equations of a pose, and the elimination of the first two joint
//! angles from them.
//!
//! With the chain read in slots `0..6` (see [`super::Layout`]), joint frames `F_k` (z along
//! the axis of slot `k` at `q = 0`) and `K_k = F_{k−1}⁻¹ F_k`, the pose `G = e_0 ⋯ e_5` reads
//! `G' = F_0⁻¹ G F_5 = Z_0 K_1 Z_1 K_2 Z_2 K_3 Z_3 K_4 Z_4 K_5 Z_5` (`Z_k` the rotation about z by
//! `θ_k`). Moving `Z_0, K_1, Z_1` to the left and dropping `Z_5` (which fixes the origin `o`
//! and the axis `e_z` of the last frame):
//!
//! `Rz(−θ_1) K_1⁻¹ Rz(−θ_0) G' (o, e_z) = K_2 Z_2 K_3 Z_3 K_4 Z_4 K_5 (o, e_z)`,
//!
//! a point `p` and a unit direction `l` computed two ways. Both sides give the 14 quantities
//! `f = (p, l, p·p, p·l, p × l, (p·p) l − 2 (p·l) p)`; under a rigid motion `(R, t)` these map
//! linearly, with coefficients linear in the entries of `R` (the terms quadratic in `R` of
//! the last vector collect into `2 t × R (l × p)`), so the left side is of degree one in
//! `(cos θ_k, sin θ_k)` of each of `θ_0, θ_1`, the right side of each of `θ_2, θ_3, θ_4`.
//! Their coefficients are read off by evaluating each side at the angles `0, π/2, π` of
//! every variable: `f = a + b cos θ + c sin θ` gives `a = (f(0) + f(π))/2`,
//! `b = (f(0) − f(π))/2`, `c = f(π/2) − a`.
//!
//! Writing `P m₁₂ = Q m₃₄₅` (`m₁₂` the eight products `{1, c_0, s_0} ⊗ {1, c_1, s_1}` but the
//! constant, whose column moves into `Q`'s; `m₃₄₅` the 27 products for `θ_2, θ_3, θ_4`), a
//! QR decomposition of the 14 × 8 matrix `P` gives the six equations `(Qᵀ_QR Q)_{8..14} m₃₄₅
//! = 0` free of `θ_0, θ_1` (Manocha & Canny, "Efficient inverse kinematics for general 6R
//! manipulators", IEEE T-RA 10(5), 1994), and `m₁₂ = R⁻¹ (Qᵀ_QR Q)_{0..8} m₃₄₅` once
//! `θ_2, θ_3, θ_4` are known.

use super::well_conditioned;
use crate::spatial::{cross, dot, scale, sub, Transform, Vec3};
use nalgebra::{SMatrix, SVector};

/// The 14 Raghavan–Roth quantities of a point and a direction.
pub(super) type Rr = [f64; 14];

/// The arm side's terms: `{1, c_2, s_2} ⊗ {1, c_3, s_3} ⊗ {1, c_4, s_4}`,
/// index `9 a_2 + 3 a_3 + a_4`.
pub(super) const ARM_TERMS: usize = 27;

/// `(cos, sin)` of the evaluation angles `0, π/2, π`, exact.
const GRID: [(f64, f64); 3] = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0)];

/// The evaluation values `0, 1, −1` of a prismatic slot's scaled variable `d / L`.
const SLIDE_GRID: [f64; 3] = [0.0, 1.0, -1.0];

/// A slot's joint variable: a turn `(cos θ, sin θ)` about, or a slide `d` along, the slot's
/// z axis.
#[derive(Clone, Copy, Debug)]
pub(super) enum Var {
    Turn(f64, f64),
    Slide(f64),
}

impl Var {
    /// The variable at grid point `i` of a slot: the angles `0, π/2, π`, or the slides
    /// `0, L, −L` of a prismatic slot (`length = L`).
    fn grid(prismatic: bool, i: usize, length: f64) -> Var {
        if prismatic {
            Var::Slide(SLIDE_GRID[i] * length)
        } else {
            Var::Turn(GRID[i].0, GRID[i].1)
        }
    }

    /// The inverse motion.
    fn inverse(self) -> Var {
        match self {
            Var::Turn(c, s) => Var::Turn(c, -s),
            Var::Slide(d) => Var::Slide(-d),
        }
    }

    /// The slot's basis `{1, cos θ, sin θ}`, or `{1, d/L, (d/L)²}` for a slide.
    pub(super) fn basis(self, length: f64) -> [f64; 3] {
        match self {
            Var::Turn(c, s) => [1.0, c, s],
            Var::Slide(d) => {
                let x = d / length;
                [1.0, x, x * x]
            }
        }
    }

    /// The variable of the joint value `x` (radians, or metres when `prismatic`).
    pub(super) fn of(prismatic: bool, x: f64) -> Var {
        if prismatic {
            Var::Slide(x)
        } else {
            let (s, c) = x.sin_cos();
            Var::Turn(c, s)
        }
    }

    /// The motion as a transform.
    pub(super) fn transform(self) -> Transform {
        match self {
            Var::Turn(c, s) => Transform {
                r: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
                p: [0.0; 3],
            },
            Var::Slide(d) => Transform {
                r: Transform::IDENTITY.r,
                p: [0.0, 0.0, d],
            },
        }
    }
}

/// Below this ratio of the smallest to the largest diagonal entry of `R`, `P` counts as rank
/// deficient and the layout does not apply to the pose.
const RANK_TOL: f64 = 1e-9;

/// `f(p, l)`: `p`, `l`, `p·p`, `p·l`, `p × l`, `(p·p) l − 2 (p·l) p`.
pub(super) fn rr14(p: Vec3, l: Vec3) -> Rr {
    let (pp, pl) = (dot(p, p), dot(p, l));
    let x = cross(p, l);
    let y = sub(scale(l, pp), scale(p, 2.0 * pl));
    [
        p[0], p[1], p[2], l[0], l[1], l[2], pp, pl, x[0], x[1], x[2], y[0], y[1], y[2],
    ]
}

/// `Rz(θ) v` for `(cos θ, sin θ) = (c, s)`.
fn rot_z(c: f64, s: f64, v: Vec3) -> Vec3 {
    [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]]
}

/// `(p, l)` moved by the slot motion `v`: turned about, or slid along, z.
fn apply(v: Var, (p, l): (Vec3, Vec3)) -> (Vec3, Vec3) {
    match v {
        Var::Turn(c, s) => (rot_z(c, s, p), rot_z(c, s, l)),
        Var::Slide(d) => ([p[0], p[1], p[2] + d], l),
    }
}

/// `t · V · (p, l)` as a point and a direction (`V` the slot motion `v`).
fn move_line(t: &Transform, v: Var, line: (Vec3, Vec3)) -> (Vec3, Vec3) {
    let (p, l) = apply(v, line);
    let q = t.rotate(p);
    ([q[0] + t.p[0], q[1] + t.p[1], q[2] + t.p[2]], t.rotate(l))
}

/// Turns values at the grid points of the variable of `stride` into the coefficients of its
/// basis, in place, for every index whose digit of that variable is 0: at the angles
/// `0, π/2, π` into those of `1, cos, sin`; for a `prismatic` slot at `d/L = 0, 1, −1` into
/// those of `1, d/L, (d/L)²`.
fn fit_axis(v: &mut [Rr], stride: usize, prismatic: bool) {
    let bases = (0..v.len()).filter(|b| (b / stride).is_multiple_of(3));
    if prismatic {
        for b in bases {
            let (f0, f1, f2) = (v[b], v[b + stride], v[b + 2 * stride]);
            v[b + stride] = std::array::from_fn(|e| 0.5 * (f1[e] - f2[e]));
            v[b + 2 * stride] = std::array::from_fn(|e| 0.5 * (f1[e] + f2[e]) - f0[e]);
        }
        return;
    }
    for b in bases {
        let (f0, f1, f2) = (v[b], v[b + stride], v[b + 2 * stride]);
        let a: Rr = std::array::from_fn(|e| 0.5 * (f0[e] + f2[e]));
        v[b + stride] = std::array::from_fn(|e| 0.5 * (f0[e] - f2[e]));
        v[b + 2 * stride] = std::array::from_fn(|e| f1[e] - a[e]);
        v[b] = a;
    }
}

/// The pose side `f(Z_1⁻¹ K_1⁻¹ Z_0⁻¹ (g, n))`, `(g, n)` the line `G' (o, e_z)`: its
/// coefficients over `{1, c_0, s_0} ⊗ {1, c_1, s_1}` (index `3 a_0 + a_1`; a prismatic
/// slot's basis `{1, d/L, (d/L)²}` in place of its `{1, c, s}`). `prismatic` is of slots 0, 1.
pub(super) fn pose_side(
    k1_inv: &Transform,
    g: Vec3,
    n: Vec3,
    prismatic: [bool; 2],
    length: f64,
) -> [Rr; 9] {
    let mut v = [[0.0; 14]; 9];
    for i0 in 0..3 {
        let v0 = Var::grid(prismatic[0], i0, length).inverse();
        let line = move_line(k1_inv, v0, (g, n));
        for i1 in 0..3 {
            let (p, l) = apply(Var::grid(prismatic[1], i1, length).inverse(), line);
            v[3 * i0 + i1] = rr14(p, l);
        }
    }
    fit_axis(&mut v, 3, prismatic[0]);
    fit_axis(&mut v, 1, prismatic[1]);
    v
}

/// The arm side `f(K_2 Z_2 K_3 Z_3 K_4 Z_4 K_5 (o, e_z))` over the [`ARM_TERMS`];
/// `prismatic` is of slots 2, 3, 4.
pub(super) fn arm_side(k: &[Transform; 6], prismatic: [bool; 3], length: f64) -> [Rr; ARM_TERMS] {
    let mut v = [[0.0; 14]; ARM_TERMS];
    let last = (k[5].p, k[5].z_axis());
    for i4 in 0..3 {
        let l4 = move_line(&k[4], Var::grid(prismatic[2], i4, length), last);
        for i3 in 0..3 {
            let l3 = move_line(&k[3], Var::grid(prismatic[1], i3, length), l4);
            for i2 in 0..3 {
                let (p, l) = move_line(&k[2], Var::grid(prismatic[0], i2, length), l3);
                v[9 * i2 + 3 * i3 + i4] = rr14(p, l);
            }
        }
    }
    fit_axis(&mut v, 9, prismatic[0]);
    fit_axis(&mut v, 3, prismatic[1]);
    fit_axis(&mut v, 1, prismatic[2]);
    v
}

/// The equations left after eliminating `θ_0, θ_1`.
pub(super) struct Eliminated {
    /// `e[r] · m₃₄₅ = 0`, six equations over the [`ARM_TERMS`].
    pub e: [[f64; ARM_TERMS]; 6],
    /// `m₁₂ = x m₃₄₅`: the eight terms of the pose side (index `3 a_0 + a_1 − 1`).
    pub x: [[f64; ARM_TERMS]; 8],
}

/// Eliminates `θ_0, θ_1` from `P m₁₂ = Q m₃₄₅`; `None` when `P` is rank deficient (the two
/// first axes of the layout are in special position, see [`RANK_TOL`]).
pub(super) fn eliminate(pose: &[Rr; 9], arm: &[Rr; ARM_TERMS]) -> Option<Eliminated> {
    let p8 = SMatrix::<f64, 14, 8>::from_fn(|r, c| pose[c + 1][r]);
    let mut q = SMatrix::<f64, 14, ARM_TERMS>::from_fn(|r, c| arm[c][r]);
    for r in 0..14 {
        q[(r, 0)] -= pose[0][r];
    }
    let qr = p8.col_piv_qr();
    let rmat = qr.r();
    if !well_conditioned(&rmat, RANK_TOL) {
        return None;
    }
    qr.q_tr_mul(&mut q);
    let top: SMatrix<f64, 8, ARM_TERMS> = q.fixed_rows::<8>(0).into_owned();
    let mut x = rmat.solve_upper_triangular(&top)?;
    qr.p().inv_permute_rows(&mut x);
    let mut out = Eliminated {
        e: [[0.0; ARM_TERMS]; 6],
        x: [[0.0; ARM_TERMS]; 8],
    };
    for c in 0..ARM_TERMS {
        for r in 0..6 {
            out.e[r][c] = q[(8 + r, c)];
        }
        for r in 0..8 {
            out.x[r][c] = x[(r, c)];
        }
    }
    Some(out)
}

/// The 27 products of the bases of slots 2, 3, 4 at their values `x` (`{1, c, s}` of an
/// angle, `{1, d/L, (d/L)²}` of a slide; `prismatic` of the three slots).
pub(super) fn arm_terms(x: [f64; 3], prismatic: [bool; 3], length: f64) -> SVector<f64, ARM_TERMS> {
    let b: [[f64; 3]; 3] = std::array::from_fn(|i| Var::of(prismatic[i], x[i]).basis(length));
    SVector::from_fn(|i, _| b[0][i / 9] * b[1][(i / 3) % 3] * b[2][i % 3])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fitted coefficients reproduce both sides at values off the grid, for every
    /// choice of revolute or prismatic slots.
    #[test]
    fn coefficients_reproduce_both_sides() {
        let t = |a: f64, b: f64, p: Vec3| {
            let r = Transform::rot_x(a).compose(&Transform::rot_z(b));
            Transform { r: r.r, p }
        };
        let k = [
            Transform::IDENTITY,
            t(0.3, -0.2, [0.1, 0.2, 0.3]),
            t(1.1, 0.4, [0.5, -0.1, 0.2]),
            t(-0.7, 0.9, [0.2, 0.3, -0.4]),
            t(0.5, -1.3, [-0.3, 0.1, 0.6]),
            t(1.9, 0.2, [0.1, -0.2, 0.15]),
        ];
        let length = 1.7;
        for kinds in 0..32u32 {
            let pr: [bool; 5] = std::array::from_fn(|i| kinds >> i & 1 == 1);
            let arm_kinds = [pr[2], pr[3], pr[4]];
            let arm = arm_side(&k, arm_kinds, length);
            let x = [0.37, -1.21, 2.3];
            let m = arm_terms(x, arm_kinds, length);
            let mut line = (k[5].p, k[5].z_axis());
            for j in (2..5).rev() {
                line = move_line(&k[j], Var::of(pr[j], x[j - 2]), line);
            }
            let direct = rr14(line.0, line.1);
            for e in 0..14 {
                let fitted: f64 = (0..ARM_TERMS).map(|i| arm[i][e] * m[i]).sum();
                assert!(
                    (fitted - direct[e]).abs() < 1e-12,
                    "{kinds} {e}: {fitted} {direct:?}"
                );
            }
            let (g, n) = ([0.3, -0.4, 0.8], [0.0, 0.6, 0.8]);
            let pose = pose_side(&k[1].inverse(), g, n, [pr[0], pr[1]], length);
            let (x0, x1) = (Var::of(pr[0], 0.8), Var::of(pr[1], -2.6));
            let line = move_line(&k[1].inverse(), x0.inverse(), (g, n));
            let (p, l) = apply(x1.inverse(), line);
            let direct = rr14(p, l);
            let (b0, b1) = (x0.basis(length), x1.basis(length));
            for e in 0..14 {
                let fitted: f64 = (0..9).map(|i| pose[i][e] * b0[i / 3] * b1[i % 3]).sum();
                assert!((fitted - direct[e]).abs() < 1e-12, "{kinds} {e}");
            }
        }
    }
}
