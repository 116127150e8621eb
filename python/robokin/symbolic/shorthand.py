"""The textbook shorthand: ``c12`` for cos(q1 + q2), ``s1`` for sin(q1).

:func:`text` gives the plain form (``-l1 s1 - l2 s12``), :func:`latex` the LaTeX one
(``- l_{1} s_{1} - l_{2} s_{12}``). Only sums of joint variables, each counted once, are
abbreviated; any other argument (``q1 - q2``, ``2 q1``) is printed in full so that nothing is
ambiguous. Joint indices of 10 and more are separated by commas (``c_{9,10}``).
"""

from __future__ import annotations

import re
from typing import Any

import sympy as sp
from sympy.printing.latex import LatexPrinter
from sympy.printing.str import StrPrinter

__all__ = ["Shorthand", "ShorthandMatrix", "latex", "text"]

_JOINT = re.compile(r"q(\d+)$")
_RATE = re.compile(r"q(d{1,2})(\d+)$")
_TAU = re.compile(r"tau(\d+)$")


def _indices(arg: sp.Expr) -> str | None:
    """``"12"`` for ``q1 + q2``; None unless ``arg`` is a sum of distinct joint variables."""
    terms = sp.Add.make_args(arg)
    found = []
    for t in terms:
        m = _JOINT.match(t.name) if isinstance(t, sp.Symbol) else None
        if m is None:
            return None
        found.append(int(m.group(1)))
    if len(set(found)) != len(found):
        return None
    found.sort()
    sep = "," if any(i >= 10 for i in found) else ""
    return sep.join(str(i) for i in found)


class _TextPrinter(StrPrinter):
    def _print_cos(self, e: sp.Expr) -> str:
        i = _indices(e.args[0])
        return f"c{i}" if i is not None else super()._print_Function(e)

    def _print_sin(self, e: sp.Expr) -> str:
        i = _indices(e.args[0])
        return f"s{i}" if i is not None else super()._print_Function(e)


class _LatexPrinter(LatexPrinter):
    def __init__(self, settings: dict[str, Any] | None = None):
        super().__init__(settings)
        # sympy's own trig printing, for arguments the shorthand does not abbreviate.
        self._plain = LatexPrinter(settings)

    def _print_cos(self, e: sp.Expr, exp: str | None = None) -> str:
        return self._trig("c", e, exp)

    def _print_sin(self, e: sp.Expr, exp: str | None = None) -> str:
        return self._trig("s", e, exp)

    def _trig(self, letter: str, e: sp.Expr, exp: str | None) -> str:
        i = _indices(e.args[0])
        if i is None:
            return self._plain._print_Function(e, exp)
        out = f"{letter}_{{{i}}}"
        return f"{out}^{{{exp}}}" if exp else out

    def _print_Symbol(self, e: sp.Symbol, style: str = "plain") -> str:  # noqa: N802 (sympy name)
        if m := _RATE.match(e.name):
            accent = r"\dot" if m.group(1) == "d" else r"\ddot"
            return f"{accent}{{q}}_{{{m.group(2)}}}"
        if m := _TAU.match(e.name):
            return rf"\tau_{{{m.group(1)}}}"
        return super()._print_Symbol(e, style)


def text(e: Any) -> str:
    """The plain shorthand of an expression or matrix: products with spaces, powers with ^.

    >>> import sympy as sp; q1, q2, l1 = sp.symbols("q1 q2 l1", real=True)
    >>> text(-l1 * sp.sin(q1) + q2 * sp.cos(q1 + q2))
    '-l1 s1 + q2 c12'
    """
    e = sp.sympify(e)
    if isinstance(e, sp.MatrixBase):
        return _matrix_text(e)
    return _TextPrinter().doprint(e).replace("**", "^").replace("*", " ")


def _matrix_text(m: sp.MatrixBase) -> str:
    """Rows in brackets with the columns aligned."""
    cells = [[text(m[i, j]) for j in range(m.cols)] for i in range(m.rows)]
    widths = [max((len(cells[i][j]) for i in range(m.rows)), default=0) for j in range(m.cols)]
    return "\n".join(
        "[ " + "   ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip() + " ]"
        for row in cells
    )


def latex(e: Any, **settings: Any) -> str:
    """The LaTeX of an expression or matrix in the shorthand (``c_{12}``, ``\\dot{q}_{1}``);
    ``settings`` are sympy's ``latex`` options."""
    return _LatexPrinter(settings).doprint(sp.sympify(e))


class Shorthand:
    """An expression (or matrix) that shows itself in the shorthand: ``str()`` gives the
    plain form, Jupyter the LaTeX one. ``.expr`` is the sympy object."""

    def __init__(self, expr: Any):
        self.expr = sp.sympify(expr)

    def __str__(self) -> str:
        return text(self.expr)

    def __repr__(self) -> str:
        return f"Shorthand({self.expr!r})"

    def _repr_latex_(self) -> str:
        return f"$\\displaystyle {latex(self.expr)}$"

    def __eq__(self, other: object) -> bool:
        other = other.expr if isinstance(other, Shorthand) else other
        return bool(self.expr == other)

    def __hash__(self) -> int:
        return hash(self.expr)


class ShorthandMatrix(sp.ImmutableDenseMatrix):
    """A sympy matrix that Jupyter shows in the shorthand; everything else is sympy's (the
    results of robokin's symbolic kinematics are these)."""

    def _repr_latex_(self) -> str:
        return f"$\\displaystyle {latex(self)}$"
