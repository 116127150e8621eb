use super::*;

/// The waist's q1 is matched to the target's yaw ([`Analytic::waist_yaw`]) when the point it
/// places is within this times the arm's length of the waist axis (beyond, the position fixes
/// q1 to about `ε / 1e-3 ≈ 2e-13` rad or better).
const YAW_LEVER: f64 = 1e-3;

impl Analytic {
    /// A waist and three parallel axes (4R: AL5D and most desktop arms; 5R with a roll about an
    /// axis not parallel to them, the youBot-like arms): axis 1 not parallel to axes 2, 3, 4,
    /// which are parallel, and (5R) axis 5 not parallel to axis 4.
    pub(super) fn classify_waist(&mut self) -> Option<Family> {
        let (n, h) = (self.n, self.h);
        let fits = (n == 4 || n == 5)
            && self.revolute[..n].iter().all(|&r| r)
            && !parallel(h[0], h[1])
            && parallel(h[1], h[2])
            && parallel(h[1], h[3])
            && (n == 4 || !parallel(h[3], h[4]));
        if !fits {
            return None;
        }
        // The point placed by joints 1 to 4: the tool origin (4R), a point of the roll axis,
        // which joint 5 does not move (5R).
        self.c = if n == 4 { self.m.p } else { self.p[4] };
        Some(Family::Waist { roll: n == 5 })
    }

    /// A waist and three parallel axes, on the task the arm spans: the position of `c` (the
    /// tool origin, or the roll axis's point), the pitch about the parallel axes and (5R) the
    /// roll. The component of `e1⁻¹ y` along the parallel axes is fixed by the geometry: SP4
    /// for q1. Then the summed angle `θ = q2 ± q3 ± q4` from the orientation (SP1 on a normal
    /// of h2; 5R: SP1 for θ from the roll axis's direction, SP1 for q5), and q2, q3 of the
    /// planar arm from SP3, SP1, q4 from θ. Up to 4 solutions; the least-squares pitch (and
    /// roll) of a target orientation off the task. The 4R's pitch is that of its approach
    /// ([`Analytic::approach`]).
    pub(super) fn waist(&self, g: &Transform, acc: &mut Acc<'_, '_>) {
        let opts = acc.opts;
        let (h, p, c) = (self.h, self.p, self.c);
        let y = apply(g, c);
        let s3 = dot(h[2], h[1]).signum();
        let s4 = dot(h[3], h[1]).signum();
        let (s1, sc1) = self.q1_sp4(y);
        // The squared distance of y from the waist axis (no square root on the common path).
        let y1 = sub(y, p[0]);
        let along = dot(h[0], y1);
        let lever2 = dot(y1, y1) - along * along;
        let near_axis = lever2 <= (YAW_LEVER * self.length).powi(2);
        for j in 0..s1.count {
            let mut part = Partial::new();
            let mut q1 = self.pick(&s1, j, 0, opts, &mut part);
            let mut sc = sin_cos_of(&s1, &sc1, j, q1);
            if near_axis {
                q1 = self.waist_yaw(g, q1, lever2.max(0.0).sqrt(), s1.free, opts);
                sc = sin_cos(q1);
            }
            part.q[0] = q1;
            let Shoulder { r1g, z1, .. } = self.shoulder(g, y, sc);
            let theta = if self.n == 5 {
                // R(h2, θ) R(h5, q5) = R1ᵀ R_G: the roll axis fixes θ, a normal of it q5.
                let th = sp1(h[1], h[4], mat_vec(&r1g, h[4])).theta;
                let v = self.normal[4];
                let s5 = sp1(h[4], v, rotate(h[1], -th, mat_vec(&r1g, v)));
                part.q[4] = s5.theta;
                th
            } else {
                let v = self.approach();
                sp1(h[1], v, mat_vec(&r1g, v)).theta
            };
            // e2 e3 p4 = e1⁻¹ y − R(h2, θ)(c − p4).
            let z = sub(z1, rotate(h[1], theta, sub(c, p[3])));
            self.two_parallel((1, 2), z, &self.elbow_q3, opts, part, |mut t| {
                t.q[3] = s4 * (theta - t.q[1] - s3 * t.q[2]);
                acc.push(t);
            });
        }
    }

    /// q1 near the waist axis, where the position fixes it poorly (a change `Δ` moves the
    /// point `c` by `Δ · lever` only) or not at all (`free`, the point on the axis): the value
    /// that also matches the target's orientation off the task, the yaw, when it keeps the
    /// task within its tolerance; else `q1` (the position's root, or the free joint's
    /// representative). 4R: `R(h1, q1) h2 = R_G h2` (SP1: the pitch turns about h2); 5R:
    /// `(R(h1, q1) h2) · (R_G h5) = h2 · h5` (SP4: the pitch keeps the roll axis's component
    /// along h2), the root nearest `q1`. A free q1 keeps its flag (the task does not fix it).
    #[cold]
    #[inline(never)]
    fn waist_yaw(&self, g: &Transform, q1: f64, lever: f64, free: bool, opts: Options) -> f64 {
        let h = self.h;
        let yaw = if self.n == 5 {
            let s = sp4(mat_vec(&g.r, h[4]), h[0], h[1], dot(h[1], h[4]));
            let near = |t: f64| wrap(t - q1).abs();
            if s.count == 2 && near(s.theta[1]) < near(s.theta[0]) {
                s.theta[1]
            } else {
                s.theta[0]
            }
        } else {
            sp1(h[0], h[1], mat_vec(&g.r, h[1])).theta
        };
        let shift = wrap(yaw - q1);
        let keeps_task = shift.abs() * lever <= 0.1 * RESIDUAL_TOL * self.length;
        let (lo, hi) = self.bounds[0];
        let inside = !opts.limits
            || [0.0, TAU, -TAU]
                .iter()
                .any(|t| (lo..=hi).contains(&(wrap(yaw) + t)));
        if (free || keeps_task) && inside {
            q1 + shift
        } else {
            q1
        }
    }

    /// A 4R arm's approach: the unit direction from axis 4 to the tool point normal to the
    /// parallel axes (a normal of them when the tool point is on axis 4). Its pitch is the
    /// orientation the arm controls; the reach over the top (q1 + π) keeps the approach and
    /// turns the tool about it.
    fn approach(&self) -> Vec3 {
        let d = sub(self.c, self.p[3]);
        let flat = sub(d, scale(self.h[1], dot(self.h[1], d)));
        let len = norm(flat);
        if len > INTERSECT_TOL * self.length {
            scale(flat, 1.0 / len)
        } else {
            self.normal[1]
        }
    }

    /// The pose error of a waist arm's solution split into (task, off-task): the task is the
    /// position of `c` (`dp`, over the length scale), the elevation of the approach (the
    /// angle from axis 1; 5R: of the roll axis) and (5R) the rotation about the roll axis;
    /// off the task is the whole rotation error `w` (the yaw about the waist, which q1 spends
    /// on the position, and the 4R's roll about its approach). `t` is the target, `f` the
    /// pose of the solution.
    pub(super) fn waist_residual(
        &self,
        t: &Transform,
        f: &Transform,
        dp: Vec3,
        w: Vec3,
    ) -> (f64, f64) {
        let a0 = if self.n == 5 {
            self.h[4]
        } else {
            self.approach()
        };
        let local = self.m_inv.rotate(a0);
        let (at, af) = (t.rotate(local), f.rotate(local));
        let k = self.h[0];
        let elevation = |a: Vec3| atan2(norm(cross(k, a)), dot(k, a));
        let mut task = norm(dp).max((elevation(at) - elevation(af)).abs());
        if self.n == 5 {
            task = task.max(dot(af, w).abs());
        }
        (task, norm(w))
    }
}
