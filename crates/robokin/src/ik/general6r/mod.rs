//! Every solution of a general six-joint arm: six revolute joints, or with one prismatic
//! joint anywhere, or two neighbouring ones (5R1P, 4R2P); the Raghavan–Roth elimination in
//! the Manocha–Canny form (Raghavan & Roth, "Inverse kinematics of the general 6R
//! manipulator and related linkages", J. Mech. Des. 115, 1993; Manocha & Canny, IEEE T-RA
//! 10(5), 1994).
//!
//! The chain is given by its joint lines at `q = 0` (unit axes `h_i` through points `p_i`,
//! base coordinates; a prismatic joint slides along `h_i`) and a pose by `G = T M⁻¹ = e_1(q_1)
//! ⋯ e_6(q_6)` (see [`super::analytic`]). A [`Layout`] reads the chain in six slots, from its
//! first or (the chain reversed: `G⁻¹` the product of the inverse motions in reverse order)
//! its last joint, shifted cyclically by `s` (`e_{s+1} ⋯ e_6 ẽ_1 ⋯ ẽ_s = G` with `ẽ_i = G⁻¹
//! e_i G`, the motion about the line `G⁻¹ (h_i, p_i)`). Per pose:
//!
//! 1. `equations`: the 14 Raghavan–Roth equations of the slots, and the elimination of the
//!    first two angles by a QR decomposition: six equations in `θ_2, θ_3, θ_4` of the slots;
//! 2. `eigen`: a 12 × 12 quadratic matrix polynomial in `x = tan((θ_2 − δ)/2)`, its real
//!    eigenvalues (24 × 24 companion matrix, real Schur form) and eigenvectors, which give
//!    `θ_3, θ_4`;
//! 3. back-substitution: `θ_0, θ_1` from the eliminated terms, `θ_5` from the remaining
//!    rotation;
//! 4. `polish`: Newton steps on the full pose, to 1e-15 (lengths over the arm's size,
//!    radians).
//!
//! A layout whose elimination is degenerate for a pose (the first two axes of the slots in
//! special position, or a leading matrix singular for every rotation `δ`) is skipped for the
//! next; when the distinct solutions found are odd in number (the real roots of the degree-16
//! polynomial are even in number, counted with multiplicity: one was lost, a double root or a
//! near-degenerate pose) the next layout is solved too and its solutions merged. A chain is
//! accepted when some layouts recover test configurations (see [`General6R::new`]); those
//! layouts are kept in order.
//!
//! # Prismatic joints
//!
//! A slot's motion `Z_k` is the turn `Rz(θ_k)` or the slide `Tz(d_k)`. The 14 quantities
//! `f(p, l)` of a line moved by a slide, `p → p + d e_z` and `l` unchanged, are of degree two
//! in `d`: `p`, `p·l`, `p × l` of degree one, `p·p` and `(p·p) l − 2 (p·l) p` of degree two
//! (`(p·p + 2 d p_z + d²) l − 2 (p·l + d l_z)(p + d e_z)`); as for a turn, the map of `f` is
//! linear. So in the structure above a slide takes the place of a turn with the basis `{1, y,
//! y²}`, `y = d/L` (`L` the arm's length), for `{1, cos θ, sin θ}`: the coefficients are fitted
//! at `y = 0, 1, −1`; `P m₁₂ = Q m₃₄₅` and its elimination are unchanged; in the eigenvalue
//! slot `y = (x + τ)/(1 − τ x)` (`τ = tan(δ/2)`, the turn's `θ = φ + δ` as a Möbius move of
//! `tan(θ/2)`) keeps `M(x)` quadratic, and in slots 3, 4 `y` is itself the variable of `v`.
//! Where a slide can stand:
//!
//! - not in slot 5, whose turn is dropped because it fixes the point `o` of the last frame (a
//!   slide moves it);
//! - one slide in slots 0–4: the elimination applies, every placement of one prismatic joint
//!   has ten layouts (of the twelve, all but the two with it in slot 5), and the degree of
//!   `det M` leaves at most 16 solutions (5R1P; Raghavan & Roth 1993);
//! - two slides only in slots 2, 3: in slots 0, 1 the pair's 14 × 8 matrix `P` is rank
//!   deficient (`l` no longer depends on them), and in the other placements `M(x)` is singular
//!   for every `x` (measured on random arms: the leading matrix singular for every `δ`).
//!   Slots 2, 3 hold joints `i, i + 1` of the loop (cyclically: 6 and 1 through `G`), so two
//!   neighbouring prismatic joints are solved, at most 8 solutions (4R2P), in two layouts
//!   (forwards and reversed); two apart and three or more are refused (see
//!   [`ClosedFormError::PrismaticPlacement`](crate::errors::ClosedFormError)).
//!
//! Back-substitution reads a slide from `m₁₂` or `v` as `y`, and [`polish`] moves a prismatic
//! coordinate along its axis (a length, never wrapped); two solutions are one when their
//! slides differ by at most `SAME` times `L`.
mod eigen;
mod equations;
pub mod oracle;
mod polish;

use crate::spatial::{Transform, Vec3};
use eigen::Triples;
use equations::{arm_side, arm_terms, eliminate, pose_side, Var};
use polish::Lines;

/// The most candidates of a pose (real eigenvalues, merged over layouts).
pub const MAX_CANDIDATES: usize = 32;

/// A polished candidate with an error at most this is a solution.
pub const SOLVED: f64 = 1e-12;

/// Two solutions closer than this in every angle (radians, modulo 2π) and slide (over the
/// arm's length) are one.
const SAME: f64 = 1e-8;

/// Whether `a` and `b` differ by at most `tol` in every joint: angles modulo 2π, slides (the
/// joints `prismatic`) over `length`.
fn same_q(a: &[f64; 6], b: &[f64; 6], prismatic: &[bool; 6], length: f64, tol: f64) -> bool {
    (0..6).all(|i| {
        if prismatic[i] {
            return (a[i] - b[i]).abs() <= tol * length;
        }
        let d = (a[i] - b[i]).rem_euclid(std::f64::consts::TAU);
        d.min(std::f64::consts::TAU - d) <= tol
    })
}

/// How the chain is read in slots: from its first joint or reversed, shifted by `shift`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    pub reversed: bool,
    pub shift: u8,
}

/// A general six-joint arm's solver, set up once per chain.
#[derive(Clone, Debug)]
pub struct General6R {
    h: [Vec3; 6],
    p: [Vec3; 6],
    c: Vec3,
    length: f64,
    /// Which joints are prismatic (chain order).
    prismatic: [bool; 6],
    /// The layouts that recovered the test configurations, best first.
    layouts: Vec<Layout>,
}

/// The candidates of a pose: joint angles in chain order, polished, with their errors.
#[derive(Clone, Copy, Debug)]
pub struct Candidates {
    pub q: [[f64; 6]; MAX_CANDIDATES],
    pub error: [f64; MAX_CANDIDATES],
    pub count: usize,
}

impl Default for Candidates {
    fn default() -> Self {
        Candidates {
            q: [[0.0; 6]; MAX_CANDIDATES],
            error: [f64::INFINITY; MAX_CANDIDATES],
            count: 0,
        }
    }
}

impl Candidates {
    /// The number of distinct candidates that solve the pose.
    fn solved(&self) -> usize {
        (0..self.count).filter(|&i| self.error[i] <= SOLVED).count()
    }

    /// Adds `q` unless a candidate is the same (keeping the smaller error; see [`same_q`]).
    fn add(&mut self, q: [f64; 6], error: f64, prismatic: &[bool; 6], length: f64) {
        let same = |a: &[f64; 6]| same_q(a, &q, prismatic, length, SAME);
        if let Some(k) = (0..self.count).find(|&k| same(&self.q[k])) {
            if error < self.error[k] {
                (self.q[k], self.error[k]) = (q, error);
            }
            return;
        }
        if self.count < MAX_CANDIDATES {
            (self.q[self.count], self.error[self.count]) = (q, error);
            self.count += 1;
        }
    }
}

/// Whether the smallest diagonal entry of the triangular factor `u` (absolute) is above `tol`
/// times the largest: the factored matrix is far from singular.
fn well_conditioned<const R: usize, const C: usize>(
    u: &nalgebra::SMatrix<f64, R, C>,
    tol: f64,
) -> bool {
    let d = (0..R.min(C)).map(|i| u[(i, i)].abs());
    let (lo, hi) = d.fold((f64::INFINITY, 0.0f64), |(lo, hi), x| {
        (lo.min(x), hi.max(x))
    });
    lo > tol * hi
}

/// Test configurations of [`General6R::new`] (radians, or for a prismatic joint times the arm's
/// length over π; arbitrary values spread over the turn). Eight, so that a layout that is
/// ill-conditioned for an arm near a special geometry (within about 1e-6 of a closed-form family)
/// fails on some of them and is left out.
const TEST_Q: [[f64; 6]; 8] = [
    [0.41, -0.33, 0.92, 1.23, -0.61, 0.27],
    [-1.13, 0.71, -0.52, 2.04, 0.83, -2.31],
    [2.21, 1.52, -1.93, -0.44, 2.87, 1.02],
    [-2.64, -1.87, 2.48, -2.93, -1.42, 2.66],
    [1.37, 2.76, 0.18, -1.71, 2.29, -0.93],
    [-0.27, -2.58, -2.87, 0.66, -2.71, -1.58],
    [2.93, 0.09, 1.47, 2.71, 0.47, 2.04],
    [-1.82, 1.21, -1.11, -2.26, -0.19, -2.82],
];

impl General6R {
    /// Sets up the solver of the chain with joint lines `(h_i, p_i)` (unit axes; the joints
    /// `prismatic` slide along `h_i`) and tool origin `c` at `q = 0`, of size `length`;
    /// `None` when no layout's elimination recovers the test configurations (an arm in
    /// special position for all of them, or its prismatic joints placed so that every layout
    /// has one in slot 5, see [`Layout`]).
    pub fn new(
        h: [Vec3; 6],
        p: [Vec3; 6],
        c: Vec3,
        length: f64,
        prismatic: [bool; 6],
    ) -> Option<General6R> {
        let mut s = General6R {
            h,
            p,
            c,
            length,
            prismatic,
            layouts: Vec::new(),
        };
        let lines = s.lines();
        let mut good = Vec::new();
        let tests = TEST_Q.map(|q| {
            std::array::from_fn(|i| {
                if prismatic[i] {
                    q[i] * length / std::f64::consts::PI
                } else {
                    q[i]
                }
            })
        });
        for reversed in [false, true] {
            for shift in 0..6 {
                let layout = Layout { reversed, shift };
                let recovers = tests.iter().all(|q| {
                    let g = lines.product(q);
                    let mut out = Candidates::default();
                    s.solve_layout(&g, layout, &mut out);
                    (0..out.count).any(|k| {
                        out.error[k] <= SOLVED && same_q(&out.q[k], q, &prismatic, length, 1e-6)
                    })
                });
                if recovers {
                    good.push(layout);
                }
            }
        }
        if good.is_empty() {
            return None;
        }
        s.layouts = good;
        Some(s)
    }

    fn lines(&self) -> Lines<'_> {
        Lines {
            h: &self.h,
            p: &self.p,
            prismatic: &self.prismatic,
            c: self.c,
            length: self.length,
        }
    }

    /// The layouts in use, best first.
    pub fn layouts(&self) -> &[Layout] {
        &self.layouts
    }

    /// Which joints are prismatic (chain order).
    pub fn prismatic(&self) -> &[bool; 6] {
        &self.prismatic
    }

    /// Every solution of `e_1(q_1) ⋯ e_6(q_6) = g`, polished, into `out` (chain order,
    /// angles not wrapped); candidates that do not reach the pose (their error above
    /// [`SOLVED`]: out of reach, a least-squares minimum) are kept with their error.
    pub fn solve(&self, g: &Transform, out: &mut Candidates) {
        out.count = 0;
        for &layout in &self.layouts {
            if !self.solve_layout(g, layout, out) {
                continue;
            }
            let n = out.solved();
            if n > 0 && n.is_multiple_of(2) {
                break;
            }
        }
    }

    /// The candidates of one layout, merged into `out`; false when its elimination is
    /// degenerate for this pose, or does not apply (a prismatic joint in slot 5).
    fn solve_layout(&self, g: &Transform, layout: Layout, out: &mut Candidates) -> bool {
        let shift = layout.shift as usize;
        let joint = |slot: usize| {
            let j = (slot + shift) % 6;
            if layout.reversed {
                5 - j
            } else {
                j
            }
        };
        let slide: [bool; 6] = std::array::from_fn(|k| self.prismatic[joint(k)]);
        if slide[5] {
            return false;
        }
        // The lines and the pose as the layout reads them.
        let (mut h, mut p, mut gl) = (self.h, self.p, *g);
        if layout.reversed {
            for j in 0..6 {
                h[j] = self.h[5 - j].map(|x| -x);
                p[j] = self.p[5 - j];
            }
            gl = g.inverse();
        }
        let gl_inv = gl.inverse();
        let frame = |k: usize| {
            let j = (k + shift) % 6;
            let f = Transform {
                r: Transform::align_z_to(h[j]).r,
                p: p[j],
            };
            if k + shift >= 6 {
                gl_inv.compose(&f)
            } else {
                f
            }
        };
        let f: [Transform; 6] = std::array::from_fn(frame);
        let mut k = [Transform::IDENTITY; 6];
        for i in 1..6 {
            k[i] = f[i - 1].inverse().compose(&f[i]);
        }
        let gp = f[0].inverse().compose(&gl).compose(&f[5]);
        let len = self.length;
        let arm_slides = [slide[2], slide[3], slide[4]];
        let Some(el) = eliminate(
            &pose_side(
                &k[1].inverse(),
                gp.p,
                gp.z_axis(),
                [slide[0], slide[1]],
                len,
            ),
            &arm_side(&k, arm_slides, len),
        ) else {
            return false;
        };
        let mut triples = Triples::default();
        if !eigen::solve(&el.e, arm_slides, len, &mut triples) {
            return false;
        }
        let lines = self.lines();
        // A slot's value from the m₁₂ entries of its basis functions 1 and 2 (see
        // `Var::basis`): an angle from (cos, sin), a slide from d/L.
        let value = |slide: bool, b1: f64, b2: f64| {
            if slide {
                b1 * len
            } else {
                b2.atan2(b1)
            }
        };
        for t in &triples.theta[..triples.count] {
            let m = arm_terms(*t, arm_slides, len);
            let m12: [f64; 8] =
                std::array::from_fn(|r| (0..m.len()).map(|c| el.x[r][c] * m[c]).sum());
            // m₁₂ index 3 a_0 + a_1 − 1: slot 1's basis functions 1, 2 at 0, 1; slot 0's at
            // 2, 5.
            let mut th = [
                value(slide[0], m12[2], m12[5]),
                value(slide[1], m12[0], m12[1]),
                t[0],
                t[1],
                t[2],
                0.0,
            ];
            // θ_5: what is left of G' is Rz(θ_5).
            let mut rest = Transform::IDENTITY;
            for i in 0..5 {
                let motion = Var::of(slide[i], th[i]).transform();
                rest = rest.compose(&motion).compose(&k[i + 1]);
            }
            let z5 = rest.inverse().compose(&gp);
            th[5] = z5.r[1][0].atan2(z5.r[0][0]);
            // Slots to the chain's joints.
            let mut q = [0.0; 6];
            for (slot, &x) in th.iter().enumerate() {
                q[joint(slot)] = x;
            }
            let error = lines.polish(g, &mut q);
            out.add(q, error, &self.prismatic, len);
        }
        true
    }
}

#[cfg(test)]
mod tests;
