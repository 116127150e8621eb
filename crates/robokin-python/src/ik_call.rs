//! The crossing of the IK calls: `Robot.ik_all` bound on the robot as its chain's
//! [`PyChain::ik_all`] (the public signature, no Python frame on the plain path), the pose of
//! one call read without the general path's conversions, and what the results of one call
//! reuse (the pool of result arrays, the task's names, the generic rank of a mask, the status
//! and method names).
//!
//! Where `_chain.ik_all(T)` of one float64 pose spent its instructions beyond the kernel
//! (callgrind, UR5, per call, before this file): numpy making the (k, n) result about 1,160
//! (and freeing it, outside the method), the pose's read by rust-numpy and its rigidity check
//! through `pose_error` 560, `is_float32`'s rust-numpy cast 110, PyO3's argument parsing and
//! the method body the rest of about 2,800. bench/README.md ("Round 5") has the figures after.

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::{Mutex, TryLockError};

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyString, PyTuple, PyWeakrefMethods, PyWeakrefReference};

use robokin::ik::analytic::{Options, Solutions};
use robokin::spatial::{pose_from_rows, RIGID_TOL};
use robokin::Transform;

use crate::calls::Given;
use crate::ik_analytic::IkSolutions;
use crate::single::{one_result, pose_rows};
use crate::singularity::row_names;
use crate::{internal_error, no_panic, robokin_error, PyChain, PyClass};

/// What a chain keeps for its single IK calls, each filled at first use.
pub(crate) struct CallCache {
    /// A weak reference to the `Robot` bound to this chain (`_bind_robot`), which the
    /// `free=` and `arm_angle=` solves of `robokin.robot_ik` take.
    robot: Mutex<Option<Py<PyWeakrefReference>>>,
    /// The names of the default task's rows, the `task` of every `IKSolutions`.
    task_names: PyOnceLock<Py<PyTuple>>,
    /// The generic rank of the rows of each 6-bit mask, plus one (0: not known yet).
    ranks: [AtomicU8; 64],
    /// The analytic family's name, the `family` of every `IKSolutions`.
    family: PyOnceLock<Py<PyString>>,
    /// The solutions of the last single `ik_all`, reused so that a call does not zero the
    /// 16 slots; the solver sets its count before writing whole slots (as the batch driver
    /// reuses one per thread). Only tried: a call that finds it taken uses a new one.
    sols: Mutex<Solutions>,
}

impl Default for CallCache {
    fn default() -> CallCache {
        CallCache {
            robot: Mutex::new(None),
            task_names: PyOnceLock::new(),
            ranks: std::array::from_fn(|_| AtomicU8::new(0)),
            family: PyOnceLock::new(),
            sols: Mutex::new(Solutions::default()),
        }
    }
}

/// One target pose read on the fast path ([`pose_rows`]) when it is rigid to the float64
/// tolerance; `None` sends the caller to the general path, which reads the other forms (and
/// float32 at float32's precision) or names what is wrong with the same message as before.
pub(crate) fn one_target(obj: &Bound<'_, PyAny>) -> Option<Transform> {
    pose_from_rows(&pose_rows(obj)?, RIGID_TOL).ok()
}

/// `text` as a Python string made once per `cell` (names returned by every call).
pub(crate) fn cached_str<'py>(
    py: Python<'py>,
    cell: &PyOnceLock<Py<PyString>>,
    text: &str,
) -> Bound<'py, PyString> {
    cell.get_or_init(py, || PyString::new(py, text).unbind())
        .bind(py)
        .clone()
}

impl PyChain {
    /// The names of the default task's rows, made once.
    pub(crate) fn task_names<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let names = self
            .calls
            .task_names
            .get_or_try_init(py, || row_names(py, &self.task().rows).map(Bound::unbind))?;
        Ok(names.bind(py).clone())
    }

    /// The analytic family's `name` as a Python string, made once.
    pub(crate) fn family_name<'py>(&self, py: Python<'py>, name: &str) -> Bound<'py, PyString> {
        cached_str(py, &self.calls.family, name)
    }

    /// The generic rank of the Jacobian rows whose `weights` are positive (`generic_rank`),
    /// kept per mask of rows so that a call does not build and hash the list of rows.
    pub(crate) fn weighted_rank(&self, weights: &[f64; 6]) -> usize {
        let mask = (0..6)
            .filter(|&r| weights[r] > 0.0)
            .fold(0, |m, r| m | 1 << r);
        let slot = &self.calls.ranks[mask];
        match slot.load(Ordering::Relaxed) {
            0 => {
                let rows: Vec<usize> = (0..6).filter(|&r| mask >> r & 1 == 1).collect();
                let rank = self.generic_rank(&rows);
                // A rank is at most 6, so rank + 1 fits and is never the 0 of "not known".
                slot.store(rank as u8 + 1, Ordering::Relaxed);
                rank
            }
            known => usize::from(known - 1),
        }
    }

    /// The solutions of one pose `t`: the exact ones as an array (k, n) (a freed earlier
    /// result of that shape reused, see `single::filled_one`), or with `info` an
    /// `IKSolutions` of them all.
    pub(crate) fn ik_all_one<'py>(
        &self,
        py: Python<'py>,
        t: &Transform,
        info: bool,
        limits: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let solver = self.analytic(py)?;
        let n = self.chain.n();
        let mut fresh;
        let mut kept = match self.calls.sols.try_lock() {
            Ok(kept) => Some(kept),
            Err(TryLockError::Poisoned(e)) => Some(e.into_inner()),
            Err(TryLockError::WouldBlock) => None,
        };
        let sols: &mut Solutions = match kept.as_deref_mut() {
            Some(kept) => kept,
            None => {
                fresh = Solutions::default();
                &mut fresh
            }
        };
        no_panic(|| solver.solve(t, Options { limits }, sols))
            .map_err(|msg| internal_error(py, msg))?;
        if info {
            let task = self.task_names(py)?.unbind();
            let family = self.family_name(py, solver.family().name());
            let one = IkSolutions::of(py, sols, n, family, task)?;
            return Bound::new(py, one).map(Bound::into_any);
        }
        let exact = || sols.as_slice().iter().filter(|s| s.exact);
        one_result(py, &[exact().count(), n], |out| {
            for (row, s) in out.chunks_exact_mut(n.max(1)).zip(exact()) {
                row.copy_from_slice(&s.q[..n]);
            }
        })
    }
}

#[pymethods]
impl PyChain {
    /// `Robot.ik_all` whole, bound on the robot as its `ik_all` (the signature and defaults
    /// are the public ones; the docstring is `Robot.ik_all`'s): every analytic solution of
    /// the poses `T`. Without `free` and `arm_angle` it is solved here (one float64 or
    /// list pose read in place); with either, `robokin.robot_ik._ik_all_redundant` answers
    /// for the bound robot.
    #[pyo3(
        signature = (
            T, info=Given::ABSENT, limits=Given::ABSENT, free=None,
            orthonormalize=Given::ABSENT, arm_angle=None,
        ),
        text_signature = "(T, info=False, limits=True, free=None, orthonormalize=False, \
            arm_angle=None)"
    )]
    #[allow(non_snake_case)]
    fn ik_all<'py>(
        slf: &Bound<'py, Self>,
        T: &Bound<'py, PyAny>,
        info: Given<'py>,
        limits: Given<'py>,
        free: Option<&Bound<'py, PyAny>>,
        orthonormalize: Given<'py>,
        arm_angle: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let truthy = |b: &Bound<'py, PyAny>| b.is_truthy();
        let info = info.or(false, truthy)?;
        let limits = limits.or(true, truthy)?;
        let orthonormalize = orthonormalize.or(false, truthy)?;
        let this = slf.get();
        if free.is_some() || arm_angle.is_some() {
            let robot = this.bound_robot(py)?;
            static REDUNDANT: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
            let solve = REDUNDANT.import(py, "robokin.robot_ik", "_ik_all_redundant")?;
            let args = (robot, T, info, limits, free, orthonormalize, arm_angle);
            return solve.call1(args);
        }
        if !orthonormalize {
            if let Some(t) = one_target(T) {
                return this.ik_all_one(py, &t, info, limits);
            }
        }
        Self::ik_all_of(slf, T, info, limits, orthonormalize)
    }

    /// Binds `robot` (a `robokin.Robot`, held weakly) as the robot of this chain's
    /// `ik_all(free=…)` and `ik_all(arm_angle=…)`: `Robot._bind_single_calls` calls it.
    fn _bind_robot(&self, robot: &Bound<'_, PyAny>) -> PyResult<()> {
        let weak = PyWeakrefReference::new(robot)?.unbind();
        *self.calls.robot.lock().unwrap_or_else(|e| e.into_inner()) = Some(weak);
        Ok(())
    }
}

impl PyChain {
    /// The robot bound by `_bind_robot`, or a `ModelError` for a chain without a live one.
    fn bound_robot<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let weak = self.calls.robot.lock().unwrap_or_else(|e| e.into_inner());
        weak.as_ref()
            .and_then(|w| w.bind(py).upgrade())
            .ok_or_else(|| {
                robokin_error(
                    py,
                    PyClass::Model,
                    "ik_all with free= or arm_angle= needs the robot of this chain: call it \
                     as robot.ik_all",
                )
            })
    }
}

/// Every name of [`robokin::ik::numeric::Status::ALL`] and of the two methods, made once.
pub(crate) static STATUS_NAMES: [PyOnceLock<Py<PyString>>; 3] =
    [PyOnceLock::new(), PyOnceLock::new(), PyOnceLock::new()];
pub(crate) static METHOD_NAMES: [PyOnceLock<Py<PyString>>; 2] =
    [PyOnceLock::new(), PyOnceLock::new()];
