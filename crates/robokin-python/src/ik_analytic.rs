//! Bindings of the analytic inverse kinematics (`robokin::ik::analytic`): poses in, every
//! solution out, as an array, an [`IkSolutions`] (one pose, `robokin.IKSolutions`) or an
//! [`AnalyticBatch`] (a batch), which python/robokin/ik_analytic.py shows as `IKBatch`.

use numpy::{PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyString, PyTuple};
use pyo3::IntoPyObjectExt;

use robokin::ik::analytic::{Analytic, Free, Options, Solutions};
use robokin::Transform;

use crate::calls::target_poses;
use crate::outputs::new_array;
use crate::pose::pose_at;
use crate::single::one_result;
use crate::{
    array_of, as_f64_array, input_error, internal_error, no_panic, one_pose, packed, poses, PyChain,
};

/// A free motion of a singular solution as a `robokin.FreeMotion` `(kind, joints)`, kind
/// "joint" (joint `i` free), "sum" (only `q_i + q_j` fixed), "difference" (only `q_i − q_j`
/// fixed) or "coupled" (the joints of the mask move together); joints 0-based.
fn free_motion<'py>(py: Python<'py>, f: Free) -> PyResult<Bound<'py, PyAny>> {
    let (kind, joints): (&str, Vec<u8>) = match f {
        Free::Joint(i) => ("joint", vec![i]),
        Free::Sum(i, j) => ("sum", vec![i, j]),
        Free::Difference(i, j) => ("difference", vec![i, j]),
        Free::Coupled(mask) => ("coupled", (0..8).filter(|b| mask >> b & 1 == 1).collect()),
    };
    static FREE_MOTION: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    let class = FREE_MOTION.import(py, "robokin.ik_analytic", "FreeMotion")?;
    class.call1((kind, PyTuple::new(py, joints)?))
}

/// The free motions of each solution, as `IKSolutions.free` holds them: per solution a
/// tuple of [`free_motion`]s (empty for a regular solution).
pub(crate) fn free_motions<'a, 'py>(
    py: Python<'py>,
    sols: impl Iterator<Item = &'a [Option<Free>; 2]>,
) -> PyResult<Bound<'py, PyTuple>> {
    let free = sols
        .map(|f| {
            if f.iter().all(Option::is_none) {
                return Ok(PyTuple::empty(py));
            }
            let motions = f.iter().flatten().map(|&m| free_motion(py, m));
            PyTuple::new(py, motions.collect::<PyResult<Vec<_>>>()?)
        })
        .collect::<PyResult<Vec<_>>>()?;
    PyTuple::new(py, free)
}

/// The field names of an [`IkSolutions`], in the constructor's order.
const FIELDS: [&str; 6] = ["q", "exact", "free", "family", "task", "off_task"];

/// Every analytic solution of one pose (`robokin.IKSolutions`), built in Rust by the solve.
///
/// - `q` (k, n): the solutions, revolute angles in (−π, π] (shifted by ±2π into the joint
///   limits where needed).
/// - `exact` (k,): `False` marks a least-squares nearest configuration, returned only when
///   the pose is out of reach (then every solution is inexact).
/// - `free`: per solution, the `FreeMotion`s of a singular pose (the solution is one
///   representative, the free angle 0 or the nearest value within the limits; a waist arm's
///   free q1, the point on its waist axis, takes the target's yaw instead).
/// - `family`: the closed-form family detected from the chain's geometry.
/// - `task`: the directions the solutions reproduce (all six for 6-joint arms); `off_task`
///   is True when no solution reproduces the pose in the other directions (a planar arm
///   asked for a pose off its plane).
///
/// Read-only; `len()` is the number of solutions; its text and HTML are
/// `robokin.ik_analytic`'s.
#[pyclass(
    frozen,
    get_all,
    new = "from_fields",
    module = "robokin._core",
    name = "IKSolutions"
)]
pub(crate) struct IkSolutions {
    q: Py<PyAny>,
    exact: Py<PyAny>,
    free: Py<PyAny>,
    family: Py<PyAny>,
    task: Py<PyAny>,
    off_task: bool,
}

impl IkSolutions {
    /// The solutions of one pose from the solver's `s`.
    pub(crate) fn of(
        py: Python<'_>,
        s: &Solutions,
        n: usize,
        family: Bound<'_, PyString>,
        task: Py<PyTuple>,
    ) -> PyResult<IkSolutions> {
        let sols = s.as_slice();
        // A freed earlier result of the shape is reused (single::filled_one); this record
        // holds a reference, so it is never reused while the record or its `q` lives.
        let q = one_result(py, &[sols.len(), n], |out| {
            for (row, sol) in out.chunks_exact_mut(n.max(1)).zip(sols) {
                row.copy_from_slice(&sol.q[..n]);
            }
        })?;
        let exact = new_array::<bool>(py, &[sols.len()])?;
        // SAFETY: a new C-contiguous array nothing else refers to, written whole here.
        let flags = unsafe { exact.as_slice_mut() }.expect("a new array is contiguous");
        for (flag, sol) in flags.iter_mut().zip(sols) {
            *flag = sol.exact;
        }
        let free = free_motions(py, sols.iter().map(|s| &s.free))?;
        Ok(IkSolutions {
            q: q.unbind(),
            exact: exact.into_any().unbind(),
            free: free.into_py_any(py)?,
            family: family.into_any().unbind(),
            task: task.into_any(),
            off_task: s.off_task,
        })
    }

    /// The fields in the constructor's order.
    fn fields<'py>(&self, py: Python<'py>) -> PyResult<[Bound<'py, PyAny>; 6]> {
        Ok([
            self.q.bind(py).clone(),
            self.exact.bind(py).clone(),
            self.free.bind(py).clone(),
            self.family.bind(py).clone(),
            self.task.bind(py).clone(),
            self.off_task.into_bound_py_any(py)?,
        ])
    }
}

#[pymethods]
impl IkSolutions {
    /// The solutions of a record with the fields of an `IKSolutions` whose free motions are
    /// `(kind, joints)` pairs (`ik_free`'s batch), the motions as `FreeMotion`s; an
    /// `IKSolutions` is returned as it is.
    #[staticmethod]
    fn _of<'py>(record: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let py = record.py();
        if record.is_instance_of::<IkSolutions>() {
            return Ok(record.clone());
        }
        static FREE_MOTION: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
        let make = FREE_MOTION
            .import(py, "robokin.ik_analytic", "FreeMotion")?
            .getattr("_make")?;
        let free = record
            .getattr("free")?
            .try_iter()?
            .map(|sol| {
                let motions = sol?.try_iter()?.map(|m| make.call1((m?,)));
                PyTuple::new(py, motions.collect::<PyResult<Vec<_>>>()?)
            })
            .collect::<PyResult<Vec<_>>>()?;
        let get = |name: &str| record.getattr(name).map(Bound::unbind);
        let one = IkSolutions {
            q: get("q")?,
            exact: get("exact")?,
            free: PyTuple::new(py, free)?.into_any().unbind(),
            family: get("family")?,
            task: get("task")?,
            off_task: record.getattr("off_task")?.is_truthy()?,
        };
        Bound::new(py, one).map(Bound::into_any)
    }

    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        self.q.bind(py).len()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let parts = FIELDS
            .iter()
            .zip(self.fields(py)?)
            .map(|(name, value)| Ok(format!("{name}={}", value.repr()?)))
            .collect::<PyResult<Vec<_>>>()?;
        Ok(format!("IKSolutions({})", parts.join(", ")))
    }

    /// Equal when the fields are, compared as a tuple (as a dataclass compares).
    fn __eq__<'py>(&self, other: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let py = other.py();
        let Ok(other) = other.cast::<IkSolutions>() else {
            return Ok(py.NotImplemented().into_bound(py));
        };
        let mine = PyTuple::new(py, self.fields(py)?)?;
        let theirs = PyTuple::new(py, other.get().fields(py)?)?;
        mine.eq(theirs)?.into_bound_py_any(py)
    }

    fn __str__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        static TEXT: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
        TEXT.import(slf.py(), "robokin.ik_analytic", "solutions_text")?
            .call1((slf,))
    }

    fn _repr_html_<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        static HTML: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
        HTML.import(slf.py(), "robokin.html", "ik_solutions_html")?
            .call1((slf,))
    }

    /// Pickled by its fields.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let fields = PyTuple::new(py, slf.get().fields(py)?)?;
        PyTuple::new(py, [slf.get_type().into_any(), fields.into_any()])
    }
}

/// Every analytic solution of a batch of poses of leading shape `(...)`, padded to the
/// family's most solutions `K`: `q` (..., K, n) (zeros in the padding), `count` (...),
/// `valid` and `exact` (..., K) (both False in the padding), `off_task` (...), `family`,
/// `task`; `at(k)` re-solves pose `k` (row-major) for its free motions.
#[pyclass(frozen, module = "robokin._core", name = "AnalyticBatch")]
pub(crate) struct AnalyticBatch {
    #[pyo3(get)]
    q: Py<PyAny>,
    #[pyo3(get)]
    count: Py<PyAny>,
    #[pyo3(get)]
    valid: Py<PyAny>,
    #[pyo3(get)]
    exact: Py<PyAny>,
    #[pyo3(get)]
    off_task: Py<PyAny>,
    #[pyo3(get)]
    family: &'static str,
    #[pyo3(get)]
    task: Py<PyTuple>,
    chain: Py<PyChain>,
    /// The poses, 16 values each (row-major), and the `limits` they were solved with.
    poses: Vec<f64>,
    limits: bool,
}

#[pymethods]
impl AnalyticBatch {
    /// The solutions of pose `k` (the row-major index into the batch), with free motions.
    fn at(&self, py: Python<'_>, k: usize) -> PyResult<IkSolutions> {
        let Some(m) = self.poses.get(16 * k..16 * k + 16) else {
            return Err(input_error(
                py,
                format!(
                    "pose index {k} is out of range for a batch of {} poses",
                    self.poses.len() / 16
                ),
            ));
        };
        let chain = self.chain.get();
        let solver = chain.analytic(py)?;
        let m: &[f64; 16] = m.try_into().expect("16 per pose");
        let mut sols = Solutions::default();
        let opts = Options {
            limits: self.limits,
        };
        no_panic(|| solver.solve(&Transform::from_rows(m), opts, &mut sols))
            .map_err(|msg| internal_error(py, msg))?;
        let task = self.task.clone_ref(py);
        let family = chain.family_name(py, self.family);
        IkSolutions::of(py, &sols, chain.chain.n(), family, task)
    }
}

impl PyChain {
    /// The chain's analytic solver, built once.
    pub(crate) fn analytic(&self, py: Python<'_>) -> PyResult<&Analytic> {
        self.uncoupled(
            py,
            "no inverse kinematics in closed form",
            "the analytic families are of independent joints; robot.ik solves it numerically",
        )?;
        // Reading the geometry runs under the panic guard like every kernel.
        crate::errors::cached(py, &self.ik, || Analytic::new(&self.chain))
    }
}

#[pymethods]
impl PyChain {
    /// The analytic family of this chain, or a ModelError saying why there is none.
    fn ik_family(&self, py: Python<'_>) -> PyResult<&'static str> {
        self.analytic(py).map(|a| a.family().name())
    }
}

impl PyChain {
    /// `Robot.ik_all` without `free` and `arm_angle` on the general path (`ik_call.rs` reads
    /// a float64 or list pose first): every analytic solution of the poses `T`
    /// (`orthonormalize` as in `target_poses`). One pose (4, 4) gives the exact solutions,
    /// shape (k, n), or with `info` an `IKSolutions`; poses (..., 4, 4) an `IKBatch` of an
    /// `AnalyticBatch` (solved in parallel, the GIL released).
    #[allow(non_snake_case)]
    pub(crate) fn ik_all_of<'py>(
        slf: &Bound<'py, Self>,
        T: &Bound<'py, PyAny>,
        info: bool,
        limits: bool,
        orthonormalize: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let this = slf.get();
        let t = &target_poses(T, orthonormalize)?;
        let two_d = match t.cast::<PyUntypedArray>() {
            Ok(a) => a.ndim() == 2,
            Err(_) => as_f64_array(t, "T")?.ndim() == 2,
        };
        let solver = this.analytic(py)?;
        if two_d {
            return this.ik_all_one(py, &Transform::from_rows(&one_pose(t)?), info, limits);
        }
        let (n, k) = (this.chain.n(), solver.max_solutions());
        let (family, opts) = (solver.family().name(), Options { limits });
        let c = poses(t)?;
        let task = this.task_names(py)?.unbind();
        // Per pose: count, off_task, then K slots of q (n values) and exact.
        let stride = 2 + k * (n + 1);
        let buf = packed(py, &c, stride, Solutions::default, |sols, i, data, o| {
            solver.solve(&pose_at(data, i), opts, sols);
            o[0] = sols.count as f64;
            o[1] = f64::from(u8::from(sols.off_task));
            for (slot, sol) in o[2..].chunks_mut(n + 1).zip(sols.as_slice()) {
                slot[..n].copy_from_slice(&sol.q[..n]);
                slot[n] = f64::from(u8::from(sol.exact));
            }
        })?;
        let records = || buf.chunks_exact(stride);
        // Each slot of each pose, with whether it holds a solution (the rest is padding).
        let slots = || {
            records().flat_map(|r| {
                let count = r[0] as usize;
                r[2..]
                    .chunks_exact(n + 1)
                    .enumerate()
                    .map(move |(j, s)| (j < count, s))
            })
        };
        let lead = &c.leading;
        let with = |tail: &[usize]| [&lead[..], tail].concat();
        let q = slots().flat_map(|(_, s)| s[..n].iter().copied());
        let count = records().map(|r| r[0] as isize);
        let valid = slots().map(|(v, _)| v);
        let exact = slots().map(|(v, s)| v && s[n] != 0.0);
        let off_task = records().map(|r| r[1] != 0.0);
        let batch = AnalyticBatch {
            q: array_of(py, &with(&[k, n]), q)?.into_any().unbind(),
            count: array_of::<isize>(py, lead, count)?.into_any().unbind(),
            valid: array_of::<bool>(py, &with(&[k]), valid)?
                .into_any()
                .unbind(),
            exact: array_of::<bool>(py, &with(&[k]), exact)?
                .into_any()
                .unbind(),
            off_task: array_of::<bool>(py, lead, off_task)?.into_any().unbind(),
            family,
            task,
            chain: slf.clone().unbind(),
            poses: c.data.to_vec(),
            limits,
        };
        static IK_BATCH: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
        let wrap = IK_BATCH.import(py, "robokin.ik_analytic", "IKBatch")?;
        wrap.call1((Bound::new(py, batch)?,))
    }
}
