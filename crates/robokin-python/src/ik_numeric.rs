//! Bindings of the numeric inverse kinematics (`robokin::ik::numeric`): poses in, an
//! [`IkResult`] out.

use numpy::{PyFixedUnicode, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::IntoPyObjectExt;

use robokin::coupled::Coupled;
use robokin::ik::numeric::{
    check_joints, check_weights, weights_of_rows, Options, Outcome, Solver, Status,
};
use robokin::Transform;

use pyo3::types::PyTuple;

use crate::calls::{target_poses, Given};
use crate::ik_call::{cached_str, one_target, METHOD_NAMES, STATUS_NAMES};
use crate::pose::pose_at;
use crate::single::{one_config, one_result};
use crate::{
    array_of, as_f64_array, configs, core_error, count, input_error, internal_error, no_panic,
    number, one_pose, packed, poses, shape_str, short_repr, Configs, PyChain,
};

/// Values per pose in the solver's buffer: the configuration, then the status code,
/// iterations, closed form (0/1), position error, orientation error and off task (0/1).
const INFO: usize = 6;

/// What `robokin.Robot.ik` found for one target pose or a batch of them.
///
/// - `q`: the configuration, shape (n,) (or (..., n)); when the solve failed, the one of
///   least error found;
/// - `success`: both error norms at most `tol`; `status` says why the solve ended:
///   `"converged"`, `"max_iterations"` (an attempt was still improving when its iterations
///   ran out) or `"unreachable"` (every attempt ended at a least-squares minimum with a
///   residual: out of reach, or out of reach within the joint limits);
/// - `iterations`: trial steps over all attempts (0 when the closed form answered);
/// - `method`: `"analytic"` when the answer is the arm's closed-form solution nearest `q0`
///   (see `robokin.Robot.ik`), `"numeric"` when it is the search's;
/// - `error`: `(position, orientation)`, `‖p* − p‖` in metres and `‖log(R* Rᵀ)‖` (the
///   rotation angle between target and reached pose) in radians, over the rows of the mask
///   only (a direction the mask leaves out counts 0); shape (..., 2) for a batch;
///   `position_error` and `orientation_error` are its two parts;
/// - `off_task`: True when the answer misses the target by more than `tol` in a direction
///   the mask leaves out (a planar 2R asked for a point off its plane): `success` and
///   `error` speak of the task only, `off_task` of the rest of the pose.
///
/// Built in Rust by the solve (the batch fields are numpy arrays of the leading shape);
/// read-only, picklable; its text is `robokin.ik.result_text`.
#[pyclass(frozen, get_all, module = "robokin._core", name = "IKResult")]
pub(crate) struct IkResult {
    q: Py<PyAny>,
    success: Py<PyAny>,
    status: Py<PyAny>,
    iterations: Py<PyAny>,
    error: Py<PyAny>,
    method: Py<PyAny>,
    off_task: Py<PyAny>,
}

/// The field names of an [`IkResult`], in the constructor's order.
const IK_FIELDS: [&str; 7] = [
    "q",
    "success",
    "status",
    "iterations",
    "error",
    "method",
    "off_task",
];

/// `robokin.ik.<name>(record)`: the display of a result lives in Python (numbers formatted
/// as everywhere in the package).
fn shown_by<'py>(
    record: &Bound<'py, IkResult>,
    cell: &'static PyOnceLock<Py<PyAny>>,
    module: &str,
    name: &str,
) -> PyResult<Bound<'py, PyAny>> {
    cell.import(record.py(), module, name)?.call1((record,))
}

#[pymethods]
impl IkResult {
    #[new]
    #[pyo3(
        signature = (q, success, status, iterations, error, method=None, off_task=None),
        text_signature = "(q, success, status, iterations, error, method='numeric', off_task=False)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn py_new(
        py: Python<'_>,
        q: Py<PyAny>,
        success: Py<PyAny>,
        status: Py<PyAny>,
        iterations: Py<PyAny>,
        error: Py<PyAny>,
        method: Option<Py<PyAny>>,
        off_task: Option<Py<PyAny>>,
    ) -> PyResult<IkResult> {
        Ok(IkResult {
            q,
            success,
            status,
            iterations,
            error,
            method: method.map_or_else(|| "numeric".into_py_any(py), Ok)?,
            off_task: off_task.map_or_else(|| false.into_py_any(py), Ok)?,
        })
    }

    /// ``error[0]`` (one pose) or ``error[..., 0]`` (a batch): ``‖p* − p‖`` in metres.
    #[getter]
    fn position_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.error_part(py, 0)
    }

    /// ``error[1]`` (one pose) or ``error[..., 1]`` (a batch): the rotation angle in radians.
    #[getter]
    fn orientation_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.error_part(py, 1)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let parts = IK_FIELDS
            .iter()
            .zip(self.fields(py))
            .map(|(name, value)| Ok(format!("{name}={}", value.repr()?)))
            .collect::<PyResult<Vec<_>>>()?;
        Ok(format!("IKResult({})", parts.join(", ")))
    }

    fn __str__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        static TEXT: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
        shown_by(slf, &TEXT, "robokin.ik", "result_text")
    }

    fn _repr_html_<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        static HTML: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
        shown_by(slf, &HTML, "robokin.html", "ik_result_html")
    }

    /// Pickled by its fields (a result travels with a robot to another process).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let fields = PyTuple::new(py, slf.get().fields(py))?;
        PyTuple::new(py, [slf.get_type().into_any(), fields.into_any()])
    }
}

impl IkResult {
    /// The fields in the constructor's order.
    fn fields<'py>(&self, py: Python<'py>) -> [Bound<'py, PyAny>; 7] {
        [
            &self.q,
            &self.success,
            &self.status,
            &self.iterations,
            &self.error,
            &self.method,
            &self.off_task,
        ]
        .map(|f| f.bind(py).clone())
    }

    fn error_part<'py>(&self, py: Python<'py>, k: usize) -> PyResult<Bound<'py, PyAny>> {
        let error = self.error.bind(py);
        match error.cast::<PyTuple>() {
            Ok(pair) => pair.get_item(k),
            Err(_) => error.get_item((pyo3::types::PyEllipsis::get(py), k)),
        }
    }
}

/// `Robot.ik`'s `method` of an answer: the closed form or the search.
fn method_name(closed_form: bool) -> &'static str {
    if closed_form {
        "analytic"
    } else {
        "numeric"
    }
}

/// `name` as a fixed-width numpy string (shorter names padded with NULs, as numpy does).
fn fixed<const N: usize>(name: &str) -> PyFixedUnicode<N> {
    let mut out = [0; N];
    for (slot, c) in out.iter_mut().zip(name.chars()) {
        *slot = u32::from(c);
    }
    PyFixedUnicode(out)
}

/// The longest status name ("max_iterations") and method name ("analytic").
const STATUS_WIDTH: usize = 14;
const METHOD_WIDTH: usize = 8;

impl IkResult {
    /// The record of one pose from the solver's buffer `o` (`n + INFO` values).
    fn one(py: Python<'_>, n: usize, o: &[f64]) -> PyResult<IkResult> {
        let code = o[n] as usize;
        let status = Status::ALL[code];
        // A freed earlier result of shape (n,) is reused (single::filled_one): the record
        // holds a reference, so it is never reused while the record or its `q` lives.
        let q = one_result(py, &[n], |out| out.copy_from_slice(&o[..n]))?;
        let closed_form = o[n + 2] != 0.0;
        let method = &METHOD_NAMES[usize::from(closed_form)];
        Ok(IkResult {
            q: q.unbind(),
            success: (status == Status::Converged).into_py_any(py)?,
            status: cached_str(py, &STATUS_NAMES[code], status.name())
                .into_any()
                .unbind(),
            iterations: (o[n + 1] as usize).into_py_any(py)?,
            error: (o[n + 3], o[n + 4]).into_py_any(py)?,
            method: cached_str(py, method, method_name(closed_form))
                .into_any()
                .unbind(),
            off_task: (o[n + 5] != 0.0).into_py_any(py)?,
        })
    }

    /// The record of a batch of leading shape `lead` from the solver's buffer.
    fn batch(py: Python<'_>, n: usize, lead: &[usize], buf: &[f64]) -> PyResult<IkResult> {
        let rows = || buf.chunks_exact(n + INFO);
        let status = || rows().map(|o| Status::ALL[o[n] as usize]);
        let shape = |tail: &[usize]| [lead, tail].concat();
        let q = rows().flat_map(|o| o[..n].iter().copied());
        let error = rows().flat_map(|o| [o[n + 3], o[n + 4]]);
        Ok(IkResult {
            q: array_of(py, &shape(&[n]), q)?.into_any().unbind(),
            success: array_of(py, lead, status().map(|s| s == Status::Converged))?
                .into_any()
                .unbind(),
            status: array_of(py, lead, status().map(|s| fixed::<STATUS_WIDTH>(s.name())))?
                .into_any()
                .unbind(),
            iterations: array_of(py, lead, rows().map(|o| o[n + 1] as i64))?
                .into_any()
                .unbind(),
            error: array_of(py, &shape(&[2]), error)?.into_any().unbind(),
            method: array_of(
                py,
                lead,
                rows().map(|o| fixed::<METHOD_WIDTH>(method_name(o[n + 2] != 0.0))),
            )?
            .into_any()
            .unbind(),
            off_task: array_of(py, lead, rows().map(|o| o[n + 5] != 0.0))?
                .into_any()
                .unbind(),
        })
    }
}

impl PyChain {
    /// The poses `t` and the starts `q0`, their leading shapes broadcast together by numpy's
    /// rules when they differ (both copied then); an `InputError` names shapes that do not
    /// broadcast.
    fn poses_and_starts<'py>(
        &self,
        t: &Bound<'py, PyAny>,
        q0: &Bound<'py, PyAny>,
    ) -> PyResult<(Configs<'py>, Configs<'py>)> {
        let (py, n) = (t.py(), self.n_coordinates());
        let arr = as_f64_array(t, "T")?;
        let shape = arr.shape();
        if shape.len() < 2 || shape[shape.len() - 2..] != [4, 4] {
            let shape_error = || input_error(py, "T must have shape (..., 4, 4)".into());
            return Err(poses(t).err().unwrap_or_else(shape_error));
        }
        let lead_t = shape[..shape.len() - 2].to_vec();
        let q = configs(q0, n, "q0", self.what())?;
        if q.leading == lead_t {
            return Ok((poses(arr.as_any())?, q));
        }
        let np = py.import("numpy")?;
        let shapes = (PyTuple::new(py, &lead_t)?, PyTuple::new(py, &q.leading)?);
        let Ok(lead) = np.call_method1("broadcast_shapes", shapes) else {
            return Err(input_error(
                py,
                format!(
                    "the leading shapes of T {} and q0 {} do not broadcast",
                    shape_str(&[&lead_t[..], &[4, 4]].concat()),
                    shape_str(&[&q.leading[..], &[n]].concat())
                ),
            ));
        };
        let lead: Vec<usize> = lead.extract()?;
        let wide = |a: &Bound<'py, PyAny>, tail: &[usize]| {
            let shape = PyTuple::new(py, [&lead[..], tail].concat())?;
            np.call_method1(
                "ascontiguousarray",
                (np.call_method1("broadcast_to", (a, shape))?,),
            )
        };
        let t = wide(arr.as_any(), &[4, 4])?;
        let q0 = wide(q.array.as_any(), &[n])?;
        Ok((poses(&t)?, configs(&q0, n, "q0", self.what())?))
    }
}

#[pymethods]
impl PyChain {
    /// Status names, indexed by the status codes `ik` returns.
    #[staticmethod]
    fn ik_status_names() -> Vec<&'static str> {
        Status::ALL.iter().map(|s| s.name()).collect()
    }

    /// `Robot.ik` whole, bound on the robot as its `ik` (the signature and the defaults are
    /// the public ones; the docstring is `Robot.ik`'s): numeric IK of the poses `T`, shape
    /// (..., 4, 4), as an `IKResult`. `q0` (None, (n,) or (..., n)) broadcasts with the
    /// leading shape of `T`; `mask` is read by `robokin.ik.mask_weights` (None: the arm's
    /// default task); `method` "auto" lets an arm with an analytic family answer full-pose
    /// targets with its solution nearest `q0`, "numeric" always searches.
    #[pyo3(
        signature = (
            T, q0=None, *, tol=Given::ABSENT, mask=None, max_iterations=Given::ABSENT,
            restarts=Given::ABSENT, seed=Given::ABSENT, method=Given::ABSENT,
            orthonormalize=Given::ABSENT,
        ),
        text_signature = "(T, q0=None, *, tol=1e-10, mask=None, max_iterations=100, \
            restarts=50, seed=0, method='auto', orthonormalize=False)"
    )]
    #[allow(clippy::too_many_arguments, non_snake_case)]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        T: &Bound<'py, PyAny>,
        q0: Option<&Bound<'py, PyAny>>,
        tol: Given<'py>,
        mask: Option<&Bound<'py, PyAny>>,
        max_iterations: Given<'py>,
        restarts: Given<'py>,
        seed: Given<'py>,
        method: Given<'py>,
        orthonormalize: Given<'py>,
    ) -> PyResult<IkResult> {
        let n = self.n_coordinates();
        let closed_form = match method.given() {
            None => true,
            Some(m) => match m.extract::<&str>() {
                Ok("auto") => true,
                Ok("numeric") => false,
                _ => {
                    return Err(input_error(
                        py,
                        format!("method must be one of auto, numeric, got {}", short_repr(m)),
                    ))
                }
            },
        };
        let tol = tol.or(1e-10, |t| number(t, "tol"))?;
        let too_many = |name: &str| input_error(py, format!("{name} is too large"));
        let max_iterations = max_iterations.or(100, |m| count(m, "max_iterations"))?;
        let max_iterations =
            usize::try_from(max_iterations).map_err(|_| too_many("max_iterations"))?;
        let restarts = restarts.or(50, |r| count(r, "restarts"))?;
        let restarts = usize::try_from(restarts).map_err(|_| too_many("restarts"))?;
        let seed = seed.or(0, |s| count(s, "seed"))?;
        let mask = match mask.filter(|m| !m.is_none()) {
            None => None,
            Some(m) => {
                static WEIGHTS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
                let read = WEIGHTS.import(py, "robokin.ik", "mask_weights")?;
                read.call1((m,))?.extract::<Option<[f64; 6]>>()?
            }
        };
        let orthonormalize = orthonormalize.or(false, |o| o.is_truthy())?;
        // One float64 or list pose read in place (ik_call.rs); anything else as before.
        let fast = if orthonormalize { None } else { one_target(T) };
        let t = &match fast {
            Some(_) => T.clone(),
            None => target_poses(T, orthonormalize)?,
        };
        check_joints(&self.chain).map_err(|e| core_error(py, &e))?;
        let weights = mask.unwrap_or_else(|| weights_of_rows(&self.task().rows));
        check_weights(&weights).map_err(|e| core_error(py, &e))?;
        let opts = Options {
            tol,
            max_iterations,
            restarts,
            seed,
        };
        opts.check().map_err(|e| core_error(py, &e))?;
        let rank = self.weighted_rank(&weights);
        // No analytic family: the search alone (the family's absence is no error here).
        let analytic = if closed_form {
            self.analytic(py).ok()
        } else {
            None
        };
        // A 7-joint arm without one: the closed form by its free joint (ik_free.rs); not on
        // a coupled chain, whose joints are not its coordinates.
        let free = match analytic {
            None if closed_form && self.mimic.is_none() => self.sweep_solver(),
            _ => None,
        };
        let chain = &self.chain;
        let coordinates = self.mimic.as_ref().map(|m| m.coordinates());
        let new_solver = || {
            let solver = match (&self.mimic, &coordinates) {
                (Some(m), Some(c)) => {
                    Solver::coupled(Coupled::new(chain, &m.coupling), c, weights, rank)
                }
                _ => Solver::new(chain, weights, rank),
            }
            .expect("weights checked above");
            match (analytic, free) {
                (Some(a), _) => solver.with_closed_form(a),
                (None, Some(r)) => solver.with_free_joint(r),
                (None, None) => solver,
            }
        };
        let q0 = q0.filter(|q| !q.is_none());
        // One pose (and at most one start): read in place, solved without the batch driver.
        let one = fast.is_some() || t.cast::<PyUntypedArray>().is_ok_and(|a| a.ndim() == 2);
        let start = q0.map(|q| one_config(q, n));
        if one && start.is_none_or(|s| s.is_some()) {
            let target = match fast {
                Some(target) => target,
                None => Transform::from_rows(&one_pose(t)?),
            };
            // The answer's buffer on the stack for arms of up to 26 coordinates.
            let (mut inline, mut heap) = ([0.0; 32], Vec::new());
            let o: &mut [f64] = if n + INFO <= inline.len() {
                &mut inline[..n + INFO]
            } else {
                heap.resize(n + INFO, 0.0);
                &mut heap
            };
            no_panic(|| {
                let r = new_solver()
                    .solve(&target, start.flatten(), &opts, &mut o[..n])
                    .expect("target and options checked above");
                write_outcome(&r, o);
            })
            .map_err(|msg| internal_error(py, msg))?;
            return IkResult::one(py, n, o);
        }
        let (c, q0) = match q0 {
            Some(q) => {
                let (c, q) = self.poses_and_starts(t, q)?;
                (c, Some(q))
            }
            None => (poses(t)?, None),
        };
        let (q0s, opts) = (q0.as_ref().map(|d| &*d.data), &opts);
        let buf = packed(py, &c, n + INFO, new_solver, |solver, k, t, o| {
            let start = q0s.map(|q| &q[k * n..(k + 1) * n]);
            let r = solver
                .solve(&pose_at(t, k), start, opts, &mut o[..n])
                .expect("targets and options checked above");
            write_outcome(&r, o);
        })?;
        if c.leading.is_empty() {
            IkResult::one(py, n, &buf)
        } else {
            IkResult::batch(py, n, &c.leading, &buf)
        }
    }
}

/// The outcome of a solve into the `INFO` values after the configuration in `o`.
fn write_outcome(r: &Outcome, o: &mut [f64]) {
    let n = o.len() - INFO;
    o[n] = f64::from(r.status.code());
    o[n + 1] = r.iterations as f64;
    o[n + 2] = f64::from(u8::from(r.closed_form));
    o[n + 3] = r.position_error;
    o[n + 4] = r.orientation_error;
    o[n + 5] = f64::from(u8::from(r.off_task));
}
