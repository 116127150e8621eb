//! The dynamics of many configurations, four at a time in SIMD lanes, by the lane driver
//! ([`crate::lane_batch`]): each configuration gets exactly what the one-configuration kernel
//! gives it. The per-configuration inputs are [`Rows`]: a slice of packed rows, or strided or
//! broadcast rows read in place.

use super::{Dynamics, Workspace};
use crate::batch::Rows;
use crate::lane_batch::{run_batch, Inputs, LaneKernel};
use crate::lanes::Real;
use crate::spatial::Vec3;

/// A dynamics kernel of the chain of `dy`, for the lane driver.
struct On<'a, K> {
    dy: &'a Dynamics<'a>,
    kernel: K,
}

impl<K: Kernel> LaneKernel for On<'_, K> {
    type Ws<R: Real> = Workspace<R>;

    fn workspace<R: Real>(&self) -> Workspace<R> {
        Workspace::new(self.dy.n())
    }

    #[inline(always)]
    fn run<R: Real>(&self, ws: &mut Workspace<R>, x: &[R], out: &mut [R]) -> u32 {
        self.kernel.run(self.dy, ws, x, out)
    }
}

impl Dynamics<'_> {
    /// Runs `kernel` on every configuration of `out` by the lane driver
    /// ([`crate::lane_batch::run_batch`]).
    fn run_batch<K: Kernel>(
        &self,
        kernel: K,
        ins: &Inputs<'_>,
        out: &mut [f64],
        stride: usize,
    ) -> Option<usize> {
        run_batch(On { dy: self, kernel }, ins, out, stride)
    }

    /// [`Dynamics::inverse_dynamics`] of every configuration: `q`, `qd`, `qdd` hold `n` values
    /// each, `wrench` (if given) 6, `out` `n`.
    pub fn inverse_dynamics_batch<'a>(
        &self,
        q: impl Into<Rows<'a>>,
        qd: impl Into<Rows<'a>>,
        qdd: impl Into<Rows<'a>>,
        gravity: Vec3,
        wrench: Option<&[f64]>,
        out: &mut [f64],
    ) {
        let n = self.n();
        let kernel = Rnea {
            gravity,
            wrench: wrench.is_some(),
        };
        let mut ins = vec![(q.into(), n), (qd.into(), n), (qdd.into(), n)];
        ins.extend(wrench.map(|w| (w.into(), 6)));
        self.run_batch(kernel, &ins, out, n);
    }

    /// [`Dynamics::mass_matrix`] of every configuration (`n` values each in `q`, `n²` out).
    pub fn mass_matrix_batch<'a>(&self, q: impl Into<Rows<'a>>, out: &mut [f64]) {
        let n = self.n();
        self.run_batch(Crba, &[(q.into(), n)], out, n * n);
    }

    /// [`Dynamics::coriolis_matrix`] of every configuration (`n` values each in `q` and `qd`,
    /// `n²` out).
    pub fn coriolis_matrix_batch<'a>(
        &self,
        q: impl Into<Rows<'a>>,
        qd: impl Into<Rows<'a>>,
        out: &mut [f64],
    ) {
        let n = self.n();
        self.run_batch(Coriolis, &[(q.into(), n), (qd.into(), n)], out, n * n);
    }

    /// [`Dynamics::gravity_torque`] of every configuration (`n` values each in `q` and out).
    ///
    /// # Examples
    ///
    /// ```
    /// # use robokin::{chain_from_dh, Convention, DhRow, JointKind, Transform};
    /// # let row = |a: f64| DhRow {
    /// #     kind: Some(JointKind::Revolute),
    /// #     theta: 0.0,
    /// #     d: 0.0,
    /// #     a,
    /// #     alpha: 0.0,
    /// #     limits: None,
    /// #     name: String::new(),
    /// # };
    /// # let (rows, id) = ([row(1.0), row(1.0)], Transform::IDENTITY);
    /// # let chain = chain_from_dh(&rows, Convention::Standard, id, id).unwrap();
    /// # use robokin::dynamics::{Dynamics, Workspace};
    /// # use robokin::model::{Drive, LinkInertia};
    /// # let point = LinkInertia {
    /// #     mass: Some(1.0),
    /// #     com: Some([0.0; 3]),
    /// #     inertia: None,
    /// #     drive: Drive::default(),
    /// # };
    /// # let chain = chain.with_inertias(vec![point.clone(), point]).unwrap();
    /// # let dynamics = Dynamics::new(&chain).unwrap();
    /// # let mut ws: Workspace = Workspace::new(2);
    /// // Three configurations of two joints, in parallel and in SIMD lanes.
    /// let q = [0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0, std::f64::consts::FRAC_PI_2];
    /// let mut g = [0.0; 6];
    /// dynamics.gravity_torque_batch(&q, [0.0, -9.81, 0.0], &mut g);
    /// let want = [29.43, 9.81, 0.0, 0.0, 19.62, 0.0];
    /// assert!(g.iter().zip(want).all(|(x, y)| (x - y).abs() < 1e-12), "{g:?}");
    /// ```
    pub fn gravity_torque_batch<'a>(&self, q: impl Into<Rows<'a>>, gravity: Vec3, out: &mut [f64]) {
        let n = self.n();
        self.run_batch(Gravity(gravity), &[(q.into(), n)], out, n);
    }

    /// [`Dynamics::kinetic_energy`] of every configuration (`n` values each in `q` and `qd`,
    /// one out).
    pub fn kinetic_energy_batch<'a>(
        &self,
        q: impl Into<Rows<'a>>,
        qd: impl Into<Rows<'a>>,
        out: &mut [f64],
    ) {
        let n = self.n();
        self.run_batch(KineticEnergy, &[(q.into(), n), (qd.into(), n)], out, 1);
    }

    /// [`Dynamics::potential_energy`] of every configuration (`n` values each in `q`, one
    /// out).
    pub fn potential_energy_batch<'a>(
        &self,
        q: impl Into<Rows<'a>>,
        gravity: Vec3,
        out: &mut [f64],
    ) {
        self.run_batch(PotentialEnergy(gravity), &[(q.into(), self.n())], out, 1);
    }

    /// [`Dynamics::forward_dynamics`] of every configuration (`n` values each in `q`, `qd`,
    /// `tau` and out). Fails with the first configuration whose mass matrix is singular (the
    /// values of each such configuration are NaN, the others computed).
    pub fn forward_dynamics_batch<'a>(
        &self,
        q: impl Into<Rows<'a>>,
        qd: impl Into<Rows<'a>>,
        tau: impl Into<Rows<'a>>,
        gravity: Vec3,
        out: &mut [f64],
    ) -> Result<(), usize> {
        let n = self.n();
        let ins = [(q.into(), n), (qd.into(), n), (tau.into(), n)];
        match self.run_batch(Aba(gravity), &ins, out, n) {
            None => Ok(()),
            Some(k) => Err(k),
        }
    }
}

/// A kernel on `R`'s lanes: `x` holds each input of the configurations (q, then q̇, ...) one
/// after the other, `out` the results. Returns the lanes that failed (bit `l` for lane `l`).
/// One type a kernel, so that each batch's copies hold only its own kernel.
trait Kernel: Copy + Sync {
    fn run<R: Real>(self, dy: &Dynamics, ws: &mut Workspace<R>, x: &[R], out: &mut [R]) -> u32;
}

#[derive(Clone, Copy)]
struct Rnea {
    gravity: Vec3,
    wrench: bool,
}

impl Kernel for Rnea {
    #[inline(always)]
    fn run<R: Real>(self, dy: &Dynamics, ws: &mut Workspace<R>, x: &[R], out: &mut [R]) -> u32 {
        let n = dy.n();
        let (q, x) = x.split_at(n);
        let (qd, x) = x.split_at(n);
        let (qdd, x) = x.split_at(n);
        let wrench = if self.wrench { x.first_chunk() } else { None };
        dy.inverse_dynamics(ws, q, qd, qdd, self.gravity, wrench, out);
        0
    }
}

#[derive(Clone, Copy)]
struct Crba;

impl Kernel for Crba {
    #[inline(always)]
    fn run<R: Real>(self, dy: &Dynamics, ws: &mut Workspace<R>, x: &[R], out: &mut [R]) -> u32 {
        dy.mass_matrix(ws, &x[..dy.n()], out);
        0
    }
}

#[derive(Clone, Copy)]
struct Coriolis;

impl Kernel for Coriolis {
    #[inline(always)]
    fn run<R: Real>(self, dy: &Dynamics, ws: &mut Workspace<R>, x: &[R], out: &mut [R]) -> u32 {
        let n = dy.n();
        dy.coriolis_matrix(ws, &x[..n], &x[n..2 * n], out);
        0
    }
}

#[derive(Clone, Copy)]
struct Gravity(Vec3);

impl Kernel for Gravity {
    #[inline(always)]
    fn run<R: Real>(self, dy: &Dynamics, ws: &mut Workspace<R>, x: &[R], out: &mut [R]) -> u32 {
        dy.gravity_torque(ws, &x[..dy.n()], self.0, out);
        0
    }
}

#[derive(Clone, Copy)]
struct KineticEnergy;

impl Kernel for KineticEnergy {
    #[inline(always)]
    fn run<R: Real>(self, dy: &Dynamics, ws: &mut Workspace<R>, x: &[R], out: &mut [R]) -> u32 {
        let n = dy.n();
        out[0] = dy.kinetic_energy(ws, &x[..n], &x[n..2 * n]);
        0
    }
}

#[derive(Clone, Copy)]
struct PotentialEnergy(Vec3);

impl Kernel for PotentialEnergy {
    #[inline(always)]
    fn run<R: Real>(self, dy: &Dynamics, _: &mut Workspace<R>, x: &[R], out: &mut [R]) -> u32 {
        out[0] = dy.potential_energy(&x[..dy.n()], self.0);
        0
    }
}

#[derive(Clone, Copy)]
struct Aba(Vec3);

impl Kernel for Aba {
    #[inline(always)]
    fn run<R: Real>(self, dy: &Dynamics, ws: &mut Workspace<R>, x: &[R], out: &mut [R]) -> u32 {
        let (q, x) = x.split_at(dy.n());
        let (qd, tau) = x.split_at(dy.n());
        dy.forward_dynamics_lanes(ws, q, qd, tau, self.0, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lane_batch::three_joint_chain;
    use crate::model::quarter_turn_chain;
    use crate::model::{Drive, LinkInertia};
    use crate::Transform;

    /// The baseline copy of a group, which a processor with AVX2 never runs in a batch, gives
    /// the bits of the AVX2 copy and of one configuration at a time.
    #[test]
    fn both_copies_of_a_group_equal_single_configurations() {
        let link = |m: f64| LinkInertia {
            mass: Some(m),
            com: Some([0.1, -0.05, 0.2]),
            inertia: Some([[0.02, 0.001, 0.0], [0.001, 0.03, 0.0], [0.0, 0.0, 0.025]]),
            drive: Drive {
                coulomb: 0.5,
                coulomb_minus: -0.3,
                viscous: 0.2,
                ..Drive::default()
            },
        };
        let id = Transform::IDENTITY;
        let masses = [2.0, 1.0, 0.5, 0.8, 0.3];
        for chain in [three_joint_chain(id, id), quarter_turn_chain(id, id)] {
            let n = chain.n();
            let chain = chain
                .with_inertias(masses[..n].iter().map(|&m| link(m)).collect())
                .unwrap();
            let dy = Dynamics::new(&chain).unwrap();
            let q: Vec<f64> = (0..4 * n).map(|i| (i as f64 * 0.77).sin() * 2.0).collect();
            let qd: Vec<f64> = (0..4 * n).map(|i| [0.0, 1.5, -0.8][i % 3]).collect();
            let ins = [(q[..].into(), n), (qd[..].into(), n), (q[..].into(), n)];
            let g = [1.0, 0.0, -9.81];
            let wrench = false;
            check(&dy, &ins, Rnea { gravity: g, wrench }, n);
            let w: Vec<f64> = (0..24).map(|i| (i as f64 * 0.31).cos()).collect();
            let with_wrench = [ins[0], ins[1], ins[2], (w[..].into(), 6)];
            let wrench = true;
            check(&dy, &with_wrench, Rnea { gravity: g, wrench }, n);
            check(&dy, &ins, Crba, n * n);
            check(&dy, &ins, Coriolis, n * n);
            check(&dy, &ins, Gravity(g), n);
            check(&dy, &ins, Aba(g), n);
            check(&dy, &ins, KineticEnergy, 1);
            check(&dy, &ins, PotentialEnergy(g), 1);
        }
    }

    fn check<K: Kernel>(dy: &Dynamics, ins: &Inputs<'_>, kernel: K, stride: usize) {
        crate::lane_batch::check_copies(On { dy, kernel }, ins, stride);
    }
}
