//! Spherical-wrist arms whose first three joints include a prismatic one (other than the
//! Stanford arm's R R P with axes 1, 2 intersecting): the SCARA with a full wrist, the
//! cylindrical and the Cartesian (gantry) arms and their R P R / P R R / P R P / P P R
//! variants ([`Position::Prismatic`]).
//!
//! As for every spherical wrist, `G c = y` places the wrist centre `c` by the first three
//! joints alone, `e1 e2 e3 c = y`, where a prismatic joint's `e_i` is the translation by
//! `q_i h_i`. Two facts split this into the subproblems:
//!
//! - a rotation about an axis parallel to `k` keeps the component along `k` of a point (and
//!   a translation along `h` changes it by `q (k · h)`): a *height* equation, linear in the
//!   prismatic variables;
//! - a rotation about a line keeps the distance of a point from any point of that line.
//!
//! | joints | geometry | solve |
//! |---|---|---|
//! | R R P | axes 1 ∥ 2, joint 3 not normal to them (SCARA) | q3 from the height along axis 1, then SP3 (q2), SP1 (q1) |
//! | P R R | axes 2 ∥ 3, joint 1 not normal to them | q1 from the height along axis 2, then SP3, SP1 |
//! | P R R | axes 2, 3 meet at `o` | q1 from a line–sphere intersection (`‖y − q1 h1 − o‖ = ‖c − o‖`), then SP2 |
//! | R P R | axes 1 ∥ 3, joint 2 not normal to them | q2 from the height along axis 1, q3 from SP3, q1 from SP1 |
//! | R P P, P R P, P P R | the revolute axis `k` not normal to both prismatic joints | a line in the plane of the two prismatic values (the height along `k`) met with the equal-distance quadric: a quadratic; then SP1 |
//! | P P P | independent directions (gantry) | a 3 × 3 linear solve |
//!
//! Up to 4 wrist-centre positions (P R R with intersecting axes), each with up to 2 wrists.
//! Degenerate poses give flagged free motions: the wrist centre on the revolute axis that
//! SP1 closes (the SCARA's or the cylindrical arm's on axis 1: that joint free), and, for
//! P R P whose prismatic directions can become parallel (both at the same angle to axis 2),
//! the pose where they are: the two prismatic joints then move together
//! ([`Free::Coupled`]). Arms whose positioning spans fewer than three directions (parallel
//! adjacent prismatic joints, a prismatic joint normal to the axes it must lift along,
//! coincident parallel axes) are refused at classification, as are the positionings that do
//! not split this way ([`ClosedFormError::WristPositioning`]).

use super::*;
use crate::ik::subproblems::EXACT_TOL;

/// How the first three joints of a spherical-wrist arm, one of them or more prismatic, place
/// the wrist centre (see the module's table).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Positioner {
    /// R R P, axes 1 and 2 parallel, joint 3 not normal to them (the SCARA).
    Scara,
    /// P R R, axes 2 and 3 parallel, joint 1 not normal to them.
    Parallel23,
    /// P R R, axes 2 and 3 intersecting.
    Intersecting23,
    /// R P R, axes 1 and 3 parallel, joint 2 not normal to them.
    Parallel13,
    /// R P P, the cylindrical arm (the revolute axis not normal to both prismatic joints, as
    /// for the next two).
    Cylindrical,
    /// P R P.
    PrismaticRevolutePrismatic,
    /// P P R.
    PrismaticPrismaticRevolute,
    /// P P P with independent directions (the Cartesian gantry).
    Cartesian,
}

impl Positioner {
    /// The family's readable name (see [`Family::name`]).
    pub fn name(self) -> &'static str {
        match self {
            Positioner::Scara => {
                "spherical wrist, axes 1 and 2 parallel, joint 3 prismatic (SCARA)"
            }
            Positioner::Parallel23 => "spherical wrist, joint 1 prismatic, axes 2 and 3 parallel",
            Positioner::Intersecting23 => {
                "spherical wrist, joint 1 prismatic, axes 2 and 3 intersect"
            }
            Positioner::Parallel13 => "spherical wrist, joint 2 prismatic, axes 1 and 3 parallel",
            Positioner::Cylindrical => "spherical wrist, joints 2 and 3 prismatic (cylindrical)",
            Positioner::PrismaticRevolutePrismatic => "spherical wrist, joints 1 and 3 prismatic",
            Positioner::PrismaticPrismaticRevolute => "spherical wrist, joints 1 and 2 prismatic",
            Positioner::Cartesian => "spherical wrist, joints 1, 2, 3 prismatic (Cartesian)",
        }
    }
}

/// Up to two real roots of `a t² + b t + c = 0` (see [`quadratic`]).
#[derive(Clone, Copy, Debug)]
struct Roots {
    t: [f64; 2],
    count: usize,
    exact: bool,
    /// Every `t` is a root (the coefficients vanish).
    free: bool,
}

/// The real roots of `a t² + b t + c = 0`, `t` a length of scale `l` (`a t²`, `b t`, `c`
/// compared as lengths squared, to [`EXACT_TOL`] `l²`): two, one (a double root, or `a` zero),
/// the least-squares `−b / 2a` of a negative discriminant (flagged inexact), or every `t`
/// (`free`, returned as 0) when all vanish. `c_size` is the size of the terms `c` was summed
/// from: a discriminant within the rounding of `b²` and `4 a c` is a double root (a tangent
/// line, the point on an axis), not two roots `√ε` apart.
fn quadratic(a: f64, b: f64, c: f64, c_size: f64, l: f64) -> Roots {
    let zero = EXACT_TOL * l * l;
    let one = |t: f64, exact: bool, free: bool| Roots {
        t: [t; 2],
        count: 1,
        exact,
        free,
    };
    if (a * l * l).abs() <= zero {
        if (b * l).abs() <= zero {
            let vanish = c.abs() <= zero;
            return one(0.0, vanish, vanish);
        }
        return one(-c / b, true, false);
    }
    let disc = b * b - 4.0 * a * c;
    let rounding = 16.0 * f64::EPSILON * (b * b + 4.0 * a.abs() * c_size);
    if disc <= rounding {
        let exact = -disc <= rounding + EXACT_TOL * (b * b + (4.0 * a * c).abs());
        return one(-0.5 * b / a, exact, false);
    }
    // The root of larger magnitude without cancellation, the other from the product c / a.
    let big = -0.5 * (b + b.signum() * disc.sqrt());
    Roots {
        t: [big / a, c / big],
        count: 2,
        exact: true,
        free: false,
    }
}

impl Analytic {
    /// The positioning of a spherical-wrist arm with a prismatic joint among joints 1 to 3
    /// (the wrist centre `self.c` set), or why it has no closed form here.
    pub(super) fn positioning(&self, tol: f64) -> Result<Positioner, ClosedFormError> {
        let (h, p) = (self.h, self.p);
        // A prismatic direction that changes the height along `k`.
        let lifts = |k: Vec3, i: usize| dot(k, h[i]).abs() > PARALLEL_TOL;
        // Parallel axes i, j that are distinct lines (coincident ones place nothing).
        let apart =
            |i: usize, j: usize| parallel(h[i], h[j]) && distance_to_line(p[j], p[i], h[i]) > tol;
        let types = || self.chain.joint_types()[..3].to_string();
        let rev = [self.revolute[0], self.revolute[1], self.revolute[2]];
        let pos = match rev {
            [true, true, false] if apart(0, 1) && lifts(h[0], 2) => Positioner::Scara,
            [false, true, true] if apart(1, 2) && lifts(h[1], 0) => Positioner::Parallel23,
            [false, true, true] if intersection(p[1], h[1], p[2], h[2], tol).is_some() => {
                Positioner::Intersecting23
            }
            [true, false, true] if apart(0, 2) && lifts(h[0], 1) => Positioner::Parallel13,
            [false, false, false] => {
                if dot(h[0], cross(h[1], h[2])).abs() <= PARALLEL_TOL {
                    return Err(ClosedFormError::DependentPrismatic);
                }
                Positioner::Cartesian
            }
            _ if rev.iter().filter(|&&r| r).count() == 1 => {
                let r = rev.iter().position(|&r| r).unwrap_or(0);
                let (i, j) = prismatic_pair(r);
                // Adjacent prismatic joints translate along fixed directions: parallel ones
                // span one.
                if j == i + 1 && parallel(h[i], h[j]) {
                    return Err(ClosedFormError::DependentPrismatic);
                }
                if !lifts(h[r], i) && !lifts(h[r], j) {
                    return Err(ClosedFormError::WristPositioning { types: types() });
                }
                [
                    Positioner::Cylindrical,
                    Positioner::PrismaticRevolutePrismatic,
                    Positioner::PrismaticPrismaticRevolute,
                ][r]
            }
            _ => return Err(ClosedFormError::WristPositioning { types: types() }),
        };
        Ok(pos)
    }

    /// Every solution of a spherical-wrist arm with prismatic positioning `kind`: the wrist
    /// centre's positions, then the wrist (as [`Analytic::spherical`]).
    pub(super) fn positioned(&self, g: &Transform, kind: Positioner, acc: &mut Acc<'_, '_>) {
        let opts = acc.opts;
        let y = apply(g, self.c);
        let mut first = [Partial::new(); 4];
        let count = match kind {
            Positioner::Scara => self.lifted_pair(y, (2, 0), (0, 1), opts, &mut first),
            Positioner::Parallel23 => self.lifted_pair(y, (0, 1), (1, 2), opts, &mut first),
            Positioner::Intersecting23 => self.prismatic_sphere(y, opts, &mut first),
            Positioner::Parallel13 => self.prismatic_between(y, opts, &mut first),
            Positioner::Cylindrical => self.two_prismatic(y, 0, opts, &mut first),
            Positioner::PrismaticRevolutePrismatic => self.two_prismatic(y, 1, opts, &mut first),
            Positioner::PrismaticPrismaticRevolute => self.two_prismatic(y, 2, opts, &mut first),
            Positioner::Cartesian => {
                let (h, b) = (self.h, sub(y, self.c));
                // Cramer's rule on [h1 h2 h3] q = y − c.
                let det = dot(h[0], cross(h[1], h[2]));
                let part = &mut first[0];
                part.q[0] = dot(b, cross(h[1], h[2])) / det;
                part.q[1] = dot(h[0], cross(b, h[2])) / det;
                part.q[2] = dot(h[0], cross(h[1], b)) / det;
                1
            }
        };
        for part in &first[..count] {
            if acc.done() {
                return;
            }
            let mut r = Transform::IDENTITY.r;
            for i in (0..3).filter(|&i| self.revolute[i]) {
                r = mat_mul(&r, &rot(self.h[i], part.q[i]));
            }
            self.wrist(&mat_t_mul(&r, &g.r), 3, *part, acc);
        }
    }

    /// SP1's angle for joint `joint` into `part` (the representative when it is free).
    fn pick_one(&self, a: Angle, joint: usize, opts: Options, part: &mut Partial) -> f64 {
        part.take(a);
        if a.free {
            *part = part.with_free(Free::Joint(joint as u8));
            self.rep(joint, opts)
        } else {
            a.theta
        }
    }

    /// The prismatic joint `m` lifts along the parallel revolute axes `(a, b)` (with the
    /// parallel pair turning the point `x`): `m` before the pair (P R R: `y − q h = e_a e_b c`)
    /// or after it (the SCARA: `y = e_a e_b (c + q h)`); the height along the axes, which
    /// the pair keeps, gives `q`, then [`Analytic::two_parallel`] the pair.
    fn lifted_pair(
        &self,
        y: Vec3,
        (m, axis): (usize, usize),
        (a, b): (usize, usize),
        opts: Options,
        out: &mut [Partial; 4],
    ) -> usize {
        let (h, c) = (self.h, self.c);
        let q = dot(h[axis], sub(y, c)) / dot(h[axis], h[m]);
        let (x, z) = if m < a {
            (c, sub(y, scale(h[m], q)))
        } else {
            (add(c, scale(h[m], q)), y)
        };
        let mut part = Partial::new();
        part.q[m] = q;
        let mut k = 0;
        self.two_parallel((a, b), z, &self.elbow(a, b, x), opts, part, |s| {
            out[k] = s;
            k += 1;
        });
        k
    }

    /// P R R, axes 2 and 3 meeting at `o`: `‖y − q1 h1 − o‖ = ‖c − o‖` (a line–sphere
    /// intersection, up to two q1), then `R(h2, −q2)(y − q1 h1 − o) = R(h3, q3)(c − o)` (SP2).
    fn prismatic_sphere(&self, y: Vec3, opts: Options, out: &mut [Partial; 4]) -> usize {
        let (h, p) = (self.h, self.p);
        let o = closest_point(p[1], h[1], p[2], h[2]);
        let (yo, co) = (sub(y, o), sub(self.c, o));
        let (yy, cc) = (dot(yo, yo), dot(co, co));
        let line = quadratic(1.0, -2.0 * dot(h[0], yo), yy - cc, yy + cc, self.length);
        let mut count = 0;
        for &q1 in &line.t[..line.count] {
            let pair = sp2(h[1], sub(yo, scale(h[0], q1)), h[2], co);
            for &(a, b) in &pair.theta[..pair.count] {
                let mut s = Partial::new();
                s.exact = line.exact && pair.exact;
                s.q[0] = q1;
                for (joint, angle, free) in [(1, -a, pair.free.0), (2, b, pair.free.1)] {
                    s.q[joint] = if free {
                        s = s.with_free(Free::Joint(joint as u8));
                        self.rep(joint, opts)
                    } else {
                        angle
                    };
                }
                out[count] = s;
                count += 1;
            }
        }
        count
    }

    /// R P R, axes 1 and 3 parallel: `y = e1 (q2 h2 + e3 c)`; the height along axis 1 gives
    /// q2, `‖e3 c + q2 h2 − p1‖ = ‖y − p1‖` q3 (SP3), `R1 (e3 c + q2 h2 − p1) = y − p1` q1 (SP1).
    fn prismatic_between(&self, y: Vec3, opts: Options, out: &mut [Partial; 4]) -> usize {
        let (h, p, c) = (self.h, self.p, self.c);
        let q2 = dot(h[0], sub(y, c)) / dot(h[0], h[1]);
        let lift = scale(h[1], q2);
        let (c3, y1) = (sub(c, p[2]), sub(y, p[0]));
        let s3 = sp3(h[2], c3, sub(sub(p[0], lift), p[2]), norm(y1));
        for (j, slot) in out.iter_mut().enumerate().take(s3.count) {
            let mut s = Partial::new();
            s.q[1] = q2;
            let q3 = self.pick(&s3, j, 2, opts, &mut s);
            s.q[2] = q3;
            let x = sub(add(add(rotate(h[2], q3, c3), p[2]), lift), p[0]);
            s.q[0] = self.pick_one(sp1(h[0], x, y1), 0, opts, &mut s);
            *slot = s;
        }
        s3.count
    }

    /// Two prismatic joints `i < j` and the revolute joint `r`, `k = h_r`: `R(k, q_r) v = u`
    /// with `u = y − p_r − Σ_{m<r} q_m h_m` and `v = c − p_r + Σ_{m>r} q_m h_m`. The rotation
    /// keeps the height along `k`, `k · (u − v) = 0`, linear in `(q_i, q_j)`: a line
    /// `q* + t τ`; and the length, `(u − v) · (u + v) = 0`, quadratic in `t` along it. Then
    /// SP1 for `q_r`. Where the quadratic vanishes identically (P R P with the prismatic
    /// directions made parallel by q2) the two prismatic joints move together: the line's
    /// point `q*` represents the motion.
    fn two_prismatic(&self, y: Vec3, r: usize, opts: Options, out: &mut [Partial; 4]) -> usize {
        let (h, p, c) = (self.h, self.p, self.c);
        let k = h[r];
        let (i, j) = prismatic_pair(r);
        // u − v = (y − c) − Σ q_m h_m; u + v = (y + c − 2 p_r) + Σ ± q_m h_m.
        let sign = |m: usize| if m < r { -1.0 } else { 1.0 };
        let (ai, aj) = (dot(k, h[i]), dot(k, h[j]));
        let nu = ai.hypot(aj);
        let (ni, nj) = (ai / nu, aj / nu);
        let rise = dot(k, sub(y, c)) / nu;
        let (si, sj) = (ni * rise, nj * rise);
        let (ti, tj) = (-nj, ni);
        let w0 = sub(sub(sub(y, c), scale(h[i], si)), scale(h[j], sj));
        let w1 = scale(add(scale(h[i], ti), scale(h[j], tj)), -1.0);
        let mid = sub(add(y, c), scale(p[r], 2.0));
        let s0 = add(
            mid,
            add(scale(h[i], sign(i) * si), scale(h[j], sign(j) * sj)),
        );
        let s1 = add(scale(h[i], sign(i) * ti), scale(h[j], sign(j) * tj));
        let roots = quadratic(
            dot(w1, s1),
            dot(w0, s1) + dot(w1, s0),
            dot(w0, s0),
            norm(w0) * norm(s0),
            self.length,
        );
        for (slot, &t) in out.iter_mut().zip(&roots.t[..roots.count]) {
            let mut s = Partial::new();
            s.exact = roots.exact;
            if roots.free {
                s = s.with_free(Free::Coupled((1 << i) | (1 << j)));
            }
            (s.q[i], s.q[j]) = (si + t * ti, sj + t * tj);
            let moved = |m: usize| scale(h[m], s.q[m]);
            let (mut u, mut v) = (sub(y, p[r]), sub(c, p[r]));
            for m in [i, j] {
                if m < r {
                    u = sub(u, moved(m));
                } else {
                    v = add(v, moved(m));
                }
            }
            s.q[r] = self.pick_one(sp1(k, v, u), r, opts, &mut s);
            *slot = s;
        }
        roots.count
    }
}

/// The two joints of 0, 1, 2 other than `r`, in order.
fn prismatic_pair(r: usize) -> (usize, usize) {
    match r {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratic_roots_and_degenerate_cases() {
        // (t − 1)(t − 3): both roots, the small one without cancellation.
        let r = quadratic(2.0, -8.0, 6.0, 6.0, 1.0);
        assert!(r.count == 2 && r.exact && !r.free);
        let mut t = r.t;
        t.sort_by(f64::total_cmp);
        assert!((t[0] - 1.0).abs() < 1e-15 && (t[1] - 3.0).abs() < 1e-15);
        // t² + 1: least squares at the vertex, flagged.
        let r = quadratic(1.0, 0.0, 1.0, 1.0, 1.0);
        assert!(r.count == 1 && !r.exact && r.t[0] == 0.0);
        // Linear, and everything vanishing: free.
        let r = quadratic(0.0, 2.0, -1.0, 1.0, 1.0);
        assert!(r.count == 1 && r.exact && r.t[0] == 0.5);
        let r = quadratic(0.0, 0.0, 1e-14, 1.0, 1.0);
        assert!(r.free && r.exact);
        let r = quadratic(0.0, 0.0, 1.0, 1.0, 1.0);
        assert!(!r.free && !r.exact);
        // A double root perturbed by rounding: one root, exact; a real pair 2e-6 apart stays.
        let r = quadratic(1.0, 0.0, -1e-18, 1.0, 1.0);
        assert!(r.count == 1 && r.exact && r.t[0] == 0.0);
        let r = quadratic(1.0, 0.0, -1e-12, 1.0, 1.0);
        assert!(r.count == 2 && (r.t[0].abs() - 1e-6).abs() < 1e-15);
    }
}
