use super::*;

impl Analytic {
    pub(super) fn spherical(&self, g: &Transform, pos: Position, acc: &mut Acc<'_, '_>) {
        let opts = acc.opts;
        let (h, p, c) = (self.h, self.p, self.c);
        let y = apply(g, c);
        let mut first = [Partial::new(); 4];
        let mut count = 0;
        match pos {
            Position::Intersecting12 | Position::Intersecting12Prismatic => {
                let o = self.o12;
                let dist = norm(sub(y, o));
                // The wrist centre after joint 3, relative to o: at the distance of the target.
                let mut third = [(Partial::new(), [0.0; 3]); 2];
                let k = if pos == Position::Intersecting12 {
                    let s3 = sp3(h[2], sub(c, p[2]), sub(o, p[2]), dist);
                    for (j, slot) in third.iter_mut().enumerate().take(s3.count) {
                        // Tracked: SP3 here (`pick`), SP2 below, the wrist's SP4 and SP1s.
                        let mut part = Partial {
                            conditioned: true,
                            ..Partial::new()
                        };
                        let q3 = self.pick(&s3, j, 2, opts, &mut part);
                        part.q[2] = q3;
                        let x = sub(add(rotate(h[2], q3, sub(c, p[2])), p[2]), o);
                        *slot = (part, x);
                    }
                    s3.count
                } else {
                    // ‖c + t h3 − o‖ = dist: t² + 2 b t + (‖c − o‖² − dist²) = 0.
                    let co = sub(c, o);
                    let b = dot(h[2], co);
                    let disc = b * b - (dot(co, co) - dist * dist);
                    let (roots, exact) = if disc >= 0.0 {
                        let r = disc.sqrt();
                        ([-b + r, -b - r], true)
                    } else {
                        ([-b, -b], -disc <= 1e-10 * self.length * self.length)
                    };
                    let k = if disc > 0.0 { 2 } else { 1 };
                    for (slot, &tq) in third.iter_mut().zip(&roots).take(k) {
                        let mut part = Partial::new();
                        part.exact = exact;
                        part.q[2] = tq;
                        *slot = (part, add(co, scale(h[2], tq)));
                    }
                    k
                };
                for &(part, x) in &third[..k] {
                    // R(h1, −q1)(y − o) = R(h2, q2) x.
                    let s2 = sp2(h[0], sub(y, o), h[1], x);
                    for &(a, b) in &s2.theta[..s2.count] {
                        let mut s = part;
                        s.exact &= s2.exact;
                        s.conditioned &= s2.conditioned;
                        s.q[0] = if s2.free.0 {
                            s = s.with_free(Free::Joint(0));
                            self.rep(0, opts)
                        } else {
                            -a
                        };
                        s.q[1] = if s2.free.1 {
                            s = s.with_free(Free::Joint(1));
                            self.rep(1, opts)
                        } else {
                            b
                        };
                        first[count] = s;
                        count += 1;
                    }
                }
            }
            Position::Parallel23 => {
                // h2 · (e1⁻¹ y) = h2 · c: SP4 for q1.
                let s1 = sp4(sub(y, p[0]), h[0], h[1], dot(h[1], sub(c, p[0])));
                let place = |q1: f64| (c, add(mat_t_vec(&rot(h[0], q1), sub(y, p[0])), p[0]));
                count = self.then_two_parallel(&s1, 0, (1, 2), place, opts, &mut first);
            }
            Position::General => count = self.general_position(y, opts, &mut first),
            Position::Prismatic(kind) => return self.positioned(g, kind, acc),
            Position::Parallel12 => {
                // h1 · y = h1 · (e3 c): SP4 for q3.
                let s3 = sp4(h[0], h[2], sub(c, p[2]), dot(h[0], sub(y, p[2])));
                let place = |q3: f64| (add(rotate(h[2], q3, sub(c, p[2])), p[2]), y);
                count = self.then_two_parallel(&s3, 2, (0, 1), place, opts, &mut first);
            }
        }
        for part in &first[..count] {
            if acc.done() {
                return;
            }
            let mut r = mat_mul(&rot(h[0], part.q[0]), &rot(h[1], part.q[1]));
            if self.revolute[2] {
                r = mat_mul(&r, &rot(h[2], part.q[2]));
            }
            self.wrist(&mat_t_mul(&r, &g.r), 3, *part, acc);
        }
    }

    /// The first three joints of a spherical-wrist arm without special axes: `e1 e2 e3 c = y`
    /// as `p1 − p2 + R(−h1, q1)(y − p1) = R2 (p3 − p2 + R3 (c − p3))`, SP5. With the wrist centre
    /// on axis 1 (a shoulder singularity) q1 is free: its representative, then q3 from
    /// `‖p3 − p2 + R3 (c − p3)‖ = ‖e1⁻¹ y − p2‖` (SP3) and q2 from SP1.
    pub(super) fn general_position(
        &self,
        y: Vec3,
        opts: Options,
        first: &mut [Partial; 4],
    ) -> usize {
        let (h, p, c) = (self.h, self.p, self.c);
        let minus_h1 = scale(h[0], -1.0);
        let (p12, y1) = (sub(p[0], p[1]), sub(y, p[0]));
        let (p23, c3) = (sub(p[2], p[1]), sub(c, p[2]));
        let mut count = 0;
        match sp5(p12, minus_h1, y1, [0.0; 3], h[1], p23, h[2], c3) {
            Ok(s) => {
                for i in 0..s.count {
                    let mut part = Partial::new();
                    part.exact = s.exact[i];
                    // Tracked: SP5 here, the wrist's SP4 and SP1s.
                    part.conditioned = s.conditioned[i];
                    let [q1, q2, q3] = s.theta[i];
                    part.q[0] = q1;
                    part.q[2] = q3;
                    part.q[1] = if s.free[i] {
                        part = part.with_free(Free::Joint(1));
                        self.rep(1, opts)
                    } else {
                        q2
                    };
                    first[count] = part;
                    count += 1;
                }
            }
            Err(_) if distance_to_line(y, p[0], h[0]) <= INTERSECT_TOL * self.length => {
                let part = Partial::new().with_free(Free::Joint(0));
                let q1 = self.rep(0, opts);
                let v = add(p12, rotate(minus_h1, q1, y1));
                let s3 = sp3(h[2], c3, scale(p23, -1.0), norm(v));
                for j in 0..s3.count {
                    let mut s = part;
                    let q3 = self.pick(&s3, j, 2, opts, &mut s);
                    let s2 = sp1(h[1], add(p23, rotate(h[2], q3, c3)), v);
                    s.take(s2);
                    s.q[0] = q1;
                    s.q[1] = s2.theta;
                    s.q[2] = q3;
                    first[count] = s;
                    count += 1;
                }
            }
            // Degenerate otherwise only on special arms (axes 1, 2, 3 all parallel are not in
            // this family): nothing to return.
            Err(_) => {}
        }
        count
    }

    /// `R(h4, q4) R(h5, q5) R(h6, q6) = rd`: SP4 for q5, SP1 for q4, then SP1 for q6 from
    /// what remains (well conditioned even near the aligned wrist).
    /// Joint `joint` from `angles`, then the parallel pair `(a, b)` from `e_a e_b x = z` with
    /// `(x, z) = place(q_joint)`: the wrist centre placed by three joints, into `out`.
    pub(super) fn then_two_parallel(
        &self,
        angles: &Angles,
        joint: usize,
        (a, b): (usize, usize),
        place: impl Fn(f64) -> (Vec3, Vec3),
        opts: Options,
        out: &mut [Partial; 4],
    ) -> usize {
        let mut count = 0;
        for j in 0..angles.count {
            // Tracked: the SP4 (`pick`), the pair's SP3 and SP1, the wrist's SP4 and SP1s.
            let mut part = Partial {
                conditioned: true,
                ..Partial::new()
            };
            let qj = self.pick(angles, j, joint, opts, &mut part);
            part.q[joint] = qj;
            let (x, z) = place(qj);
            self.two_parallel((a, b), z, &self.elbow(a, b, x), opts, part, |s| {
                out[count] = s;
                count += 1;
            });
        }
        count
    }

    /// The joints are `first`, `first + 1`, `first + 2` (the last three of a 6R arm, or a
    /// wrist on its own).
    pub(super) fn wrist(&self, rd: &Mat3, first: usize, part: Partial, acc: &mut Acc<'_, '_>) {
        let opts = acc.opts;
        let [i4, i5, i6] = [first, first + 1, first + 2];
        let (h4, h5, h6) = (self.h[i4], self.h[i5], self.h[i6]);
        let rd6 = mat_vec(rd, h6);
        let s5 = sp4_toward(h4, h5, h6, rd6);
        for j in 0..s5.count {
            let mut s = part;
            let q5 = self.pick(&s5, j, i5, opts, &mut s);
            let r5 = rot(h5, q5);
            let w = mat_vec(&r5, h6);
            let s4 = sp1(h4, w, rd6);
            s.take(s4);
            let q4 = if s4.free {
                let (a, b) = (i4 as u8, i6 as u8);
                s = s.with_free(if dot(w, h4) > 0.0 {
                    Free::Sum(a, b)
                } else {
                    Free::Difference(a, b)
                });
                self.rep(i4, opts)
            } else {
                s4.theta
            };
            let r45 = mat_mul(&rot(h4, q4), &r5);
            let v = self.normal[i6];
            let s6 = sp1(h6, v, mat_t_vec(&r45, mat_vec(rd, v)));
            s.take(s6);
            s.q[i4] = q4;
            s.q[i5] = q5;
            s.q[i6] = s6.theta;
            acc.push(s);
        }
    }
}
