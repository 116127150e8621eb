//! The chain itself: construction from DH rows or hand-built joints, its getters, and the
//! per-configuration argument checks every area's methods share.

use std::collections::HashMap;
use std::fmt::Display;
use std::sync::{Mutex, OnceLock};

use numpy::PyArrayDyn;
use pyo3::prelude::*;

use robokin::singularity::Task;
use robokin::{chain_from_dh, Chain, Convention, DhRow, Joint, JointKind};

use crate::{
    broadcast, configs, core_error, robokin_error, transform_from, transform_to_array, Configs,
    PerJoint, PyClass,
};

fn parse_kind(py: Python<'_>, kind: &str) -> PyResult<Option<JointKind>> {
    match kind {
        "R" => Ok(Some(JointKind::Revolute)),
        "P" => Ok(Some(JointKind::Prismatic)),
        "fixed" => Ok(None),
        other => Err(robokin_error(
            py,
            PyClass::Model,
            format!("joint type must be 'R', 'P' or 'fixed', got '{other}'"),
        )),
    }
}

/// One DH row as `Robot.from_dh` hands it over: `kind` "R", "P" or "fixed", the constants
/// `theta`, `d`, `a`, `alpha` (the joint variable adds to θ for "R" and to d for "P"), the
/// joint's limits and name; `flip` makes the joint move the other way (θ = −q + θ₀, or
/// d = −q + d₀: see the core's `Joint::flipped`).
#[pyclass(frozen, module = "robokin._core", name = "DhRow")]
pub(crate) struct PyDhRow(DhRow, bool);

#[pymethods]
impl PyDhRow {
    #[new]
    #[pyo3(signature = (kind, *, theta, d, a, alpha, limits=None, name=String::new(), flip=false))]
    #[allow(clippy::too_many_arguments)]
    fn py_new(
        py: Python<'_>,
        kind: &str,
        theta: f64,
        d: f64,
        a: f64,
        alpha: f64,
        limits: Option<(f64, f64)>,
        name: String,
        flip: bool,
    ) -> PyResult<PyDhRow> {
        let kind = parse_kind(py, kind)?;
        if flip && kind.is_none() {
            return Err(robokin_error(
                py,
                PyClass::Model,
                "a row without a joint ('fixed') cannot be flipped",
            ));
        }
        Ok(PyDhRow(
            DhRow {
                kind,
                theta,
                d,
                a,
                alpha,
                limits,
                name,
            },
            flip,
        ))
    }
}

/// One hand-built joint as `Robot.from_joints` hands it over: `kind` "R" or "P", `origin`
/// the 4×4 placement of the joint frame in the previous link frame (checked by `from_joints`,
/// which names the joint), `axis` the motion axis in that joint frame, the constant `offset`
/// added to the joint value, the joint's limits and name.
#[pyclass(frozen, module = "robokin._core", name = "JointSpec")]
pub(crate) struct PyJointSpec {
    kind: JointKind,
    origin: Py<PyAny>,
    axis: [f64; 3],
    offset: f64,
    limits: Option<(f64, f64)>,
    name: String,
}

#[pymethods]
impl PyJointSpec {
    #[new]
    #[pyo3(signature = (kind, *, origin, axis, offset, limits=None, name=String::new()))]
    fn py_new(
        py: Python<'_>,
        kind: &str,
        origin: Py<PyAny>,
        axis: [f64; 3],
        offset: f64,
        limits: Option<(f64, f64)>,
        name: String,
    ) -> PyResult<PyJointSpec> {
        let Some(kind) = parse_kind(py, kind)? else {
            return Err(robokin_error(
                py,
                PyClass::Model,
                "a hand-built joint must be 'R' or 'P', got 'fixed'",
            ));
        };
        Ok(PyJointSpec {
            kind,
            origin,
            axis,
            offset,
            limits,
            name,
        })
    }
}

/// A compiled kinematic chain.
#[pyclass(frozen, module = "robokin._core", name = "Chain")]
pub(crate) struct PyChain {
    pub(crate) chain: Chain,
    pub(crate) task: OnceLock<Task>,
    /// Generic ranks of the tasks asked for so far: each costs a dozen sample Jacobians.
    pub(crate) ranks: Mutex<HashMap<Vec<usize>, usize>>,
    /// The analytic IK solver (or why there is none), read from the geometry at first use.
    pub(crate) ik: OnceLock<Result<robokin::ik::analytic::Analytic, (PyClass, String)>>,
    /// The coordinates when joints of the chain follow others (URDF mimic joints).
    pub(crate) mimic: Option<crate::mimic::Mimic>,
    /// The free-joint solvers (ik_free.rs), one slot per joint, each built at first use.
    pub(crate) free_ik: Vec<OnceLock<Result<robokin::ik::redundant::Redundant, (PyClass, String)>>>,
    /// The free joint `Robot.ik` sweeps on a redundant arm (ik_free.rs), chosen at first use.
    pub(crate) sweep_joint: OnceLock<Option<usize>>,
    /// The arm-angle solver of an SRS arm (ik_arm_angle.rs), built at first use.
    pub(crate) arm_angle: OnceLock<Result<robokin::ik::redundant::ArmAngle, (PyClass, String)>>,
    /// What the single IK calls reuse (ik_call.rs): the bound robot, the task's names, ranks.
    pub(crate) calls: crate::ik_call::CallCache,
}

impl PyChain {
    pub(crate) fn new(
        py: Python<'_>,
        chain: Result<Chain, robokin::ModelError>,
    ) -> PyResult<PyChain> {
        let chain = chain.map_err(|e| core_error(py, &e))?;
        let free_ik = (0..chain.n()).map(|_| OnceLock::new()).collect();
        Ok(PyChain {
            chain,
            task: OnceLock::new(),
            ranks: Mutex::new(HashMap::new()),
            ik: OnceLock::new(),
            mimic: None,
            free_ik,
            sweep_joint: OnceLock::new(),
            arm_angle: OnceLock::new(),
            calls: Default::default(),
        })
    }

    pub(crate) fn what(&self) -> PerJoint {
        PerJoint(self.n_coordinates())
    }

    pub(crate) fn q<'py>(&self, q: &Bound<'py, PyAny>) -> PyResult<Configs<'py>> {
        configs(q, self.n_coordinates(), "q", self.what())
    }

    /// The per-configuration arguments of one call, `(object, name, values per configuration,
    /// what they are)`, checked and their leading shapes broadcast together ([`broadcast`]).
    pub(crate) fn together<'py, const K: usize>(
        &self,
        args: [(&Bound<'py, PyAny>, &'static str, usize, &dyn Display); K],
    ) -> PyResult<[Configs<'py>; K]> {
        let py = args[0].0.py();
        let checked = args
            .iter()
            .map(|&(obj, name, len, what)| Ok((configs(obj, len, name, what)?, name, len)))
            .collect::<PyResult<Vec<_>>>()?;
        match broadcast(py, checked)?.try_into() {
            Ok(all) => Ok(all),
            Err(_) => unreachable!("one result per argument"),
        }
    }
}

/// The DH convention named "standard" or "modified".
pub(crate) fn convention_from(py: Python<'_>, name: &str) -> PyResult<Convention> {
    match name {
        "standard" => Ok(Convention::Standard),
        "modified" => Ok(Convention::Modified),
        other => Err(robokin_error(
            py,
            PyClass::Model,
            format!("convention must be 'standard' or 'modified', got '{other}'"),
        )),
    }
}

#[pymethods]
impl PyChain {
    /// Compiles DH rows (`DhRow`) in the `convention` "standard" or "modified".
    #[staticmethod]
    #[pyo3(signature = (rows, convention, base=None, tool=None))]
    fn from_dh(
        py: Python<'_>,
        rows: Vec<Bound<'_, PyDhRow>>,
        convention: &str,
        base: Option<&Bound<'_, PyAny>>,
        tool: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyChain> {
        let convention = convention_from(py, convention)?;
        let flips: Vec<bool> = rows
            .iter()
            .filter(|r| r.get().0.kind.is_some())
            .map(|r| r.get().1)
            .collect();
        let rows: Vec<DhRow> = rows.iter().map(|r| r.get().0.clone()).collect();
        let base = transform_from(py, base, "base")?;
        let tool = transform_from(py, tool, "tool")?;
        let chain = chain_from_dh(&rows, convention, base, tool).and_then(|c| c.with_flips(&flips));
        PyChain::new(py, chain)
    }

    /// Builds a chain from hand-built joints (`JointSpec`): the child link frame of a joint is
    /// `origin · Rot(axis, q)` (or a translation along `axis`).
    #[staticmethod]
    #[pyo3(signature = (joints, base=None, tool=None))]
    fn from_joints(
        py: Python<'_>,
        joints: Vec<Bound<'_, PyJointSpec>>,
        base: Option<&Bound<'_, PyAny>>,
        tool: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyChain> {
        let mut built = Vec::with_capacity(joints.len());
        for (i, spec) in joints.iter().enumerate() {
            let j = spec.get();
            let at = format!("joint {} origin", i + 1);
            let origin = transform_from(py, Some(j.origin.bind(py)), &at)?;
            let joint =
                Joint::about_axis(j.kind, origin, j.axis, j.offset, j.limits, j.name.clone())
                    .map_err(|e| core_error(py, &e))?;
            built.push(joint);
        }
        let base = transform_from(py, base, "base")?;
        let tool = transform_from(py, tool, "tool")?;
        PyChain::new(py, Chain::new(base, built, tool))
    }

    /// The number of coordinates (of chain joints, fewer when some follow others).
    #[getter]
    fn n(&self) -> usize {
        self.n_coordinates()
    }

    #[getter]
    fn joint_types(&self) -> String {
        match &self.mimic {
            Some(m) => m.kinds.iter().map(|k| k.letter()).collect(),
            None => self.chain.joint_types(),
        }
    }

    /// The coordinates' names (each chain joint's, or the leaders' when some follow others).
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        match &self.mimic {
            Some(m) => m.names.clone(),
            None => self.chain.joints().iter().map(|j| j.name.clone()).collect(),
        }
    }

    /// Joint limits, `None` where a joint has none (a coordinate's when joints follow it:
    /// `robokin::model::urdf::mimic`).
    #[getter]
    fn limits(&self) -> Vec<Option<(f64, f64)>> {
        match &self.mimic {
            Some(m) => m.limits.clone(),
            None => self.chain.joints().iter().map(|j| j.limits).collect(),
        }
    }

    #[getter]
    fn base<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        transform_to_array(py, self.chain.base())
    }

    #[getter]
    fn tool<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        transform_to_array(py, self.chain.tool())
    }

    /// Checks joint values as every numeric method does (shape (..., n), finite) and returns
    /// them as a float64 array (the same object when they are one), computing nothing.
    fn check<'py>(&self, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.q(q).map(|c| c.array)
    }
}

/// A joint's `qlim` as the pair `(lower, upper)` of floats, checked by the core
/// ([`robokin::model::check_limits`]); `None` (no limits) stays `None`. Each end is converted
/// as Python's `float` does.
#[pyfunction]
pub(crate) fn check_limits(
    py: Python<'_>,
    qlim: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<(f64, f64)>> {
    let Some(qlim) = qlim else {
        return Ok(None);
    };
    let float = py.get_type::<pyo3::types::PyFloat>();
    let ends: PyResult<Vec<f64>> = qlim
        .try_iter()
        .and_then(|items| items.map(|x| float.call1((x?,))?.extract()).collect());
    let Ok(&[lower, upper]) = ends.as_deref() else {
        return Err(robokin_error(
            py,
            PyClass::Model,
            format!("qlim must be a pair (lower, upper), got {}", qlim.repr()?),
        ));
    };
    crate::no_panic(|| robokin::model::check_limits(lower, upper))
        .map_err(|msg| crate::internal_error(py, msg))?
        .map_err(|e| core_error(py, &e))?;
    Ok(Some((lower, upper)))
}
