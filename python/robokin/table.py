"""DH tables as people write them, and the TOML model format.

A table is found by its header: columns ``d``, ``θ``/``theta``, ``r``/``a`` (link length) and
``α``/``alpha`` (twist) in any order, optionally a label column (``Transformation``, ``Link``,
``i`` …) and units in brackets (``θ (rad)``, ``d [mm]``, ``α (deg)``). ``a (rad)`` is a twist,
as in the course assignment's header ``Transformation d θ (rad) r a (rad)``. Entries are
numbers, ``pi``/``π`` expressions, degrees (``90°``), parameters (``l1``, bound by keyword or
a ``params:`` line) or a joint variable ``q<k>`` optionally plus a constant (``q2 + π/2``).
A row whose d and θ are both variable is two joints, prismatic then revolute (they commute).

Lines before the header may be ``key: value`` directives (``name``, ``description``,
``source``, ``convention``, ``params``, ``home``) or free text; ``#`` starts a comment. Cells
are separated by tabs, ``|`` (markdown tables) or spaces; with spaces, a lone ``-`` is read as
the sign of the next cell or as a subtraction, whichever gives the header's number of cells.
"""

from __future__ import annotations

import ast
import itertools
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import expr
from .errors import ModelError, TableError
from .links import Fixed, Link, Prismatic, Revolute

COLUMNS = ("d", "theta", "a", "alpha")
# Parameters with these names can only be bound through params={...}: they are arguments.
_ARGUMENT_NAMES = {"text", "path", "name", "base", "tool", "convention", "params"}
_LABEL_NAMES = {"transformation", "link", "joint", "i", "j", "n", "frame", "row", "k", "no", "no."}
_COLUMN_NAMES = {
    "d": "d",
    "theta": "theta",
    "θ": "theta",
    "ϑ": "theta",
    "th": "theta",
    "q": "theta",
    "a": "a",
    "r": "a",
    "alpha": "alpha",
    "α": "alpha",
}
_DEG = math.pi / 180
_ANGLE_UNITS = {
    "rad": 1.0,
    "radian": 1.0,
    "radians": 1.0,
    "deg": _DEG,
    "degree": _DEG,
    "degrees": _DEG,
    "°": _DEG,
}
_LENGTH_UNITS = {"m": 1.0, "mm": 1e-3, "cm": 1e-2}
_DIRECTIVES = {"name", "description", "source", "convention", "params", "parameters", "home"}
_VARIABLE = re.compile(r"q_?\{?(\d+)\}?$")
_CONVENTIONS = {
    "standard": "standard",
    "distal": "standard",
    "modified": "modified",
    "proximal": "modified",
    "craig": "modified",
}


@dataclass(frozen=True)
class Cell:
    """One table entry: its text, the constant part as an expression tree, and the joint
    variable it holds (``"q2"``) if any. ``scale`` converts the constant's units to SI."""

    text: str
    constant: ast.expr | None
    variable: str | None = None
    scale: float = 1.0

    def value(self, env: dict[str, float]) -> float:
        """The constant part's value in SI units."""
        if self.constant is None:
            return 0.0
        return expr.evaluate(self.constant, env) * self.scale

    def parameters(self) -> set[str]:
        return expr.names(self.constant) if self.constant is not None else set()


@dataclass
class Row:
    """One DH row. ``kind`` is ``"R"``, ``"P"``, ``"PR"`` (d and θ variable) or ``"fixed"``."""

    line: int | None
    label: str
    cells: dict[str, Cell]
    kind: str
    qlim: list[tuple[str, str] | None] = field(default_factory=list)
    names: list[str | None] = field(default_factory=list)
    inertial: dict[str, Any] = field(default_factory=dict)

    @property
    def variables(self) -> list[str]:
        """Joint variables in chain order (d's before θ's for a PR row)."""
        return [v for c in ("d", "theta") if (v := self.cells[c].variable)]


@dataclass
class DHTable:
    """A parsed table or model file, with parameters still unbound. :meth:`links` binds them."""

    rows: list[Row]
    convention: str = "standard"
    name: str | None = None
    description: str | None = None
    source: str | None = None
    defaults: dict[str, float] = field(default_factory=dict)
    home: list[str] | None = None
    base_spec: dict[str, list[Any]] | None = None
    tool_spec: dict[str, list[Any]] | None = None

    def parameters(self) -> list[str]:
        """Every parameter name the model uses or gives a default for, sorted."""
        used = {p for r in self.rows for c in r.cells.values() for p in c.parameters()}
        for r in self.rows:
            for lim in r.qlim:
                for x in lim or ():
                    used |= expr.names(expr.parse(x))
        for spec in (self.base_spec, self.tool_spec):
            for v in (spec or {}).values():
                for x in v:
                    used |= expr.names(expr.parse(str(x)))
        return sorted(used | set(self.defaults))

    def transforms(
        self, params: dict[str, Any] | None = None
    ) -> tuple[np.ndarray | None, np.ndarray | None]:
        """The base and tool transforms with the parameters bound."""
        env = self.bind(params or {})
        base = _transform(self.base_spec, "base", env) if self.base_spec is not None else None
        tool = _transform(self.tool_spec, "tool", env) if self.tool_spec is not None else None
        return base, tool

    def bind(self, params: dict[str, Any]) -> dict[str, float]:
        """The defaults overridden by ``params``; unknown names are an error."""
        known = set(self.parameters())
        extra = sorted(set(params) - known)
        if extra:
            have = ", ".join(sorted(known)) or "none"
            raise TableError(
                f"{', '.join(extra)} is not a parameter of this table (its parameters: {have})"
            )
        env = dict(self.defaults)
        for k, v in params.items():
            try:
                env[k] = float(v)
            except (TypeError, ValueError):
                raise TableError(f"parameter {k} must be a number, got {v!r}") from None
            if not math.isfinite(env[k]):
                raise TableError(f"parameter {k} must be finite, got {v!r}")
        return env

    def links(self, params: dict[str, Any] | None = None) -> list[Link]:
        """The rows as links with every parameter bound (``params`` over the defaults)."""
        env = self.bind(params or {})
        out: list[Link] = []
        for row in self.rows:
            vals = {}
            for col, cell in row.cells.items():
                missing = sorted(cell.parameters() - set(env))
                if missing:
                    p = missing[0]
                    how = (
                        f"params={{'{p}': …}}"
                        if p in _ARGUMENT_NAMES
                        else f"{p}=… (or params={{'{p}': …}})"
                    )
                    raise TableError(f"parameter '{p}' is not bound; pass {how}", row.line, col)
                try:
                    vals[col] = cell.value(env)
                except expr.ExprError as e:
                    raise TableError(str(e), row.line, col) from None
            out.extend(_row_links(row, vals, env, self.convention))
        return out

    def home_q(self, params: dict[str, Any] | None = None) -> np.ndarray | None:
        """The model's home configuration, if it has one."""
        if self.home is None:
            return None
        env = self.bind(params or {})
        try:
            q = np.array([expr.value(t, env) for t in self.home])
        except expr.ExprError as e:
            raise TableError(f"home: {e}") from None
        n = sum(len(r.variables) for r in self.rows)
        if len(q) != n:
            raise TableError(f"home has {len(q)} values, but the model has {n} joints")
        return q


def _row_links(row: Row, v: dict[str, float], env: dict[str, float], convention: str) -> list[Link]:
    def extra(i: int) -> dict[str, Any]:
        """Limits and name of the row's i-th joint; a table's joint is named by its variable."""
        kw: dict[str, Any] = {}
        if i < len(row.qlim) and row.qlim[i] is not None:
            try:
                kw["qlim"] = tuple(expr.value(x, env) for x in row.qlim[i])
            except expr.ExprError as e:
                where = "" if row.line is not None else f"{row.label}: "
                raise TableError(f"{where}qlim: {e}", row.line) from None
        if i < len(row.names) and row.names[i] is not None:
            kw["name"] = row.names[i]
        elif row.line is not None:
            kw["name"] = row.variables[i]
        return kw

    if row.kind == "fixed":
        return [Fixed(theta=v["theta"], d=v["d"], a=v["a"], alpha=v["alpha"])]
    parts = row_parts(row, v, convention)
    links: list[Link] = []
    for i, (kind, theta, d, a, alpha) in enumerate(parts):
        # The row's inertial data belongs to its last joint: the link it moves.
        inertial = row.inertial if i == len(parts) - 1 else {}
        if kind == "R":
            links.append(Revolute(d=d, a=a, alpha=alpha, offset=theta, **extra(i), **inertial))
        else:
            links.append(Prismatic(theta=theta, a=a, alpha=alpha, offset=d, **extra(i), **inertial))
    return links


def row_parts(row: Row, v: dict[str, Any], convention: str) -> list[tuple[str, Any, Any, Any, Any]]:
    """The row as ``(kind, θ, d, a, α)`` constants, one per joint (one ``"fixed"`` part for a
    row without a joint), as :meth:`Revolute.row` gives them; ``v`` holds the columns'
    constant parts, numbers or sympy expressions alike.

    A PR row is two joints: ``Rz(θ) Tz(d) = Tz(d) Rz(θ)``, so the prismatic joint comes first.
    In the standard convention the x-part ``Tx(a) Rx(α)`` follows the revolute joint; in the
    modified one it precedes the prismatic joint."""
    th, d, a, al = v["theta"], v["d"], v["a"], v["alpha"]
    if row.kind in ("fixed", "R", "P"):
        return [(row.kind, th, d, a, al)]
    if convention == "modified":
        return [("P", 0, d, a, al), ("R", th, 0, 0, 0)]
    return [("P", 0, d, 0, 0), ("R", th, 0, a, al)]


# ---------------------------------------------------------------------------------------------
# Cells


def _split_variable(tree: ast.expr, text: str) -> tuple[str | None, ast.expr | None]:
    """Splits ``q3 + c`` into ("q3", c); a cell without a joint variable is (None, tree)."""
    variables = sorted(n for n in expr.names(tree) if _VARIABLE.match(n))
    if not variables:
        return None, tree
    if len(variables) > 1:
        raise expr.ExprError(f"'{text}' holds two joint variables ({', '.join(variables)})")
    var = variables[0]
    bad = expr.ExprError(f"'{text}': the joint variable must appear as {var} or {var} + constant")

    def has_var(node: ast.expr) -> bool:
        return var in expr.names(node)

    def split(node: ast.expr) -> ast.expr | None:
        if isinstance(node, ast.Name) and node.id == var:
            return None
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.UAdd):
            return split(node.operand)
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add | ast.Sub):
            left, right = has_var(node.left), has_var(node.right)
            if left and not right:
                rest = split(node.left)
                other = (
                    node.right
                    if isinstance(node.op, ast.Add)
                    else ast.UnaryOp(ast.USub(), node.right)
                )
                return other if rest is None else ast.BinOp(rest, ast.Add(), other)
            if right and not left and isinstance(node.op, ast.Add):
                rest = split(node.right)
                return node.left if rest is None else ast.BinOp(node.left, ast.Add(), rest)
        raise bad

    return var, split(tree)


_EXPLICIT_ANGLE = re.compile(r"°|\bdeg|pi|π|rad")


def _cell(text: str, column: str, scale: float, line: int | None) -> Cell:
    if column in ("theta", "alpha") and _EXPLICIT_ANGLE.search(text):
        scale = 1.0  # "90°" or "π/2" in a degree column says its own unit
    try:
        tree = expr.parse(text)
        var, const = _split_variable(tree, text)
    except expr.ExprError as e:
        raise TableError(str(e), line, column) from None
    if var is not None and column not in ("d", "theta"):
        raise TableError(
            f"joint variable {var} in column '{column}': only θ (revolute) and d (prismatic) vary",
            line,
            column,
        )
    name = _VARIABLE.match(var) if var else None
    return Cell(text.strip(), const, f"q{name.group(1)}" if name else None, scale)


def _kind(cells: dict[str, Cell]) -> str:
    d, th = cells["d"].variable, cells["theta"].variable
    return {(False, False): "fixed", (False, True): "R", (True, False): "P", (True, True): "PR"}[
        (d is not None, th is not None)
    ]


# ---------------------------------------------------------------------------------------------
# Header and row splitting

_UNIT = re.compile(r"^[\(\[]\s*([^()\[\]]*)\s*[\)\]]$")


def _header_tokens(line: str) -> list[str]:
    raw = [t for c in _split_raw(line) for t in _split_units(c)]
    out: list[str] = []
    for tok in raw:
        # "(rad)" or "[m]" belongs to the column name before it.
        if _UNIT.match(tok) and out:
            out[-1] = f"{out[-1]} {tok}"
        else:
            out.append(tok)
    return out


def _split_raw(line: str) -> list[str]:
    if "|" in line:
        return [c.strip() for c in line.strip().strip("|").split("|") if c.strip()]
    if "\t" in line:
        return [c.strip() for c in line.split("\t") if c.strip()]
    return line.split()


def _split_units(cell: str) -> list[str]:
    m = re.match(r"^(.*?)\s*([\(\[][^()\[\]]*[\)\]])$", cell)
    if m and m.group(1):
        return [m.group(1), m.group(2)]
    return [cell]


def _column(token: str) -> tuple[str | None, str | None, bool]:
    """(column key or "label", unit, modified-DH hint) of a header token; key None if unknown."""
    t = token.strip().strip("$").lower().replace("−", "-")
    if t in _LABEL_NAMES:
        return "label", None, False
    unit = None
    m = re.match(r"^(.*?)\s*[\(\[]\s*([^()\[\]]*)\s*[\)\]]$", t)
    # "(i)" or "(i-1)" is a subscript, not a unit.
    if m and not re.fullmatch(r"i\s*([-+]\s*1)?", m.group(2).strip()):
        t, unit = m.group(1).strip(), m.group(2).strip()
    t = t.replace("\\theta", "θ").replace("\\alpha", "α")
    modified = bool(re.search(r"i\s*-\s*1", t))
    # Strip subscripts: a_{i-1}, α_i, θi, d(i).
    t = re.sub(r"(_?\{?\(?i\s*([-+]\s*1)?\)?\}?|_\{?\d\}?)$", "", t).strip()
    if t in _LABEL_NAMES:
        return "label", unit, modified
    key = _COLUMN_NAMES.get(t)
    if key == "a" and unit in _ANGLE_UNITS and t == "a":
        key = "alpha"
    return key, unit, modified


@dataclass
class _Header:
    columns: list[str]  # keys in order, may include "label"
    scales: dict[str, float]
    modified_hint: bool
    line: int


def _try_header(line: str, lineno: int) -> _Header | None:
    tokens = _header_tokens(line)
    cols, units, hint, raws = [], {}, False, []
    for tok in tokens:
        key, unit, mod = _column(tok)
        if key is None:
            return None
        raw = re.sub(r"\s*[\(\[].*$", "", tok.strip().lower())
        if (
            key == "a"
            and "a" in cols
            and "alpha" not in cols
            and {raw, raws[cols.index("a")]} == {"a", "r"}
        ):
            # Both "r" and "a": r is the length and a the twist, as in the assignment.
            if raw == "a":
                key = "alpha"
            else:
                cols[cols.index("a")] = "alpha"
                if "a" in units:
                    units["alpha"] = units.pop("a")
        if key in cols:
            raise TableError(f"column {key} appears twice in the header", lineno)
        cols.append(key)
        raws.append(raw)
        if unit is not None:
            units[key] = unit
        hint = hint or mod
    if not set(COLUMNS) <= set(cols):
        return None
    scales = {}
    for key, unit in units.items():
        if key == "label":
            continue
        table = _ANGLE_UNITS if key in ("theta", "alpha") else _LENGTH_UNITS
        if unit not in table:
            kind = "an angle (rad, deg)" if key in ("theta", "alpha") else "a length (m, mm, cm)"
            raise TableError(f"unit '{unit}' of column {key} is not {kind}", lineno, key)
        scales[key] = table[unit]
    return _Header(cols, scales, hint, lineno)


_JOIN_NEXT = ("+", "-", "*", "/", "(", "→")
_JOIN_PREV = ("+", "*", "/", ")", "→")


def _segment(line: str, count: int, lineno: int) -> list[str]:
    """Splits a row into exactly ``count`` cells (see the module docstring)."""
    raw = _split_raw(line)
    if len(raw) == count and ("|" in line or "\t" in line):
        return raw
    tokens = line.replace("|", " ").split()
    atoms: list[list[str]] = []
    for tok in tokens:
        if atoms and (atoms[-1][-1].endswith(_JOIN_NEXT) or tok.startswith(_JOIN_PREV)):
            atoms[-1].append(tok)
        else:
            atoms.append([tok])
    optional = [i for i, a in enumerate(atoms) if i > 0 and a[0].startswith("-")]
    if len(optional) > 12:
        raise TableError(
            "too many minus signs to tell cells apart; separate cells with tabs", lineno
        )
    fits = []
    for choice in itertools.product((False, True), repeat=len(optional)):
        join = dict(zip(optional, choice, strict=True))
        cells: list[list[str]] = []
        for i, a in enumerate(atoms):
            if join.get(i):
                cells[-1].extend(a)
            else:
                cells.append(list(a))
        if len(cells) == count:
            fits.append([" ".join(c) for c in cells])
    if len(fits) == 1:
        return fits[0]
    if not fits:
        raise TableError(
            f"expected {count} cells, found {len(atoms)}: {' | '.join(' '.join(a) for a in atoms)}",
            lineno,
        )
    raise TableError(
        "the minus signs make the cells ambiguous; write -π/2 without a space or separate cells with tabs",
        lineno,
    )


def _looks_like_label(cell: str) -> bool:
    return bool(re.fullmatch(r"[:(]?\s*\d+\s*[)]?|.*→.*", cell.strip()))


def _row_cells(line: str, header: _Header, lineno: int) -> list[str]:
    """The row's cells in header order; a leading label ("0 → 1") is allowed without a label
    column in the header."""
    count = len(header.columns)
    if "label" not in header.columns:
        m = re.match(r"^\s*(\S+\s*→\s*\S+)\s+(.*)$", line)
        if m:
            return _segment(m.group(2), count, lineno)
    try:
        return _segment(line, count, lineno)
    except TableError as first:
        if "label" in header.columns:
            raise
        try:
            cells = _segment(line, count + 1, lineno)
        except TableError:
            raise first from None
        if not _looks_like_label(cells[0]):
            raise first from None
        return cells[1:]


# ---------------------------------------------------------------------------------------------
# The parser


def _clean(line: str) -> str:
    s = line.replace("\\rightarrow", "→").replace("->", "→").replace("$", " ")
    s = re.sub(r"(?<=\S)\s+#.*$", "", s)  # a comment after the cells
    return s.rstrip()


def _directive(line: str) -> tuple[str, str] | None:
    m = re.match(r"^\s*([A-Za-z_]+)\s*:\s*(.*?)\s*$", line)
    if m and m.group(1).lower() in _DIRECTIVES:
        return m.group(1).lower(), m.group(2)
    return None


def _parse_params(text: str, lineno: int | None) -> dict[str, float]:
    out = {}
    for part in filter(None, (p.strip() for p in re.split(r"[,;]", text))):
        m = re.match(r"^([A-Za-z_]\w*)\s*=\s*(.+)$", part)
        if not m:
            raise TableError(f"params: expected name = value, got '{part}'", lineno)
        _check_parameter_name(m.group(1), lineno)
        try:
            out[m.group(1)] = expr.value(m.group(2), out)
        except expr.ExprError as e:
            raise TableError(f"params: {e}", lineno) from None
    return out


def _check_parameter_name(name: str, lineno: int | None) -> None:
    if name in ("pi", *expr.FUNCTIONS) or _VARIABLE.match(name):
        raise TableError(
            f"'{name}' cannot be a parameter: it is a constant, function or joint variable", lineno
        )


def _convention(text: str, lineno: int | None) -> str:
    key = text.strip().lower().split()[0] if text.strip() else ""
    if key not in _CONVENTIONS:
        raise TableError(
            f"convention must be 'standard' or 'modified', got '{text.strip()}'", lineno
        )
    return _CONVENTIONS[key]


_MODIFIED_HINT = re.compile(r"\bmodified\s+(dh|d-h|denavit)|\bcraig\b|\bproximal\b")


def parse_table(text: str, convention: str | None = None) -> DHTable:
    """Parses a DH table (see the module docstring). ``convention`` overrides what the table says."""
    if not isinstance(text, str):
        raise TableError(f"a DH table must be text, got {type(text).__name__}")
    if convention is not None and not isinstance(convention, str):
        raise TableError(f"convention must be 'standard' or 'modified', got {convention!r}")
    header: _Header | None = None
    info: dict[str, Any] = {}
    hinted = None
    rows: list[Row] = []
    seen: dict[str, int] = {}
    for lineno, raw in enumerate(text.splitlines(), 1):
        line = _clean(raw)
        stripped = line.strip()
        if stripped.startswith("#") or re.fullmatch(r"[|:\-\s+=]*", stripped):
            if header is None and _MODIFIED_HINT.search(stripped.lower()):
                hinted = hinted or "modified"
            continue
        if header is None:
            d = _directive(line)
            if d:
                key, val = d
                if key in ("params", "parameters"):
                    info.setdefault("defaults", {}).update(_parse_params(val, lineno))
                elif key == "convention":
                    info["convention"] = _convention(val, lineno)
                elif key == "home":
                    sep = r"[,;]" if re.search(r"[,;]", val) else r"\s+"
                    info["home"] = [t.strip() for t in re.split(sep, val.strip()) if t.strip()]
                else:
                    info[key] = val
                continue
            header = _try_header(line, lineno)
            if header is None and _MODIFIED_HINT.search(stripped.lower()):
                hinted = hinted or "modified"
            continue
        cells = _row_cells(line, header, lineno)
        label = ""
        values = {}
        for key, cell in zip(header.columns, cells, strict=True):
            if key == "label":
                label = cell
            else:
                values[key] = _cell(cell, key, header.scales.get(key, 1.0), lineno)
        for v in (c.variable for c in values.values()):
            if v is not None:
                if v in seen:
                    raise TableError(
                        f"joint variable {v} appears twice (lines {seen[v]} and {lineno})", lineno
                    )
                seen[v] = lineno
        rows.append(Row(lineno, label, values, _kind(values)))
    if header is None:
        raise TableError(
            "no header line found: expected columns d, θ (theta), a (or r) and α (alpha)"
        )
    if not rows:
        raise TableError("the table has a header but no rows", header.line)
    conv = (
        convention
        or info.get("convention")
        or ("modified" if header.modified_hint else None)
        or hinted
    )
    return DHTable(
        rows=rows,
        convention=_convention(conv or "standard", None),
        name=info.get("name"),
        description=info.get("description"),
        source=info.get("source"),
        defaults=info.get("defaults", {}),
        home=info.get("home"),
    )


# ---------------------------------------------------------------------------------------------
# TOML


def _toml_cell(value: Any, column: str, where: str) -> Cell:
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise TableError(
            f"{where}: {column} must be a number or an expression string, got {value!r}"
        )
    text = value if isinstance(value, str) else repr(float(value))
    try:
        tree = expr.parse(text)
    except expr.ExprError as e:
        raise TableError(f"{where}: {column}: {e}") from None
    if any(_VARIABLE.match(n) for n in expr.names(tree)):
        raise TableError(f"{where}: {column} must be a constant; the joint type says what varies")
    return Cell(text, tree)


def _toml_transform_spec(spec: Any, what: str) -> dict[str, list[Any]]:
    if not isinstance(spec, dict) or set(spec) - {"xyz", "rpy"}:
        raise TableError(f"[{what}] takes xyz = [x, y, z] and rpy = [roll, pitch, yaw]")
    out = {}
    for key in ("xyz", "rpy"):
        v = spec.get(key, [0, 0, 0])
        if (
            not isinstance(v, list)
            or len(v) != 3
            or any(isinstance(x, bool) or not isinstance(x, int | float | str) for x in v)
        ):
            raise TableError(f"[{what}] {key} must be a list of 3 numbers or expressions")
        try:
            for x in v:
                expr.parse(str(x))
        except expr.ExprError as e:
            raise TableError(f"[{what}] {key}: {e}") from None
        out[key] = [str(x) for x in v]
    return out


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """``Rz(yaw) Ry(pitch) Rx(roll)``: roll about x, then pitch about y, then yaw about z,
    all about the fixed axes (the URDF convention)."""
    cr, sr, cp, sp, cy, sy = (f(a) for a in (roll, pitch, yaw) for f in (math.cos, math.sin))
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def _transform(spec: dict[str, list[Any]], what: str, env: dict[str, float]) -> np.ndarray:
    """``Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll)`` from an xyz/rpy spec."""

    def vec(key: str) -> list[float]:
        try:
            return [expr.value(str(t), env) for t in spec[key]]
        except expr.ExprError as e:
            raise TableError(f"[{what}] {key}: {e}") from None

    (x, y, z), (r, p, w) = vec("xyz"), vec("rpy")
    m = np.eye(4)
    m[:3, :3] = rpy_matrix(r, p, w)
    m[:3, 3] = [x, y, z]
    return m


_INERTIAL_KEYS = ("mass", "com", "inertia", "motor_inertia", "gear_ratio", "viscous", "coulomb")
_JOINT_KEYS = {"type", "theta", "d", "a", "alpha", "qlim", "name", *_INERTIAL_KEYS}
_TOP_KEYS = {
    "name",
    "description",
    "source",
    "convention",
    "home",
    "params",
    "joints",
    "tool",
    "base",
}


def check_entry(entry: Any, where: str, array: str, keys: set[str]) -> None:
    """An entry of a TOML array of tables (``[[array]]``) is a table with only ``keys``."""
    if not isinstance(entry, dict):
        raise TableError(f"{where}: each [[{array}]] entry must be a table")
    bad = sorted(set(entry) - keys)
    if bad:
        raise TableError(
            f"{where}: unknown key(s) {', '.join(bad)}; expected {', '.join(sorted(keys))}"
        )


def toml_document(text: str, what: str, keys: set[str]) -> dict[str, Any]:
    """``text`` parsed as TOML, with only ``keys`` at the top level."""
    if not isinstance(text, str):
        raise TableError(f"{what} must be text, got {type(text).__name__}")
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise TableError(f"not valid TOML: {e}") from None
    unknown = sorted(set(doc) - keys)
    if unknown:
        raise TableError(f"unknown key(s) {', '.join(unknown)}; expected {', '.join(sorted(keys))}")
    return doc


def read_model_file(path: Path) -> str:
    """The text of a model file, or a ModelError saying why it cannot be read."""
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ModelError(f"no such file: {path}") from None
    except (OSError, UnicodeDecodeError) as e:
        raise ModelError(f"cannot read {path}: {e}") from None


def parse_toml(text: str) -> DHTable:
    """Reads the TOML model format: top-level ``name``, ``description``, ``source``,
    ``convention``, ``home``, ``[params]``, ``[tool]``/``[base]`` (xyz, rpy) and ``[[joints]]``
    with ``type`` ("R", "P" or "fixed"), ``theta``, ``d``, ``a``, ``alpha`` (numbers or
    expressions; for R the θ value is the offset, for P the d value), ``qlim``, ``name``,
    ``mass``, ``com``, ``inertia`` and the drive's ``motor_inertia``, ``gear_ratio``,
    ``viscous``, ``coulomb`` (see :class:`robokin.links.Revolute`)."""
    doc = toml_document(text, "a TOML model", _TOP_KEYS)
    for key in ("name", "description", "source", "convention"):
        if key in doc and not isinstance(doc[key], str):
            raise TableError(f"{key} must be a string, got {doc[key]!r}")
    joints = doc.get("joints")
    if not isinstance(joints, list) or not joints:
        raise TableError("a TOML model needs at least one [[joints]] table")
    params = doc.get("params", {})
    if not isinstance(params, dict):
        raise TableError("[params] must be a table of name = value")
    defaults = {}
    for k, v in params.items():
        _check_parameter_name(k, None)
        try:
            defaults[k] = expr.value(str(v), defaults)
        except expr.ExprError as e:
            raise TableError(f"[params] {k}: {e}") from None
    rows = []
    for i, j in enumerate(joints, 1):
        where = f"joint {i}"
        check_entry(j, where, "joints", _JOINT_KEYS)
        kind = str(j.get("type", "")).strip()
        kind = {"revolute": "R", "prismatic": "P", "r": "R", "p": "P"}.get(kind.lower(), kind)
        if kind not in ("R", "P", "fixed"):
            raise TableError(f"{where}: type must be 'R', 'P' or 'fixed', got {j.get('type')!r}")
        if kind == "fixed" and set(j) & {"qlim", "name", *_INERTIAL_KEYS}:
            extra = ", ".join(sorted(set(j) & {"qlim", "name", *_INERTIAL_KEYS}))
            raise TableError(f"{where}: a fixed row has no joint, so {extra} does not apply")
        cells = {c: _toml_cell(j.get(c, 0), c, where) for c in COLUMNS}
        if kind != "fixed":
            col = "theta" if kind == "R" else "d"
            c = cells[col]
            cells[col] = Cell(c.text, c.constant, f"q{sum(r.kind != 'fixed' for r in rows) + 1}")
        inertial = {k: j[k] for k in _INERTIAL_KEYS if k in j}
        qlim = j.get("qlim")
        if qlim is not None:
            if (
                not isinstance(qlim, list)
                or len(qlim) != 2
                or any(isinstance(x, bool) for x in qlim)
            ):
                raise TableError(f"{where}: qlim must be [lower, upper]")
            try:
                qlim = tuple(str(x) for x in qlim)
                for x in qlim:
                    expr.parse(x)
            except expr.ExprError as e:
                raise TableError(f"{where}: qlim: {e}") from None
        name = j.get("name")
        if name is not None and not isinstance(name, str):
            raise TableError(f"{where}: name must be a string, got {name!r}")
        rows.append(Row(None, where, cells, kind, [qlim], [name], inertial))
    home = doc.get("home")
    if home is not None and not isinstance(home, list):
        raise TableError("home must be a list of joint values")
    return DHTable(
        rows=rows,
        convention=_convention(str(doc.get("convention", "standard")), None),
        name=doc.get("name"),
        description=doc.get("description"),
        source=doc.get("source"),
        defaults=defaults,
        home=[str(h) for h in home] if home is not None else None,
        base_spec=_toml_transform_spec(doc["base"], "base") if "base" in doc else None,
        tool_spec=_toml_transform_spec(doc["tool"], "tool") if "tool" in doc else None,
    )
