"""Helpers of the dynamics API of :class:`robokin.Robot`: the gravity argument and the result
of :meth:`robokin.Robot.simulate`. The algorithms are in the Rust core
(crates/robokin/src/dynamics)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import InputError, InputTypeError

GRAVITY = (0.0, 0.0, -9.81)

Torque = Callable[[float, np.ndarray, np.ndarray], Any]


def gravity_vector(gravity: Any) -> tuple[float, float, float]:
    """``gravity`` (the acceleration of free fall, e.g. ``(0, 0, -9.81)``) as three floats."""
    try:
        g = np.asarray(gravity, dtype=float)
    except (TypeError, ValueError):
        raise InputTypeError(f"gravity must be 3 numbers, got {gravity!r}") from None
    if g.shape != (3,) or not all(math.isfinite(x) for x in g):
        raise InputError(f"gravity must be 3 finite numbers (an acceleration), got {gravity!r}")
    return (float(g[0]), float(g[1]), float(g[2]))


def span(t_span: Any) -> tuple[float, float]:
    """``t_span`` as ``(t0, t1)``; a single number ``T`` means ``(0, T)``."""
    try:
        t = np.asarray(t_span, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputTypeError(f"t_span must be (t0, t1) or a duration, got {t_span!r}") from None
    if t.shape == (1,):
        return (0.0, float(t[0]))
    if t.shape != (2,):
        raise InputError(f"t_span must be (t0, t1) or a duration, got {t_span!r}")
    return (float(t[0]), float(t[1]))


@dataclass(frozen=True)
class Trajectory:
    """A simulated motion: times ``t`` (k,), and at each time the joint values ``q``,
    velocities ``qd``, accelerations ``qdd`` and torques ``tau``, each (k, n)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray

    def __len__(self) -> int:
        return len(self.t)
