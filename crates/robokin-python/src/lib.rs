//! PyO3 bindings of the robokin core: conversion of arrays and error mapping, nothing else.
//!
//! Every numeric method takes `q` of shape `(n,)` or `(..., n)` and keeps the leading shape.
//! Batches of `GIL_FREE_MIN` configurations or more run with the GIL released, in parallel
//! from `batch::PARALLEL_MIN` on.
//!
//! `convert` holds the shared conversions and checks (re-exported here, so that an area's
//! file reaches them as `crate::name`); `model` the chain and its construction; each area
//! binds its methods in its own file with its own `#[pymethods] impl PyChain` block (pyo3's
//! `multiple-pymethods`).

use pyo3::prelude::*;

mod calls;
mod closed;
mod convert;
mod dh_out;
mod dynamics;
mod errors;
mod ik_analytic;
mod ik_arm_angle;
mod ik_call;
mod ik_free;
mod ik_numeric;
mod kinematics;
mod mimic;
mod model;
mod oracle;
mod outputs;
mod pose;
mod reach;
mod single;
mod singularity;
mod trajectory;
mod urdf;

pub(crate) use convert::{
    array_of, as_f64_array, batch, batch_to, broadcast, configs, configs_in, count, filled,
    guarded, index_str, no_panic, number, one_pose, output, packed, parse_frame, poses, shape_str,
    transform_from, transform_to_array, Arr, Configs, PerJoint, WRENCH,
};
// Used inside `convert` only so far; at the root for the area files that need them.
#[allow(unused_imports)]
pub(crate) use convert::{pose_error, short_repr, GIL_FREE_MIN};
#[allow(unused_imports)]
pub(crate) use errors::CoreError;
pub(crate) use errors::{
    core_error, core_error_in, input_error, internal_error, internal_message, robokin_error,
    urdf_error, PyClass,
};
pub(crate) use model::PyChain;
pub(crate) use outputs::{sink, Opt};

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(errors::use_exceptions, m)?)?;
    m.add_function(wrap_pyfunction!(model::check_limits, m)?)?;
    m.add_class::<PyChain>()?;
    m.add_class::<model::PyDhRow>()?;
    m.add_class::<model::PyJointSpec>()?;
    m.add_class::<dynamics::PyLinkInertia>()?;
    m.add_class::<ik_numeric::IkResult>()?;
    m.add_class::<ik_analytic::IkSolutions>()?;
    m.add_class::<ik_analytic::AnalyticBatch>()?;
    m.add_class::<singularity::SingularityRecord>()?;
    m.add_class::<singularity::TaskRecord>()?;
    closed::register(m)?;
    m.add("ROW_NAMES", robokin::singularity::ROW_NAMES.to_vec())?;
    m.add("PARALLEL_MIN", robokin::batch::PARALLEL_MIN)?;
    trajectory::register(m)?;
    pose::register(m)?;
    Ok(())
}
