"""The symbols every symbolic part of robokin shares.

sympy tells symbols apart by name *and* assumptions, so all of robokin makes them here: joint
variables ``q1 … qn``, their rates ``qd1 …`` and accelerations ``qdd1 …``, and named parameters
(``l1``, ``m2``, ``g``), all real.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

__all__ = ["acceleration", "joint", "parameter", "velocity"]


@cache
def parameter(name: str) -> sp.Symbol:
    """The real symbol called ``name`` (a length, a mass, gravity …)."""
    return sp.Symbol(name, real=True)


def joint(i: int) -> sp.Symbol:
    """Joint variable ``q_i`` (1-based, as in the textbooks)."""
    return parameter(f"q{i}")


def velocity(i: int) -> sp.Symbol:
    """Joint rate ``q̇_i``, named ``qd<i>``."""
    return parameter(f"qd{i}")


def acceleration(i: int) -> sp.Symbol:
    """Joint acceleration ``q̈_i``, named ``qdd<i>``."""
    return parameter(f"qdd{i}")
