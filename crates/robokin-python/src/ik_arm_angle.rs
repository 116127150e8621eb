//! Bindings of the arm angle ψ of SRS arms (`robokin::ik::redundant::ArmAngle`);
//! python/robokin/ik_arm_angle.py shows the results as `IKSolutions`, `IKBatch` and
//! `SelfMotion`.

use numpy::PyArrayMethods;
use pyo3::prelude::*;
use pyo3::IntoPyObjectExt;

use robokin::errors::ArmAngleError;
use robokin::ik::analytic::Options;
use robokin::ik::redundant::{ArmAngle, ArmAngleSolutions, MAX_ARM_ANGLE_SOLUTIONS, SRS_JOINTS};

use crate::errors::cached;
use crate::ik_free::one;
use crate::pose::pose_at;
use crate::{
    array_of, batch, core_error, core_error_in, guarded, index_str, input_error, packed, poses,
    Arr, PyChain,
};

/// The family label of the solutions at an arm angle.
const FAMILY: &str = "SRS arm angle";

impl PyChain {
    /// The arm-angle solver, built once (a ModelError naming what the arm lacks).
    fn srs(&self, py: Python<'_>) -> PyResult<&ArmAngle> {
        self.uncoupled(
            py,
            "no arm angle",
            "the arm angle is defined on a chain of independent joints",
        )?;
        cached(py, &self.arm_angle, || ArmAngle::new(&self.chain))
    }
}

#[pymethods]
impl PyChain {
    /// The arm angle ψ of the configurations `q` (..., 7), shape (...), in (−π, π]. Where ψ
    /// is undefined (elbow straight, reference plane degenerate): an InputError naming the
    /// first such configuration, or NaN with `strict=False`.
    #[pyo3(signature = (q, strict=true))]
    fn arm_angle<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        strict: bool,
    ) -> PyResult<Arr<'py>> {
        let srs = self.srs(py)?;
        let c = self.q(q)?;
        let n = SRS_JOINTS;
        let out = batch(
            py,
            &c,
            &[],
            || (),
            |_, k, q, o| {
                o[0] = srs.arm_angle(&q[k * n..(k + 1) * n]).unwrap_or(f64::NAN);
            },
        )?;
        if strict {
            let nan = out.readonly().as_slice()?.iter().position(|x| x.is_nan());
            if let Some(k) = nan {
                if let Err(e) = srs.arm_angle(&c.data[k * n..(k + 1) * n]) {
                    let at = format!("q{}: ", index_str(&c.leading, k));
                    return Err(core_error_in(
                        py,
                        &e,
                        if c.leading.is_empty() { "" } else { &at },
                    ));
                }
            }
        }
        Ok(out)
    }

    /// Every solution of the poses `T` at the arm angles `psis` (one, or one per pose in
    /// row-major order). One pose (4, 4): `(q (k, 7), exact (k,), free, family, off_task)`.
    /// A batch (..., 4, 4), solved in parallel with the GIL released: `(q (..., 8, 7),
    /// count (...), exact (..., 8), off_task (...), family)`, padded with zeros beyond
    /// `count`.
    #[pyo3(signature = (poses_, psis, limits=true))]
    fn ik_all_arm_angle<'py>(
        &self,
        py: Python<'py>,
        poses_: &Bound<'py, PyAny>,
        psis: Vec<f64>,
        limits: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let srs = self.srs(py)?;
        let c = poses(poses_)?;
        if psis.len() != 1 && psis.len() != c.count {
            let msg = format!(
                "arm_angle must be one number or one per pose ({} poses), got {}",
                c.count,
                psis.len()
            );
            return Err(input_error(py, msg));
        }
        if let Some(&psi) = psis.iter().find(|v| !v.is_finite()) {
            return Err(core_error(py, &ArmAngleError::Value { psi }));
        }
        let (n, k, opts) = (SRS_JOINTS, MAX_ARM_ANGLE_SOLUTIONS, Options { limits });
        let psi = |i: usize| psis[if psis.len() == 1 { 0 } else { i }];
        let solve = |sols: &mut ArmAngleSolutions, data: &[f64], i: usize| {
            srs.solve(&pose_at(data, i), psi(i), opts, sols)
        };
        if c.leading.is_empty() {
            let mut sols = ArmAngleSolutions::default();
            guarded(py, 1, || solve(&mut sols, &c.data, 0))?.map_err(|e| core_error(py, &e))?;
            return one(py, sols.as_slice(), false, n, FAMILY).map(Bound::into_any);
        }
        // Per pose: count (−1: ψ undefined at that pose), then K slots of q (n values).
        let stride = 1 + k * n;
        let buf = packed(
            py,
            &c,
            stride,
            ArmAngleSolutions::default,
            |sols, i, data, o| {
                if solve(sols, data, i).is_err() {
                    o[0] = -1.0;
                    return;
                }
                o[0] = sols.count as f64;
                for (slot, sol) in o[1..].chunks_mut(n).zip(sols.as_slice()) {
                    slot.copy_from_slice(&sol.q[..n]);
                }
            },
        )?;
        let records = || buf.chunks_exact(stride);
        if let Some(i) = records().position(|r| r[0] < 0.0) {
            // The error again, for its message.
            let mut sols = ArmAngleSolutions::default();
            if let Err(e) = solve(&mut sols, &c.data, i) {
                let at = format!("pose {}: ", index_str(&c.leading, i));
                return Err(core_error_in(py, &e, &at));
            }
        }
        let with = |tail: &[usize]| [&c.leading[..], tail].concat();
        let count = || records().map(|r| r[0].max(0.0) as usize);
        let q = records().flat_map(|r| r[1..].iter().copied());
        let exact = count().flat_map(|m| (0..k).map(move |j| j < m));
        (
            array_of(py, &with(&[k, n]), q)?,
            array_of::<isize>(py, &c.leading, count().map(|m| m as isize))?,
            array_of::<bool>(py, &with(&[k]), exact)?,
            array_of::<bool>(py, &c.leading, records().map(|_| false))?,
            FAMILY,
        )
            .into_py_any(py)
            .map(|t| t.into_bound(py))
    }
}
