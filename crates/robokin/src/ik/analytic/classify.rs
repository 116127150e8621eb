use super::*;

impl Analytic {
    /// Reads the chain's geometry and finds its family; a [`ModelError`] for an arm without
    /// a closed form here.
    pub fn new(chain: &Chain) -> Result<Analytic, ModelError> {
        let n = chain.n();
        if n == 0 || n > MAX_JOINTS {
            return Err(ModelError::NoClosedForm {
                joints: n,
                joint_types: chain.joint_types(),
                reason: ClosedFormError::JointCount { max: MAX_JOINTS },
            });
        }
        let mut s = Analytic {
            chain: chain.clone(),
            family: Family::Cartesian,
            n,
            revolute: [false; MAX_JOINTS],
            h: [[0.0; 3]; MAX_JOINTS],
            p: [[0.0; 3]; MAX_JOINTS],
            normal: [[0.0; 3]; MAX_JOINTS],
            limits: [None; MAX_JOINTS],
            bounds: [(f64::NEG_INFINITY, f64::INFINITY); MAX_JOINTS],
            turn_inside: false,
            duplicate_tol: [DUPLICATE_TOL; MAX_JOINTS],
            m: Transform::IDENTITY,
            m_inv: Transform::IDENTITY,
            c: [0.0; 3],
            o12: [0.0; 3],
            rev: [0; 3],
            nrev: 0,
            prismatic: None,
            basis: [[0.0; 3]; 3],
            length: 0.0,
            sp4_q5: Sp4::default(),
            elbow_q3: Elbow::default(),
            parallel: ParallelAxes::default(),
            general: None,
        };
        s.read_geometry()?;
        Ok(s)
    }

    /// The solver of this chain with joint `i`'s placement replaced (see
    /// [`Chain::set_placement`]), in place: the geometry read and the family found again,
    /// without allocating (but for a general 6R arm's solver). The chain's joint count and
    /// kinds stay, so only the family can change.
    pub(crate) fn set_placement(
        &mut self,
        i: usize,
        placement: Transform,
    ) -> Result<(), ModelError> {
        self.chain.set_placement(i, placement);
        self.read_geometry()
    }

    /// Reads the chain's geometry (axes, points, `M`, limits) and finds its family with the
    /// family's constants; every field but `chain` and `n` is written afresh.
    fn read_geometry(&mut self) -> Result<(), ModelError> {
        let n = self.n;
        let chain = &self.chain;
        let mut t = *chain.base();
        for i in 0..n {
            t = chain.joint_to_base(i, &t, 0.0);
            self.h[i] = t.z_axis();
            self.p[i] = t.p;
            self.normal[i] = unit_normal(self.h[i]);
            self.revolute[i] = chain.joints()[i].kind == JointKind::Revolute;
            self.limits[i] = chain.joints()[i].limits;
        }
        self.m = t.compose(chain.tip_to_tool());
        self.m_inv = self.m.inverse();
        self.length = self.p[..n]
            .iter()
            .chain(std::iter::once(&self.m.p))
            .map(|&x| norm(x))
            .fold(0.0, f64::max);
        if self.length == 0.0 {
            self.length = 1.0;
        }
        for i in 0..n {
            self.bounds[i] = (f64::NEG_INFINITY, f64::INFINITY);
            self.duplicate_tol[i] = DUPLICATE_TOL;
            if let Some((lo, hi)) = self.limits[i] {
                let slack = 1e-12 * (1.0 + lo.abs().max(hi.abs()));
                self.bounds[i] = (lo - slack, hi + slack);
            }
            if !self.revolute[i] {
                self.duplicate_tol[i] = DUPLICATE_TOL * self.length;
            }
        }
        self.turn_inside = (0..n).all(|i| {
            let (lo, hi) = self.bounds[i];
            self.revolute[i] && lo <= -PI && hi >= PI
        });
        (self.c, self.o12, self.rev, self.nrev) = ([0.0; 3], [0.0; 3], [0; 3], 0);
        (self.prismatic, self.basis, self.general) = (None, [[0.0; 3]; 3], None);
        (self.sp4_q5, self.elbow_q3) = (Sp4::default(), Elbow::default());
        self.parallel = ParallelAxes::default();
        self.family = match self.classify() {
            Ok(family) => family,
            Err(why) => match self.classify_reversed() {
                Some(family) => family,
                None => self
                    .general_6r(why)
                    .map_err(|reason| ModelError::NoClosedForm {
                        joints: n,
                        joint_types: self.chain.joint_types(),
                        reason,
                    })?,
            },
        };
        if let Family::ThreeParallel(..) = self.family {
            let (h, p) = (self.h, self.p);
            self.sp4_q5 = Sp4::new(h[1], h[4], h[5]);
            self.elbow_q3 = self.elbow(1, 2, p[3]);
        }
        if let Family::Waist { .. } = self.family {
            self.elbow_q3 = self.elbow(1, 2, self.p[3]);
        }
        if let Family::ThreeParallel(..) | Family::Waist { .. } = self.family {
            self.parallel = ParallelAxes::new(self);
        }
        Ok(())
    }

    pub(super) fn classify(&mut self) -> Result<Family, ClosedFormError> {
        let n = self.n;
        let tol = INTERSECT_TOL * self.length;
        let nrev = self.revolute[..n].iter().filter(|&&r| r).count();
        if nrev == 0 {
            if n > 3 {
                return Err(ClosedFormError::TooManyPrismatic);
            }
            // Gram–Schmidt: the directions must be independent.
            for i in 0..n {
                let mut v = self.h[i];
                for b in &self.basis[..i] {
                    v = sub(v, scale(*b, dot(*b, v)));
                }
                let len = norm(v);
                if len <= PARALLEL_TOL {
                    return Err(ClosedFormError::DependentPrismatic);
                }
                self.basis[i] = scale(v, 1.0 / len);
            }
            return Ok(Family::Cartesian);
        }
        if n == 3 && nrev == 3 && !parallel(self.h[0], self.h[1]) && !parallel(self.h[1], self.h[2])
        {
            if let Some(c) = intersection(self.p[0], self.h[0], self.p[1], self.h[1], tol) {
                if distance_to_line(c, self.p[2], self.h[2]) <= tol {
                    self.c = c;
                    return Ok(Family::Wrist);
                }
            }
        }
        let (h, p) = (self.h, self.p);
        if self.chain.joint_types() == "RRPR"
            && parallel(h[0], h[1])
            && dot(h[0], h[2]).abs() <= PARALLEL_TOL
            && parallel(h[2], h[3])
        {
            self.c = p[3];
            return Ok(Family::Rrpr);
        }
        if let Some(family) = self.classify_waist() {
            return Ok(family);
        }
        if n <= 4 {
            let first = (0..n).find(|&i| self.revolute[i]).unwrap_or(0);
            let h = self.h[first];
            let all_parallel = (0..n).all(|i| parallel(self.h[i], h));
            if all_parallel && (2..=3).contains(&nrev) && n - nrev <= 1 {
                let mut k = 0;
                for i in 0..n {
                    if self.revolute[i] {
                        self.rev[k] = i;
                        k += 1;
                    } else {
                        self.prismatic = Some(i);
                    }
                }
                self.nrev = nrev;
                return Ok(Family::Planar {
                    prismatic: self.prismatic.is_some(),
                });
            }
            return Err(ClosedFormError::NotPlanar);
        }
        if n != 6 {
            return Err(ClosedFormError::FiveJoints);
        }
        let wrist_revolute = self.revolute[3] && self.revolute[4] && self.revolute[5];
        let axes_distinct = !parallel(h[3], h[4]) && !parallel(h[4], h[5]);
        if wrist_revolute && axes_distinct {
            if let Some(c) = intersection(p[3], h[3], p[4], h[4], tol) {
                if distance_to_line(c, p[5], h[5]) <= tol {
                    self.c = c;
                    return self
                        .spherical_position(tol)
                        .map(|pos| Family::SphericalWrist(pos, Order::Forward));
                }
            }
        }
        if self.revolute[..6].iter().all(|&r| r)
            && parallel(h[1], h[2])
            && parallel(h[1], h[3])
            && !parallel(h[0], h[1])
            && !parallel(h[1], h[4])
            && !parallel(h[4], h[5])
        {
            let (c, tail) = match intersection(p[4], h[4], p[5], h[5], tol) {
                Some(c) => (c, Tail::Intersecting56),
                None => (closest_point(p[5], h[5], p[4], h[4]), Tail::General),
            };
            self.c = c;
            return Ok(Family::ThreeParallel(tail, Order::Forward));
        }
        Err(ClosedFormError::NoSixJointFamily)
    }

    pub(super) fn spherical_position(&mut self, tol: f64) -> Result<Position, ClosedFormError> {
        let (h, p) = (self.h, self.p);
        if !self.revolute[0] || !self.revolute[1] {
            return self.positioning(tol).map(Position::Prismatic);
        }
        if let Some(o) = intersection(p[0], h[0], p[1], h[1], tol) {
            self.o12 = o;
            return Ok(if self.revolute[2] {
                Position::Intersecting12
            } else {
                Position::Intersecting12Prismatic
            });
        }
        if self.revolute[2] && parallel(h[1], h[2]) && !parallel(h[0], h[1]) {
            return Ok(Position::Parallel23);
        }
        if self.revolute[2] && parallel(h[0], h[1]) && !parallel(h[1], h[2]) {
            return Ok(Position::Parallel12);
        }
        if self.revolute[2] && !parallel(h[0], h[1]) && !parallel(h[1], h[2]) {
            return Ok(Position::General);
        }
        if !self.revolute[2] {
            return self.positioning(tol).map(Position::Prismatic);
        }
        Err(ClosedFormError::WristPosition)
    }
}
