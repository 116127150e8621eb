"""Safe evaluation of the numeric expressions found in DH tables and on the command line:
numbers, ``pi``/``π``, degrees (``90°``), ``+ - * / **``, a few functions (``sqrt``, ``sin``,
``cos``, ``tan``, ``radians``, ``degrees``) and named parameters. Nothing else is evaluated:
no attribute access, no calls of other names, no Python builtins."""

from __future__ import annotations

import ast
import math
import re
from collections.abc import Callable, Mapping
from typing import Any

from .errors import Error

FUNCTIONS: dict[str, Callable[[float], float]] = {
    "sqrt": math.sqrt,
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "radians": math.radians,
    "degrees": math.degrees,
}
_CONSTANTS = {"pi": math.pi}
_BINARY = {
    ast.Add: lambda a, b: a + b,
    ast.Sub: lambda a, b: a - b,
    ast.Mult: lambda a, b: a * b,
    ast.Div: lambda a, b: a / b,
    ast.Pow: lambda a, b: a**b,
}


class ExprError(Error, ValueError):
    """An expression that cannot be read or evaluated; the message says why."""


#: Longer expressions are refused: a table cell or a joint value is never this long, and
#: Python's parser would recurse without bound on pathological input.
MAX_LENGTH = 400


def _short(text: str) -> str:
    return text if len(text) <= 60 else text[:57] + "..."


_REPLACEMENTS = [
    ("π", " pi "),
    ("Π", " pi "),
    ("−", "-"),  # unicode minus
    ("–", "-"),  # en dash, as PDFs paste minus signs
    ("×", "*"),
    ("·", "*"),
    ("÷", "/"),
    ("^", "**"),
    ("\\pi", " pi "),
]


def normalize(text: str) -> str:
    """Rewrites table notation into Python syntax: ``π/2`` → ``pi/2``, ``90°`` →
    ``(90)*pi/180``, ``2pi`` → ``2*pi``, ``−`` → ``-``."""
    s = text.strip().strip("$").strip()
    for old, new in _REPLACEMENTS:
        s = s.replace(old, new)
    # Degrees: a number or parenthesised group followed by ° (or "deg").
    s = re.sub(r"([0-9.]+(?:[eE][-+]?\d+)?|\([^()]*\))\s*(?:°|deg(?:rees?)?\b)", r"(\1*pi/180)", s)
    if "°" in s:
        raise ExprError(f"'{_short(text)}': ° must follow a number")
    # Implicit multiplication: 2pi, 2 pi, 3(…), )(, pi l1.
    s = re.sub(
        r"(?<![A-Za-z_\d.])(\d+\.?\d*(?:[eE][-+]?\d+)?|\))(?![\d.])(?![eE][-+]?\d)\s*(?=[A-Za-z_(])",
        r"\1*",
        s,
    )
    s = re.sub(r"\b(pi)\s+(?=[A-Za-z_(\d])", r"\1*", s)
    return s.strip()


def parse(text: str) -> ast.expr:
    """Parses ``text`` (after :func:`normalize`) into an expression tree of allowed nodes."""
    if len(text) > MAX_LENGTH:
        raise ExprError(f"'{_short(text)}' is too long for an expression ({len(text)} characters)")
    src = normalize(text)
    if not src:
        raise ExprError("empty expression")
    try:
        tree = ast.parse(src, mode="eval").body
    except (SyntaxError, RecursionError, MemoryError, ValueError):
        raise ExprError(f"'{_short(text)}' is not a number or expression") from None
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            if not (isinstance(node.func, ast.Name) and node.func.id in FUNCTIONS):
                raise ExprError(f"'{_short(text)}': only {', '.join(FUNCTIONS)} may be called")
            if len(node.args) != 1 or node.keywords:
                raise ExprError(f"'{_short(text)}': {node.func.id} takes one argument")
        elif isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, int | float):
                raise ExprError(f"'{_short(text)}': {node.value!r} is not a number")
        elif isinstance(node, ast.BinOp):
            if type(node.op) not in _BINARY:
                raise ExprError(f"'{_short(text)}': operator not allowed")
        elif isinstance(node, ast.UnaryOp):
            if not isinstance(node.op, ast.UAdd | ast.USub):
                raise ExprError(f"'{_short(text)}': operator not allowed")
        elif not isinstance(node, ast.Name | ast.Load | ast.operator | ast.unaryop):
            raise ExprError(f"'{_short(text)}' is not a number or expression")
    return tree


def names(tree: ast.expr) -> set[str]:
    """The free names of an expression (parameters and joint variables), without pi and the
    function names."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and node.id not in _CONSTANTS and node.id not in FUNCTIONS:
            out.add(node.id)
    return out


def evaluate(tree: ast.expr, env: Mapping[str, float] | None = None) -> float:
    """The value of ``tree`` with the names in ``env`` bound."""
    env = env or {}

    def ev(node: ast.expr) -> float:
        if isinstance(node, ast.Constant):
            return float(node.value)
        if isinstance(node, ast.Name):
            if node.id in env:
                return float(env[node.id])
            if node.id in _CONSTANTS:
                return _CONSTANTS[node.id]
            raise ExprError(f"'{node.id}' is not bound")
        if isinstance(node, ast.UnaryOp):
            v = ev(node.operand)
            return -v if isinstance(node.op, ast.USub) else v
        if isinstance(node, ast.BinOp):
            out = _BINARY[type(node.op)](ev(node.left), ev(node.right))
            if isinstance(out, complex):
                raise ExprError(f"'{_short(ast.unparse(node))}' is not a real number")
            return out
        if isinstance(node, ast.Call):
            assert isinstance(node.func, ast.Name)
            return FUNCTIONS[node.func.id](ev(node.args[0]))
        raise ExprError("unsupported expression")

    try:
        value = ev(tree)
    except ExprError:
        raise
    except (ZeroDivisionError, OverflowError, ValueError, TypeError, RecursionError) as e:
        raise ExprError(f"'{_short(ast.unparse(tree))}' cannot be evaluated: {e}") from None
    if isinstance(value, complex) or not math.isfinite(value):
        raise ExprError(f"'{_short(ast.unparse(tree))}' does not evaluate to a finite real number")
    return value


def value(text: str, env: Mapping[str, float] | None = None) -> float:
    """Evaluates ``text`` in one step: ``value("pi/4")`` is ``0.785…``."""
    return evaluate(parse(text), env)


#: The largest exponent (in size) :func:`to_sympy` accepts on a base that is not a constant.
MAX_POWER = 4
#: Constant powers with a larger exponent, or a power in their base, become floats in
#: :func:`to_sympy`: exactly, ``1.0000001**1e9`` would be a rational of billions of digits.
_MAX_EXACT_POWER = 64


def _has_power(tree: ast.expr) -> bool:
    return any(isinstance(n, ast.BinOp) and isinstance(n.op, ast.Pow) for n in ast.walk(tree))


def to_sympy(
    tree: ast.expr, symbol: Callable[[str], Any], number: Callable[[Any], Any] | None = None
) -> Any:
    """The sympy expression of a tree from :func:`parse` (sympy is imported only here): names
    become ``symbol(name)``, ``pi`` is π, numbers ``number(value)`` (by default exact: ``0.5``
    the rational 1/2).

    Nothing is computed that could run away: a constant subexpression is first evaluated in
    floating point (:func:`evaluate`, which refuses ``9**9**9`` and complex values), and kept
    exact unless it raises to a power above 64 or to a power of a power; a power of a
    non-constant base needs a constant exponent, a multiple of 1/2 of size at most
    :data:`MAX_POWER`, and no power inside its base."""
    import sympy as sp

    functions = {
        "sqrt": sp.sqrt,
        "sin": sp.sin,
        "cos": sp.cos,
        "tan": sp.tan,
        "radians": lambda x: x * sp.pi / 180,
        "degrees": lambda x: x * 180 / sp.pi,
    }
    text = _short(ast.unparse(tree))

    def conv(node: ast.expr, checked: bool) -> Any:
        """``checked``: an ancestor constant subtree evaluated in floats."""
        if not checked and not names(node):
            evaluate(node)
            checked = True
        if isinstance(node, ast.Constant):
            v = node.value
            if number is not None:
                return number(v)
            return sp.Integer(v) if isinstance(v, int) else sp.Rational(repr(v))
        if isinstance(node, ast.Name):
            return sp.pi if node.id == "pi" else symbol(node.id)
        if isinstance(node, ast.UnaryOp):
            v = conv(node.operand, checked)
            return -v if isinstance(node.op, ast.USub) else v
        if isinstance(node, ast.Call):
            assert isinstance(node.func, ast.Name)
            return functions[node.func.id](conv(node.args[0], checked))
        assert isinstance(node, ast.BinOp)
        if isinstance(node.op, ast.Pow):
            if names(node.left):
                if names(node.right) or _has_power(node.left):
                    raise ExprError(f"'{text}': a power needs a constant exponent, no power inside")
                e = evaluate(node.right)
                if abs(e) > MAX_POWER or (2 * e) % 1:
                    raise ExprError(
                        f"'{text}': exponents are multiples of 1/2 up to {MAX_POWER}, got {e:g}"
                    )
            elif abs(evaluate(node.right)) > _MAX_EXACT_POWER or _has_power(node.left):
                return sp.Float(evaluate(node))
        return _BINARY[type(node.op)](conv(node.left, checked), conv(node.right, checked))

    try:
        out = conv(tree, False)
    except RecursionError:
        raise ExprError(f"'{text}' is nested too deeply") from None
    if out.has(sp.zoo, sp.oo, -sp.oo, sp.nan, sp.I):
        raise ExprError(f"'{text}' is not a finite real expression")
    return out
