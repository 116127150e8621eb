//! Bindings of the free-joint solver (`robokin::ik::redundant`): a joint of the arm locked at a
//! value, the others solved analytically; python/robokin/ik_free.py shows the results as
//! `IKSolutions` and `IKBatch`.

use pyo3::prelude::*;
use pyo3::types::PyTuple;
use pyo3::IntoPyObjectExt;

use robokin::errors::FreeJointError;
use robokin::ik::analytic::{Options, MAX_SOLUTIONS};
use robokin::ik::redundant::{FreeSolution, FreeSolutions, Redundant};

use crate::ik_analytic::free_motions;
use crate::pose::pose_at;
use crate::{array_of, core_error, guarded, input_error, no_panic, output, packed, poses, PyChain};

/// One pose's solutions as `(q (k, n), exact (k,), free, family, off_task)`, `free` per
/// solution a tuple of `FreeMotion`s as `IKSolutions.free` (the free-joint and the
/// arm-angle solves).
pub(crate) fn one<'py>(
    py: Python<'py>,
    sols: &[FreeSolution],
    off_task: bool,
    n: usize,
    family: &'static str,
) -> PyResult<Bound<'py, PyTuple>> {
    let (q, out) = output(py, &[sols.len()], &[n])?;
    for (row, sol) in out.chunks_mut(n).zip(sols) {
        row.copy_from_slice(&sol.q[..n]);
    }
    let free = free_motions(py, sols.iter().map(|s| &s.free))?;
    let exact = array_of(py, &[sols.len()], sols.iter().map(|s| s.exact))?;
    (q, exact, free, family, off_task).into_pyobject(py)
}

impl PyChain {
    /// The free-joint solver by joint `joint` (0-based), built once per joint.
    pub(crate) fn redundant(&self, py: Python<'_>, joint: usize) -> PyResult<&Redundant> {
        let Some(slot) = self.free_ik.get(joint) else {
            let e = FreeJointError::Index {
                joint,
                joints: self.chain.n(),
            };
            return Err(core_error(py, &e));
        };
        crate::errors::cached(py, slot, || Redundant::new(&self.chain, joint))
    }

    /// The free-joint solver `Robot.ik` sweeps on a 7-joint arm without a closed form of its
    /// own ([`Redundant::for_arm`]), chosen once; `None` when no joint gives one.
    pub(crate) fn sweep_solver(&self) -> Option<&Redundant> {
        let joint = self.sweep_joint.get_or_init(|| {
            let solver = no_panic(|| Redundant::for_arm(&self.chain))
                .ok()
                .flatten()?;
            let joint = solver.joint();
            // The slot is this joint's solver from now on (unless one was built already).
            let _ = self.free_ik[joint].set(Ok(solver));
            Some(joint)
        });
        self.free_ik[(*joint)?].get()?.as_ref().ok()
    }
}

#[pymethods]
impl PyChain {
    /// The free joint (0-based) `Robot.ik` sweeps on this arm, or None (not a 7-joint arm, or
    /// no joint's locked chain has a closed form; see `Redundant::for_arm`).
    fn ik_free_joint(&self) -> Option<usize> {
        self.sweep_solver().map(Redundant::joint)
    }

    /// Every analytic solution of the poses `T` with joint `joint` (0-based) locked at
    /// `values` (one value, or one per pose in row-major order). One pose (4, 4):
    /// `(q (k, n), exact (k,), free, family, off_task)`. A batch (..., 4, 4), solved in
    /// parallel with the GIL released: `(q (..., K, n), count (...), exact (..., K),
    /// off_task (...), family)`, padded with zeros (`exact` False) beyond `count`.
    #[pyo3(signature = (poses_, joint, values, limits=true))]
    fn ik_all_free<'py>(
        &self,
        py: Python<'py>,
        poses_: &Bound<'py, PyAny>,
        joint: usize,
        values: Vec<f64>,
        limits: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.uncoupled(
            py,
            "no inverse kinematics in closed form",
            "the analytic families are of independent joints; robot.ik solves it numerically",
        )?;
        let solver = self.redundant(py, joint)?;
        let c = poses(poses_)?;
        if values.len() != 1 && values.len() != c.count {
            return Err(input_error(
                py,
                format!(
                    "the free joint's value must be one number or one per pose ({} poses), \
                     got {}",
                    c.count,
                    values.len()
                ),
            ));
        }
        if let Some(&value) = values.iter().find(|v| !v.is_finite()) {
            return Err(core_error(py, &FreeJointError::Value { value }));
        }
        let (n, k, opts) = (solver.n(), MAX_SOLUTIONS, Options { limits });
        let family = solver.family().name();
        let value = |i: usize| values[if values.len() == 1 { 0 } else { i }];
        if c.leading.is_empty() {
            let mut sols = FreeSolutions::default();
            guarded(py, 1, || {
                solver.solve(&pose_at(&c.data, 0), value(0), opts, &mut sols)
            })?
            .map_err(|e| core_error(py, &e))?;
            return one(py, sols.as_slice(), sols.off_task, n, family).map(Bound::into_any);
        }
        // Per pose: count (−1: the locked chain had no family at that value), off_task, then
        // K slots of q (n values) and exact.
        let stride = 2 + k * (n + 1);
        let buf = packed(
            py,
            &c,
            stride,
            FreeSolutions::default,
            |sols, i, data, o| {
                if solver
                    .solve(&pose_at(data, i), value(i), opts, sols)
                    .is_err()
                {
                    o[0] = -1.0;
                    return;
                }
                o[0] = sols.count as f64;
                o[1] = f64::from(u8::from(sols.off_task));
                for (slot, sol) in o[2..].chunks_mut(n + 1).zip(sols.as_slice()) {
                    slot[..n].copy_from_slice(&sol.q[..n]);
                    slot[n] = f64::from(u8::from(sol.exact));
                }
            },
        )?;
        let records = || buf.chunks_exact(stride);
        if let Some(i) = records().position(|r| r[0] < 0.0) {
            // The error again, for its message.
            let mut sols = FreeSolutions::default();
            let err = solver.solve(&pose_at(&c.data, i), value(i), opts, &mut sols);
            return Err(err.err().map_or_else(
                || input_error(py, format!("pose {i}: the free-joint solve failed")),
                |e| core_error(py, &e),
            ));
        }
        let slots = || records().flat_map(|r| r[2..].chunks_exact(n + 1));
        let with = |tail: &[usize]| [&c.leading[..], tail].concat();
        let q = slots().flat_map(|s| s[..n].iter().copied());
        let count = records().map(|r| r[0] as isize);
        let exact = slots().map(|s| s[n] != 0.0);
        let off_task = records().map(|r| r[1] != 0.0);
        (
            array_of(py, &with(&[k, n]), q)?,
            array_of::<isize>(py, &c.leading, count)?,
            array_of::<bool>(py, &with(&[k]), exact)?,
            array_of::<bool>(py, &c.leading, off_task)?,
            family,
        )
            .into_py_any(py)
            .map(|t| t.into_bound(py))
    }
}
