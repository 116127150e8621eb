use super::*;

/// The elbow of [`Analytic::two_parallel`]: its SP3, and the point it places turned about
/// its axis (constants of the arm where that point is fixed).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Elbow {
    sp3: Sp3,
    arm: Turned,
}

impl Analytic {
    pub(super) fn cartesian(&self, t: &Transform, acc: &mut Acc<'_, '_>) {
        let n = self.n;
        let b = sub(t.p, self.m.p);
        // Least squares A q = b, A = [h_1 … h_n]: the normal equations (Gram matrix, padded to
        // 3 × 3 with the identity) by Cramer's rule.
        let gram: Mat3 = std::array::from_fn(|i| {
            std::array::from_fn(|j| match (i < n, j < n) {
                (true, true) => dot(self.h[i], self.h[j]),
                _ => f64::from(u8::from(i == j)),
            })
        });
        let rhs: Vec3 = std::array::from_fn(|i| if i < n { dot(self.h[i], b) } else { 0.0 });
        let det = |m: &Mat3| dot(m[0], cross(m[1], m[2]));
        let full = det(&gram);
        let mut part = Partial::new();
        for (i, qi) in part.q.iter_mut().enumerate().take(n) {
            // Column i replaced by the right-hand side (the Gram matrix is symmetric: rows).
            let mut m = gram;
            m[i] = rhs;
            *qi = det(&m) / full;
        }
        acc.push(part);
    }

    /// The SP3 of [`Analytic::two_parallel`] for `(a, b, x)`: `‖R(h_b, q_b)(x − p_b) − (p_a −
    /// p_b)‖` is the distance from axis `a` to be closed; and `x − p_b` turned about axis `b`.
    pub(super) fn elbow(&self, a: usize, b: usize, x: Vec3) -> Elbow {
        let (pa, pb, hb) = (self.p[a], self.p[b], self.h[b]);
        Elbow {
            sp3: Sp3::new(hb, sub(x, pb), sub(pa, pb)),
            arm: Turned::new(hb, sub(x, pb)),
        }
    }

    /// `e_a e_b x = z` for parallel revolute axes `a`, `b`: SP3 for `q_b` (`elbow`, set up by
    /// [`Analytic::elbow`] for the same `a`, `b`, `x`), SP1 for `q_a`; each solution (`part`
    /// with `q_a`, `q_b` and their flags) handed to `emit`.
    #[inline(always)]
    pub(super) fn two_parallel(
        &self,
        (a, b): (usize, usize),
        z: Vec3,
        elbow: &Elbow,
        opts: Options,
        part: Partial,
        mut emit: impl FnMut(Partial),
    ) {
        let (pa, pb, ha) = (self.p[a], self.p[b], self.h[a]);
        let (sb, sc) = elbow.sp3.solve_sin_cos(norm(sub(z, pa)));
        for j in 0..sb.count {
            let mut s = part;
            let qb = self.pick(&sb, j, b, opts, &mut s);
            let w = add(elbow.arm.at(sin_cos_of(&sb, &sc, j, qb)), pb);
            let sa = sp1(ha, sub(w, pa), sub(z, pa));
            let one = Angles {
                theta: [sa.theta; 2],
                count: 1,
                exact: sa.exact,
                free: sa.free,
                conditioned: sa.conditioned,
            };
            let qa = self.pick(&one, 0, a, opts, &mut s);
            s.q[a] = qa;
            s.q[b] = qb;
            emit(s);
        }
    }

    pub(super) fn planar(&self, t: &Transform, g: &Transform, acc: &mut Acc<'_, '_>) {
        let opts = acc.opts;
        let [r0, r1, r2] = self.rev;
        let h = self.h[r0];
        let o = self.m.p;
        let mut part = Partial::new();
        let mut y = t.p;
        if let Some(ip) = self.prismatic {
            let qp = dot(h, sub(y, o)) / dot(h, self.h[ip]);
            part.q[ip] = qp;
            y = sub(y, scale(self.h[ip], qp));
        }
        let sign = |i: usize| dot(self.h[i], h).signum();
        // The point to place with the first two joints, in the plane of that point at q = 0.
        let (x, mut z, theta) = if self.nrev == 3 {
            let v = self.normal[r0];
            let th = sp1(h, v, mat_vec(&g.r, v)).theta;
            let z = sub(y, rotate(h, th, sub(o, self.p[r2])));
            (self.p[r2], z, th)
        } else {
            (o, y, 0.0)
        };
        z = sub(z, scale(h, dot(h, sub(z, x))));
        let elbow = self.elbow(r0, r1, x);
        self.two_parallel((r0, r1), z, &elbow, opts, part, |mut s| {
            if self.nrev == 3 {
                let rest = theta - sign(r0) * s.q[r0] - sign(r1) * s.q[r1];
                s.q[r2] = sign(r2) * rest;
            }
            acc.push(s);
        });
    }

    /// R R P R: the heading `q1 ± q2` from the boom direction (SP1), the boom length from a
    /// line–circle intersection in the plane, q1 (SP1), the roll (SP1).
    pub(super) fn rrpr(&self, g: &Transform, acc: &mut Acc<'_, '_>) {
        let (h, p, c) = (self.h, self.p, self.c);
        let s2 = dot(h[1], h[0]).signum();
        let k = h[0];
        let heading = sp1(k, h[2], mat_vec(&g.r, h[2])).theta;
        let r12 = rot(k, heading);
        // y − p1 − R12 (c − p2) − R12 h3 q3 = R1 (p2 − p1), in the plane normal to k.
        let flat = |v: Vec3| sub(v, scale(k, dot(k, v)));
        let u = flat(sub(sub(apply(g, c), p[0]), mat_vec(&r12, sub(c, p[1]))));
        let dir = mat_vec(&r12, h[2]);
        let arm = sub(p[1], p[0]);
        let r = norm(flat(arm));
        let b = dot(dir, u);
        let disc = b * b - dot(u, u) + r * r;
        let roots = if disc > 0.0 {
            [b + disc.sqrt(), b - disc.sqrt()]
        } else {
            [b, b]
        };
        for &q3 in &roots[..if disc > 0.0 { 2 } else { 1 }] {
            let mut s = Partial::new();
            let s1 = sp1(k, arm, sub(u, scale(dir, q3)));
            s.q[0] = if s1.free {
                s = s.with_free(Free::Joint(0));
                self.rep(0, acc.opts)
            } else {
                s1.theta
            };
            s.q[1] = s2 * (heading - s.q[0]);
            s.q[2] = q3;
            let v = self.normal[3];
            s.q[3] = sp1(h[3], v, mat_t_vec(&r12, mat_vec(&g.r, v))).theta;
            acc.push(s);
        }
    }
}
