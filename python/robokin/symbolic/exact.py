"""Exact numbers and transforms: table expressions and floats turned into sympy without
rounding, so that symbolic results hold no Float atoms.

A decimal written in a table (``0.425``) becomes the rational it denotes (``17/40``); a float
that is a simple multiple of π (``1.5707963267948966``) becomes that multiple (``pi/2``).
"""

from __future__ import annotations

import ast
import math
from collections.abc import Mapping, Sequence

import numpy as np
import sympy as sp

from ..expr import to_sympy
from .symbols import parameter

__all__ = ["exact", "exact_matrix", "from_ast", "rotation_about", "rotation_rpy", "transform"]

#: A float's shortest repr with at most this many significant digits is taken as the decimal
#: the user wrote; longer ones come from arithmetic (π/2, 1/3) and are recognised instead.
_DECIMAL_DIGITS = 12


def exact(x: float | int | sp.Expr) -> sp.Expr:
    """The exact number a float stands for: the decimal it prints as when that is short
    (``0.425`` → 17/40), else a simple multiple of π or a simple fraction when one equals it
    to within a few ulp (``pi/2``, ``1/3``), else its exact binary value."""
    if isinstance(x, sp.Basic):
        return x
    if isinstance(x, bool) or not isinstance(x, int | float | np.integer | np.floating):
        raise TypeError(f"expected a number, got {x!r}")
    if isinstance(x, int | np.integer):
        return sp.Integer(int(x))
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"{x} has no exact value")
    text = repr(x)
    mantissa = text.split("e")[0].replace("-", "").replace(".", "").lstrip("0")
    if len(mantissa) <= _DECIMAL_DIGITS:
        return sp.Rational(text)
    guess = sp.nsimplify(x, [sp.pi], tolerance=1e-15, rational=False)
    if sp.count_ops(guess) <= 4 and abs(float(guess) - x) <= 8 * math.ulp(x):
        return guess
    return sp.Rational(text)


def exact_matrix(m: np.ndarray) -> sp.ImmutableMatrix:
    """A numeric matrix with every entry made :func:`exact`."""
    a = np.asarray(m, dtype=float)
    return sp.ImmutableMatrix(a.shape[0], a.shape[1], [exact(v) for v in a.ravel()])


def from_ast(tree: ast.expr, names: Mapping[str, sp.Expr] | None = None) -> sp.Expr:
    """The sympy expression of a tree parsed by ``robokin.expr.parse`` (through
    ``robokin.expr.to_sympy``, which refuses what could run away): numbers :func:`exact`,
    ``pi`` as π, other names as :func:`parameter` symbols unless ``names`` maps them."""
    names = names or {}
    return to_sympy(tree, lambda n: names[n] if n in names else parameter(n), exact)


def rotation_about(axis: Sequence[sp.Expr], angle: sp.Expr) -> sp.Matrix:
    """Rodrigues' rotation by ``angle`` about the unit vector ``axis``:
    ``R = I + sin θ [k]× + (1 − cos θ) [k]×²``."""
    k = sp.Matrix(axis)
    norm = sp.sqrt(sum(x**2 for x in k))
    k = k / norm
    K = sp.Matrix([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return sp.eye(3) + sp.sin(angle) * K + (1 - sp.cos(angle)) * K * K


def rotation_rpy(roll: sp.Expr, pitch: sp.Expr, yaw: sp.Expr) -> sp.Matrix:
    """``Rz(yaw) Ry(pitch) Rx(roll)``, the URDF/TOML convention of robokin's tool and base."""
    return (
        rotation_about((0, 0, 1), yaw)
        * rotation_about((0, 1, 0), pitch)
        * rotation_about((1, 0, 0), roll)
    )


def transform(rotation: sp.Matrix, translation: Sequence[sp.Expr]) -> sp.Matrix:
    """The 4×4 homogeneous transform ``[R p; 0 1]``."""
    out = sp.eye(4)
    out[:3, :3] = rotation
    out[:3, 3] = sp.Matrix(translation)
    return out
