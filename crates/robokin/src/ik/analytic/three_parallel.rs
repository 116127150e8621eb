use super::*;

/// Three parallel axes without intersecting axes 5, 6: a q5 that leaves axis 6 within this
/// angle of the parallel axes is taken as the singular configuration (SP6's double root there
/// is only good to about the square root of the rounding).
pub(super) const COUPLED_SNAP: f64 = 1e-7;

/// The constants of the arm in a three-parallel (or waist) solve, set up with the geometry
/// ([`ParallelAxes::new`]) instead of per pose.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct ParallelAxes {
    /// `R(h1, q1) h2`; its parts dotted with `y − p1` are the terms of q1's SP4.
    r1_h2: Turned,
    /// The right-hand side of q1's SP4, `h2 · (c − p1)`.
    d1: f64,
    /// `h2` and the normal `v` of `h2` turned about axis 5 (by `−q5`: `R5ᵀ h2`, `R5ᵀ v`).
    r5_h2: Turned,
    r5_v: Turned,
    /// `h2 × v`.
    h2_v: Vec3,
    /// Axes 5 and 6 intersecting (`x5 = c`): `c − p4` turned about axis 2.
    c4: Turned,
}

impl ParallelAxes {
    /// The constants of the arm `s` (its axes, points and `c` read, its family found).
    pub(super) fn new(s: &Analytic) -> ParallelAxes {
        let (h, p) = (s.h, s.p);
        ParallelAxes {
            r1_h2: Turned::new(h[0], h[1]),
            d1: dot(h[1], sub(s.c, p[0])),
            r5_h2: Turned::new(h[4], h[1]),
            r5_v: Turned::new(h[4], s.normal[1]),
            h2_v: cross(h[1], s.normal[1]),
            c4: Turned::new(h[1], sub(s.c, p[3])),
        }
    }
}

impl Analytic {
    /// q1 of a three-parallel or waist arm from the point `y = G c`, with the sine and cosine
    /// of its roots: `h2 · (e1⁻¹ y) = h2 · c` (the rotations about axes parallel to h2 keep
    /// that component), SP4 `(y − p1)ᵀ R(h1, q1) h2 = h2 · (c − p1)`.
    #[inline(always)]
    pub(super) fn q1_sp4(&self, y: Vec3) -> (Angles, [(f64, f64); 2]) {
        let k = &self.parallel;
        let y1 = sub(y, self.p[0]);
        Sp4::from_terms(k.r1_h2.terms(y1), norm(y1)).solve_sin_cos(k.d1)
    }

    /// [`Analytic::three_parallel`] in the best copy for this processor: with AVX2 the same
    /// code in the VEX encoding (three operands: no register copies) and the same arithmetic
    /// (no fused multiply–add), so the same bits.
    #[inline(always)]
    pub(super) fn three_parallel_dispatch(&self, g: &Transform, tail: Tail, acc: &mut Acc<'_, '_>) {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2, just checked.
            return unsafe { self.three_parallel_avx2(g, tail, acc) };
        }
        self.three_parallel(g, tail, acc)
    }

    /// [`Analytic::three_parallel`] compiled for AVX2 (the solve, the parallel pair and
    /// [`Acc::keep`] inlined into it).
    ///
    /// # Safety
    /// Only on a processor with AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn three_parallel_avx2(&self, g: &Transform, tail: Tail, acc: &mut Acc<'_, '_>) {
        self.three_parallel(g, tail, acc)
    }

    #[inline(always)]
    pub(super) fn three_parallel(&self, g: &Transform, tail: Tail, acc: &mut Acc<'_, '_>) {
        let opts = acc.opts;
        let (h, p, c) = (self.h, self.p, self.c);
        let y = apply(g, c);
        match tail {
            Tail::Intersecting56 => {
                let (s1, sc1) = self.q1_sp4(y);
                for j in 0..s1.count {
                    if acc.done() {
                        return;
                    }
                    // Every subproblem below passes through `pick` or `take`: conditioning is
                    // tracked.
                    let mut part = Partial {
                        conditioned: true,
                        ..Partial::new()
                    };
                    let q1 = self.pick(&s1, j, 0, opts, &mut part);
                    part.q[0] = q1;
                    let shoulder = self.shoulder(g, y, sin_cos_of(&s1, &sc1, j, q1));
                    // h2ᵀ R1ᵀ R_G h6 = h2ᵀ R5 h6: SP4 for q5.
                    let r1g6 = mat_vec(&shoulder.r1g, h[5]);
                    let (s5, sc5) = self.sp4_q5.solve_toward_sin_cos(h[1], h[4], h[5], r1g6);
                    for j5 in 0..s5.count {
                        if acc.done() {
                            return;
                        }
                        let mut s = part;
                        let q5 = self.pick(&s5, j5, 4, opts, &mut s);
                        s.q[4] = q5;
                        // c is on axis 5: e5 keeps it.
                        let sc = sin_cos_of(&s5, &sc5, j5, q5);
                        let x5 = (c, &self.parallel.c4);
                        self.three_parallel_rest(&shoulder, x5, sc, s, acc);
                    }
                }
            }
            Tail::General => {
                // h2ᵀ(e1⁻¹ y) = h2ᵀ(e5 c) (as above, c now on axis 6 only) and
                // h2ᵀ R1ᵀ R_G h6 = h2ᵀ R5 h6: SP6 for q1, q5. Degenerate only when both
                // y − p1 and R_G h6 lie along h1 (q1 free): no solution is returned then.
                let minus_h2 = scale(h[1], -1.0);
                let Ok(pairs) = sp6(
                    [sub(y, p[0]), minus_h2, mat_vec(&g.r, h[5]), minus_h2],
                    [h[0], h[4], h[0], h[4]],
                    [h[1], sub(c, p[4]), h[1], h[5]],
                    [dot(h[1], sub(p[4], p[0])), 0.0],
                ) else {
                    return;
                };
                for i in 0..pairs.count {
                    if acc.done() {
                        return;
                    }
                    let (q1, q5) = pairs.theta[i];
                    let mut s = Partial::new();
                    s.exact = pairs.exact[i];
                    // Tracked: SP6 here (unless q5 is snapped below), then the rest's SP1s
                    // and the parallel pair.
                    s.conditioned = pairs.conditioned[i];
                    s.q[0] = q1;
                    // At the self-motion (R5 h6 = ±h2) the roots of SP6 are double and keep only
                    // half their digits: q5 within COUPLED_SNAP of it is put on it, so that the
                    // motion is found and flagged (refinement then fixes q1).
                    let w = rotate(h[4], q5, h[5]);
                    s.q[4] = if norm(cross(w, h[1])) <= COUPLED_SNAP {
                        s.conditioned = false;
                        sp4(h[1], h[4], h[5], dot(w, h[1]).signum()).theta[0]
                    } else {
                        q5
                    };
                    let sc5 = sin_cos(s.q[4]);
                    let x5 = add(rotate_sin_cos(h[4], sc5, sub(c, p[4])), p[4]);
                    let shoulder = self.shoulder(g, y, sin_cos(q1));
                    let x5 = (x5, &Turned::new(h[1], sub(x5, p[3])));
                    self.three_parallel_rest(&shoulder, x5, sc5, s, acc);
                }
            }
        }
    }

    /// What the rest of a three-parallel solve needs of q1 (once per root of q1, of sine and
    /// cosine `sc1`): `R1ᵀ R_G`, `z1 = e1⁻¹ y` and `R_Gᵀ R1 h2`.
    #[inline(always)]
    pub(super) fn shoulder(&self, g: &Transform, y: Vec3, sc1: (f64, f64)) -> Shoulder {
        let (h, p) = (self.h, self.p);
        let r1 = rot_sin_cos(h[0], sc1);
        Shoulder {
            r1g: mat_t_mul(&r1, &g.r),
            z1: add(mat_t_vec(&r1, sub(y, p[0])), p[0]),
            r1h2_g: mat_t_vec(&g.r, self.parallel.r1_h2.at(sc1)),
        }
    }

    /// Three parallel axes, q1 and q5 (of sine and cosine `(sin5, cos5)`) in `s`: `x5 = e5 c`
    /// is where joints 2, 3, 4 must put the point `c` of axis 6 (`y = G c`), given with
    /// `x5 − p4` turned about axis 2. q6 from SP1, the summed angle of the parallel axes from
    /// SP1, q2, q3 from SP3, SP1.
    #[inline(always)]
    pub(super) fn three_parallel_rest(
        &self,
        shoulder: &Shoulder,
        (x5, x5_4): (Vec3, &Turned),
        (sin5, cos5): (f64, f64),
        mut s: Partial,
        acc: &mut Acc<'_, '_>,
    ) {
        let opts = acc.opts;
        let (h, p) = (self.h, self.p);
        let s3 = dot(h[2], h[1]).signum();
        let s4 = dot(h[3], h[1]).signum();
        let q5 = s.q[4];
        let Shoulder { r1g, z1, r1h2_g } = *shoulder;
        // R5ᵀ = R(h5, −q5).
        let r5t = (-sin5, cos5);
        // R6ᵀ R5ᵀ h2 = R_Gᵀ R1 h2: SP1 for −q6 (with its sine and cosine, for R6ᵀ below).
        let (s6, sc6) = sp1_sin_cos(h[5], self.parallel.r5_h2.at(r5t), r1h2_g);
        s.take(s6);
        if s6.free {
            // Axis 6 parallel to axes 2, 3, 4: a self-motion of q2, q3, q4, q6. The
            // representative fixes q4 inside the motion's reachable range (an arbitrary q6 or
            // q4 could put the point out of the reach of joints 2, 3): e2 e3 (e4 x5) = e1⁻¹ y,
            // then q6 from what the orientation leaves.
            s = s.with_free(Free::Coupled(0b10_1110));
            s.q[3] = self.coupled_q4(x5, z1);
            let x = add(rotate(h[3], s.q[3], sub(x5, p[3])), p[3]);
            let elbow = self.elbow(1, 2, x);
            self.two_parallel((1, 2), z1, &elbow, opts, s, |mut t| {
                let theta = t.q[1] + s3 * t.q[2] + s4 * t.q[3];
                // R6 = (R(h2, θ) R5)ᵀ R1ᵀ R_G, applied to a normal of h6.
                let v = self.normal[5];
                let w = rotate(h[4], -q5, rotate(h[1], -theta, mat_vec(&r1g, v)));
                let s6 = sp1(h[5], v, w);
                t.take(s6);
                t.q[5] = s6.theta;
                acc.push(t);
            });
            return;
        }
        let q6 = -s6.theta;
        // R(h2, θ) = R1ᵀ R_G R6ᵀ R5ᵀ =: M, θ = q2 ± q3 ± q4: applied to a normal v of h2.
        let v = self.normal[1];
        let w = mat_vec(&r1g, rotate_sin_cos(h[5], sc6, self.parallel.r5_v.at(r5t)));
        let (theta, sc) = if s6.conditioned {
            // The SP1 of q6 held to CONDITIONED_TOL (rounding): M h2 = h2 to about 1e-12, so
            // M is R(h2, θ) to that, w = M v is a unit vector normal to h2 to that, and the
            // SP1 of θ would be exact and conditioned (‖v‖ = ‖w‖ = 1): its angle is
            // atan2((h2 × v) · w, v · w), with nothing to check, and that pair is its sine
            // and cosine (‖(·, ·)‖ = 1 to about 1e-12). A tilt ε of w off the plane moves the
            // angle by O(ε²) and the pose by ε times the arm's length: 1e-12 L, far inside the
            // 1e-10 of a reproduced pose.
            let (y, x) = (dot(self.parallel.h2_v, w), dot(v, w));
            (atan2(y, x), (y, x))
        } else {
            let (st, sc) = sp1_sin_cos(h[1], v, w);
            s.take(st);
            (st.theta, sc)
        };
        // e2 e3 p4 = e1⁻¹ y − R(h2, θ)(x5 − p4).
        let z = sub(z1, x5_4.at(sc));
        s.q[5] = q6;
        self.two_parallel((1, 2), z, &self.elbow_q3, opts, s, |mut t| {
            t.q[3] = s4 * (theta - t.q[1] - s3 * t.q[2]);
            acc.push(t);
        });
    }

    /// Three parallel axes, wrist aligned: the planar 3R arm of joints 2, 3, 4 places `c` at
    /// `z` (after joint 1) for a range of q4. The q4 returned puts the distance from axis 3
    /// to `c` in the middle of the range that joint 2 can then close (the in-plane link
    /// lengths `l2` from axis 2 to 3, `l3` from 3 to 4, `l4` from 4 to `c`, `d` from axis 2
    /// to `z`: `|d − l2| ≤ r ≤ d + l2` and `|l3 − l4| ≤ r ≤ l3 + l4`).
    pub(super) fn coupled_q4(&self, c: Vec3, z: Vec3) -> f64 {
        let (h, p) = (self.h, self.p);
        let flat = |v: Vec3| norm(sub(v, scale(h[1], dot(h[1], v))));
        let d = flat(sub(z, p[1]));
        let l2 = flat(sub(p[2], p[1]));
        let (l3, l4) = (flat(sub(p[3], p[2])), flat(sub(c, p[3])));
        let lo = (d - l2).abs().max((l3 - l4).abs());
        let hi = (d + l2).min(l3 + l4);
        let r = 0.5 * (lo + hi);
        // The distance in 3D adds the offset along the axes, which no joint changes.
        let along = dot(h[1], sub(c, p[2]));
        let s4 = sp3(h[3], sub(c, p[3]), sub(p[2], p[3]), r.hypot(along));
        s4.theta[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{chain_from_dh, Convention, DhRow};

    /// splitmix64 uniforms in [−1, 1).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            2.0 * (((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64) - 1.0
        }
    }

    /// A random 6R arm with three parallel axes 2, 3, 4 (`reversed`: 3, 4, 5), each of the
    /// later two the same way or flipped (twist 0 or π), axes 5 and 6 (`reversed`: 1 and 2)
    /// meeting or 0.2 apart (`meet`), random offsets, lengths and other twists. Row `i`'s
    /// twist and length are those from axis `i + 1` to axis `i + 2`.
    fn arm(rng: &mut Rng, reversed: bool, meet: bool) -> Chain {
        let parallel = if reversed { [2, 3] } else { [1, 2] };
        let tail = if reversed { 0 } else { 4 };
        let rows: Vec<DhRow> = (0..6)
            .map(|i| {
                let alpha = if parallel.contains(&i) {
                    if rng.next() < 0.0 {
                        0.0
                    } else {
                        PI
                    }
                } else {
                    rng.next().signum() * (0.4 + 2.3 * rng.next().abs())
                };
                let a = match (i == tail, meet) {
                    (true, true) => 0.0,
                    (true, false) => 0.2,
                    _ => 0.5 * rng.next(),
                };
                DhRow {
                    kind: Some(JointKind::Revolute),
                    theta: PI * rng.next(),
                    d: 0.3 * rng.next(),
                    a,
                    alpha,
                    limits: None,
                    name: String::new(),
                }
            })
            .collect();
        let id = Transform::IDENTITY;
        chain_from_dh(&rows, Convention::Standard, id, id).expect("valid rows")
    }

    /// The solutions of `t` through the baseline or the AVX2 copy of the solve.
    fn solve_with(s: &Analytic, t: &Transform, avx2: bool) -> Solutions {
        let mut out = Solutions::default();
        let mut g = t.compose(&s.m_inv);
        if s.reversed() {
            g = g.inverse();
        }
        let Family::ThreeParallel(tail, _) = s.family else {
            panic!("not a three-parallel arm: {}", s.family.name())
        };
        let mut acc = Acc {
            s,
            opts: Options::default(),
            out: &mut out,
            target: t,
            best_off: 0.0,
            goal: Goal::All,
            deferred: &mut [],
            waiting: 0,
        };
        if avx2 {
            // SAFETY: only called where the processor has AVX2.
            unsafe { s.three_parallel_avx2(&g, tail, &mut acc) }
        } else {
            s.three_parallel(&g, tail, &mut acc)
        }
        out
    }

    #[test]
    /// The AVX2 copy of the three-parallel solve (the same code in another encoding, no fused
    /// multiply–add) gives every solution bit for bit as the baseline copy, on random arms of
    /// the family's four kinds.
    fn avx2_copy_gives_the_same_bits() {
        if !std::is_x86_feature_detected!("avx2") {
            return;
        }
        let mut rng = Rng(16);
        let mut compared = 0;
        for k in 0..120 {
            // Forward and reversed, axes 5, 6 (1, 2) meeting or not.
            let chain = arm(&mut rng, k % 2 == 1, k % 4 < 2);
            let s = Analytic::new(&chain).expect("a closed form");
            assert!(
                matches!(s.family, Family::ThreeParallel(..)),
                "{}",
                s.family.name()
            );
            for _ in 0..10 {
                let q: Vec<f64> = (0..6).map(|_| PI * rng.next()).collect();
                let t = fk(&chain, &q);
                let (a, b) = (solve_with(&s, &t, false), solve_with(&s, &t, true));
                assert_eq!(a.count, b.count);
                assert!(a.count > 0);
                for (x, y) in a.as_slice().iter().zip(b.as_slice()) {
                    let bits = |s: &Solution| s.q.map(f64::to_bits);
                    assert_eq!(bits(x), bits(y), "{:?} vs {:?}", x.q, y.q);
                    assert_eq!((x.exact, x.free), (y.exact, y.free));
                }
                compared += a.count;
            }
        }
        assert!(compared > 4000, "{compared} solutions compared");
    }
}
