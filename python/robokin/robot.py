"""The robot: a model compiled once into the Rust chain, with the numeric API on top."""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import _core
from . import dh_out as _dh_out
from . import trajectory as _trajectory
from . import urdf as _urdf
from . import urdf_out as _urdf_out
from .errors import (
    InputError,
    InputTypeError,
    ModelError,
    PhysicalConsistencyWarning,
    TableError,
)
from .files import model_path, read_table
from .links import Fixed, Joint, Link
from .model import Model
from .report import SingularityReport, fmt_number
from .robot_dynamics import DynamicsMethods
from .robot_ik import IKMethods
from .table import DHTable
from .task import task_rows
from .text_table import parse_table

ArrayLike = Any


def _limits(qlim: tuple[float, float] | None) -> tuple[float, float] | None:
    return None if qlim is None else (float(qlim[0]), float(qlim[1]))


def _compile(model: Model) -> _core.Chain:
    """The core's chain of a bound model: the one place a description becomes numbers for
    the kernels."""
    if model.joints is not None:
        specs = [
            _core.JointSpec(
                j.kind,
                origin=j.origin,
                axis=j.axis,
                offset=j.offset,
                limits=_limits(j.qlim),
                name=j.name or f"q{i + 1}",
            )
            for i, j in enumerate(model.joints)
        ]
        chain = _core.Chain.from_joints(specs, model.base, model.tool)
        return chain.with_inertias([j.dynamics() for j in model.joints])
    rows = []
    k = 0
    for link in model.links or ():
        kind, theta, d, a, alpha = link.row()
        if kind == "fixed":
            rows.append(_core.DhRow(kind, theta=theta, d=d, a=a, alpha=alpha))
            continue
        k += 1
        rows.append(
            _core.DhRow(
                kind,
                theta=theta,
                d=d,
                a=a,
                alpha=alpha,
                limits=_limits(link.qlim),
                name=link.name or f"q{k}",
                flip=link.flip,
            )
        )
    chain = _core.Chain.from_dh(rows, model.convention, model.base, model.tool)
    return chain.with_inertias(
        [link.dynamics() for link in model.links or () if not isinstance(link, Fixed)]
    )


#: The methods of :class:`Robot` that are its chain's own, bound on each instance (see
#: :meth:`Robot._bind_single_calls`): the calls whose cost is the crossing into Rust.
_BOUND = (
    "fk",
    "fk_all",
    "jacobian",
    "inverse_dynamics",
    "mass_matrix",
    "coriolis_matrix",
    "gravity_torque",
    "forward_dynamics",
    "ik",
    "ik_all",
)


class Robot(IKMethods, DynamicsMethods):
    """A serial manipulator. Build it with :meth:`from_dh`, :meth:`from_table`, :meth:`load`,
    :meth:`from_joints` or ``robokin.models.load``, or from a bound :class:`robokin.model.Model`
    (``Robot(model)``); every numeric method takes ``q`` of shape ``(n,)`` or ``(..., n)`` and
    keeps the leading shape.

    >>> import robokin as rk
    >>> arm = rk.Robot.from_dh([rk.Revolute(a=1), rk.Revolute(a=1)])
    >>> arm.fk([0, 0])[:3, 3]
    array([2., 0., 0.])
    """

    def __init__(self, model: Model):
        if not isinstance(model, Model):
            raise ModelError(f"Robot() takes a robokin.model.Model, got {type(model).__name__}")
        self.model = model
        if model.urdf is not None:
            self._chain, self.urdf = _urdf.load(model.urdf)
        else:
            self._chain, self.urdf = _compile(model), None
        self._symbolic: Any = None
        self._bind_single_calls()
        # Per URDF link for a URDF robot (merged bodies may hide a link's violation).
        self._inertia_warnings = (
            self.urdf.inertia_warnings if self.urdf else self._chain.inertia_warnings
        )
        if self._inertia_warnings:
            warnings.warn(
                PhysicalConsistencyWarning(
                    f"{self.name or 'the model'}: inertial data of no rigid body (it computes all "
                    "the same): " + "; ".join(self._inertia_warnings)
                ),
                stacklevel=3,
            )

    def _bind_single_calls(self) -> None:
        """Binds the chain's methods of :data:`_BOUND` on the instance.

        The chain's methods take the public signatures (names, defaults, checks), so
        ``robot.fk(q)`` calls the extension directly: a delegating method's Python frame
        would cost about half of a 300 ns fk. The methods of the class stay for their
        signatures and docstrings (``help(Robot)``, the API page) and do the same by
        delegation, so their bodies must stay a plain delegation: whatever such a call needs
        belongs in the binding. A subclass that overrides one keeps its own. Pickles and
        copies rebuild the robot from its model (``__reduce__``), which binds anew."""
        for name in _BOUND:
            if getattr(type(self), name) is getattr(Robot, name):
                self.__dict__[name] = getattr(self._chain, name)
        # ik_all(free=…, arm_angle=…) is answered by robot_ik for this robot (held weakly).
        self._chain._bind_robot(self)

    # ----------------------------------------------------------------------------- building

    @classmethod
    def from_dh(
        cls,
        links: Sequence[Link],
        convention: str = "standard",
        name: str | None = None,
        base: ArrayLike | None = None,
        tool: ArrayLike | None = None,
    ) -> Robot:
        """A robot from DH links (:class:`Revolute`, :class:`Prismatic`, :class:`Fixed`).

        Standard DH: ``A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)``; modified (Craig): ``A_i =
        Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i)`` with ``a``, ``alpha`` of a link holding
        ``a_{i-1}``, ``α_{i-1}``. ``base`` and ``tool`` are 4×4 transforms before the first and
        after the last row: ``fk(q) = base · A_1 ⋯ A_m · tool`` over all m rows, Fixed ones
        included (see :attr:`tool` for where trailing Fixed rows go)."""
        return cls(Model(links=links, convention=convention, name=name, base=base, tool=tool))

    @classmethod
    def from_joints(
        cls,
        joints: Sequence[Joint],
        name: str | None = None,
        base: ArrayLike | None = None,
        tool: ArrayLike | None = None,
    ) -> Robot:
        """A robot from hand-built :class:`Joint` objects (origin, axis), as a URDF file
        describes one: ``fk(q) = base · Π (origin_i · M_i(q_i)) · tool``."""
        return cls(Model(joints=joints, name=name, base=base, tool=tool))

    @classmethod
    def from_urdf(
        cls,
        source: str | Path,
        tip_link: str | None = None,
        base_link: str | None = None,
        package_dirs: Sequence[str | Path] | None = None,
        args: dict[str, Any] | None = None,
        name: str | None = None,
    ) -> Robot:
        """A robot from a URDF file, a ``.xacro`` file (expanded with ``args``, needs
        ``robokin[xacro]``) or URDF text: the chain from ``base_link`` (default: the root) to
        ``tip_link`` (default: the one leaf reached through movable joints), see
        :mod:`robokin.urdf`. Mesh paths are resolved relative to the file, then in
        ``package_dirs``, ``ROS_PACKAGE_PATH`` and ``AMENT_PREFIX_PATH``."""
        src = _urdf.source(source, tip_link, base_link, package_dirs, args, name)
        return cls(Model(urdf=src, name=name))

    @classmethod
    def from_table(
        cls,
        text: str,
        convention: str | None = None,
        name: str | None = None,
        base: ArrayLike | None = None,
        tool: ArrayLike | None = None,
        params: dict[str, float] | None = None,
        **kwargs: float,
    ) -> Robot:
        """A robot from a DH table as pasted from a document (see ``robokin.text_table``);
        keyword arguments bind its parameters (``l1=0.5``), as does ``params`` (a dict, for
        names such as ``base`` that are arguments here)."""
        table = parse_table(text, convention)
        params = {**(params or {}), **kwargs}
        return cls(table.bind(params, name=name, base=base, tool=tool))

    @classmethod
    def load(
        cls,
        path: str | Path,
        params: dict[str, float] | None = None,
        *,
        tip_link: str | None = None,
        base_link: str | None = None,
        package_dirs: Sequence[str | Path] | None = None,
        args: dict[str, Any] | None = None,
        **kwargs: float,
    ) -> Robot:
        """A robot from a file: a ``.dh`` (or ``.txt``, ``.md``) table or a ``.toml`` model,
        whose parameters keyword arguments (or ``params``) bind, or a ``.urdf`` /
        ``.urdf.xacro`` file (see :meth:`from_urdf` for ``tip_link``, ``base_link``,
        ``package_dirs`` and the xacro ``args``)."""
        if model_path(path).suffix.lower() in (".urdf", ".xacro"):
            return cls.from_urdf(path, tip_link, base_link, package_dirs, args)
        table = read_table(path)
        params = {**(params or {}), **kwargs}
        try:
            return cls(table.bind(params, name=table.name or Path(path).stem))
        except ModelError as e:  # the file's joint data (a TableError names its line)
            raise (TableError if isinstance(e, TableError) else ModelError)(
                f"{Path(path).name}: {e}"
            ) from None

    def __reduce__(self) -> tuple:
        # The bound model is the whole description: rebuilding from it is exact.
        return (Robot, (self.model,))

    # ------------------------------------------------------------------ the model's facts

    @property
    def links(self) -> list[Link] | None:
        """The DH links (None for a robot of hand-built joints)."""
        return None if self.model.links is None else list(self.model.links)

    @property
    def joints(self) -> list[Joint] | None:
        """The hand-built joints (None for a DH robot)."""
        return None if self.model.joints is None else list(self.model.joints)

    @property
    def convention(self) -> str | None:
        """``"standard"`` or ``"modified"`` for a DH robot, else None."""
        return self.model.convention if self.model.links is not None else None

    @property
    def name(self) -> str | None:
        if self.model.name is None and self.urdf is not None:
            return self.urdf.name or None
        return self.model.name

    @property
    def table(self) -> DHTable | None:
        """The parsed table the robot was read from, its expressions and parameter names kept."""
        return self.model.table

    @property
    def params(self) -> dict[str, float]:
        """The bound values of the table's parameters."""
        return dict(self.model.params)

    @property
    def description(self) -> str | None:
        return self.model.description

    @property
    def source(self) -> str | None:
        return self.model.source

    # ---------------------------------------------------------------------------- properties

    @property
    def n(self) -> int:
        """Number of joints."""
        return self._chain.n

    @property
    def joint_types(self) -> str:
        """One letter per joint, e.g. ``"RRPR"``."""
        return self._chain.joint_types

    @property
    def joint_names(self) -> list[str]:
        return self._chain.joint_names

    @property
    def qlim(self) -> np.ndarray:
        """Joint limits, shape (n, 2); ``±inf`` where a joint has none."""
        return np.array(
            [lim if lim is not None else (-math.inf, math.inf) for lim in self._chain.limits]
        ).reshape(self.n, 2)

    @property
    def link_names(self) -> list[str]:
        """The link of each frame of :meth:`fk_all`: the base, then the link after each joint
        (URDF link names; ``base``, ``link1``, … for other models)."""
        if self.urdf is not None:
            return list(self.urdf.link_names)
        return ["base", *(f"link{i + 1}" for i in range(self.n))]

    @property
    def velocity_limits(self) -> np.ndarray:
        """Each joint's speed limit [rad/s or m/s], shape (n,), ``inf`` where unknown."""
        if self.urdf is not None:
            return self.urdf.velocity_limits.copy()
        return np.full(self.n, math.inf)

    @property
    def effort_limits(self) -> np.ndarray:
        """Each joint's torque (force) limit [N m or N], shape (n,), ``inf`` where unknown."""
        if self.urdf is not None:
            return self.urdf.effort_limits.copy()
        return np.full(self.n, math.inf)

    @property
    def visuals(self) -> tuple:
        """The visual geometry, a tuple of :class:`robokin.geometry.Visual` placed in the
        frames of :meth:`fk_all` (empty for a robot without geometry)."""
        return self.urdf.visuals if self.urdf is not None else ()

    @property
    def collisions(self) -> tuple:
        """The collision geometry, as :attr:`visuals`."""
        return self.urdf.collisions if self.urdf is not None else ()

    def check_inertia(self) -> list[str]:
        """Each link's inertial status, one line per link: ``ok``, or the triangle
        inequality its principal moments violate (such a model computes, with a
        :class:`~robokin.PhysicalConsistencyWarning` when built). A URDF robot reports its
        URDF links (those that move: on the chain or welded to it)."""
        bad = dict(w.split(": ", 1) for w in self._inertia_warnings)
        if self.urdf is not None:
            keys = [f"link '{link}'" for frame in self.urdf.welded[1:] for link in frame]
        else:
            keys = [f"link {i + 1} ('{j}')" for i, j in enumerate(self.joint_names)]
        return [f"{key}: {bad.get(key, 'ok')}" for key in keys]

    @property
    def base(self) -> np.ndarray:
        return self._chain.base

    @property
    def tool(self) -> np.ndarray:
        """From the last joint's link frame (``fk_all(q)[-1]``) to the tool, so that ``fk(q) =
        fk_all(q)[-1] @ tool``: Fixed rows after the last joint times the ``tool`` given to
        the constructor (``model.tool``)."""
        return self._chain.tool

    @property
    def home(self) -> np.ndarray:
        """The model's home configuration (zeros if it names none)."""
        q = self.model.home
        return np.zeros(self.n) if q is None else q.copy()

    def __repr__(self) -> str:
        name = f" '{self.name}'" if self.name else ""
        conv = f", {self.convention} DH" if self.convention else ""
        return f"<robokin.Robot{name}: {self.n} joints {self.joint_types}{conv}>"

    def __str__(self) -> str:
        lines = [repr(self)]
        if self.links is not None:
            lines.append(f"  {'joint':>5}  {'type':>4}  {'θ':>10}  {'d':>10}  {'a':>10}  {'α':>10}")
            k = 0
            names = self.joint_names
            for link in self.links:
                kind, theta, d, a, alpha = link.row()
                if kind == "fixed":
                    label, var = "-", ""
                else:
                    k += 1
                    label = str(k)
                    var = names[k - 1] if re.fullmatch(r"q\d+", names[k - 1]) else f"q{k}"
                th = var + (f"{theta:+.6g}" if theta else "") if kind == "R" else fmt_number(theta)
                dd = var + (f"{d:+.6g}" if d else "") if kind == "P" else fmt_number(d)
                lines.append(
                    f"  {label:>5}  {kind:>4}  {th:>10}  {dd:>10}  {fmt_number(a):>10}  {fmt_number(alpha):>10}"
                )
        return "\n".join(lines)

    def to_urdf(self, name: str | None = None) -> str:
        """This arm as URDF text (any robokin arm: DH, modified DH, joints; with inertias,
        limits, friction, base and tool), which robokin (``tip_link="tool"``) and Pinocchio
        read back to the same kinematics and dynamics; see :mod:`robokin.urdf_out`."""
        return _urdf_out.to_urdf(self, name)

    def to_dh(self, convention: str = "standard") -> Robot:
        """The same arm as a DH robot (``"standard"`` or ``"modified"``), with base and tool
        transforms and joint offsets, whose :meth:`fk` equals this one's; the conventions for
        parallel and intersecting axes are in :mod:`robokin.dh_out`. Kinematics only: the
        inertial data are not carried over (their frames change)."""
        return Robot(_dh_out.to_dh(self, convention))

    # ------------------------------------------------------------------------------- numerics

    def fk(self, q: ArrayLike, *, out: np.ndarray | None = None, dtype: Any = None) -> np.ndarray:
        """Base-to-tool transform ``H_0^n · tool``, shape (..., 4, 4).

        ``out=``: a C-contiguous, writeable array of the result's shape (float64, or float32)
        to write into and return, instead of a new one; ``dtype=np.float32``: float32 values,
        computed in float64 and rounded once. The other batch methods take both too."""
        return self._chain.fk(q, out=out, dtype=dtype)

    def fk_all(
        self, q: ArrayLike, *, out: np.ndarray | None = None, dtype: Any = None
    ) -> np.ndarray:
        """The link frames ``H_0^0 … H_0^n`` (the base, then each DH frame; the tool transform
        is not applied), shape (..., n + 1, 4, 4). ``out=``/``dtype=`` as :meth:`fk`."""
        return self._chain.fk_all(q, out=out, dtype=dtype)

    def jacobian(
        self,
        q: ArrayLike,
        frame: str = "base",
        *,
        out: np.ndarray | None = None,
        dtype: Any = None,
    ) -> np.ndarray:
        """The geometric Jacobian, shape (..., 6, n), rows ``[v; ω]``.

        ``frame="base"``: column ``i`` is ``[z_{i-1} × (o_n − o_{i-1}); z_{i-1}]`` for a
        revolute and ``[z_{i-1}; 0]`` for a prismatic joint, base coordinates, reference point
        the tool origin. ``frame="tool"``: the same twist in tool coordinates.
        ``out=``/``dtype=`` as :meth:`fk`."""
        return self._chain.jacobian(q, frame, out=out, dtype=dtype)

    def ee_velocity(self, q: ArrayLike, qd: ArrayLike, frame: str = "base") -> np.ndarray:
        """The tool twist ``ẋ = J(q) q̇ = [v; ω]``, shape (..., 6)."""
        return self._chain.ee_velocity(q, qd, frame)

    def joint_torques(self, q: ArrayLike, wrench: ArrayLike, frame: str = "base") -> np.ndarray:
        """The joint torques (forces, for prismatic joints) ``τ = Jᵀ F`` that balance the
        wrench ``F = [f; m]`` exerted on the environment at the tool origin, shape (..., n)."""
        return self._chain.joint_torques(q, wrench, frame)

    def manipulability(
        self, q: ArrayLike, task: str | Sequence[int | str] | None = None
    ) -> np.ndarray:
        """Yoshikawa's measure ``√det(J_T J_Tᵀ)`` of the task Jacobian (``|det J_T|`` when it is
        square, ``√det(J_Tᵀ J_T)`` for an arm with fewer joints than task directions), shape
        (...). The task defaults to the one :meth:`singularity` uses."""
        out = self._chain.manipulability(q, task_rows(task))
        return out[()] if out.ndim == 0 else out

    def task(self) -> tuple[str, ...]:
        """The default task directions of the singularity analysis, e.g. ``('vx', 'vy')``."""
        return self._chain.default_task().names

    def singularity(
        self,
        q: ArrayLike,
        task: str | Sequence[int | str] | None = None,
        tol: float | None = None,
    ) -> SingularityReport | np.ndarray:
        """A :class:`SingularityReport` of configuration ``q`` (for ``q`` of shape (..., n), an
        object array of reports). ``task`` picks Jacobian rows (see :func:`task_rows`), ``tol``
        the absolute tolerance below which a singular value counts as zero."""
        arr = self._chain.check(q)  # shape and values, naming the index of a bad one
        if arr.ndim > 1:
            out = np.empty(arr.shape[:-1], dtype=object)
            for idx in np.ndindex(*arr.shape[:-1]):
                out[idx] = self.singularity(arr[idx], task, tol)
            return out
        r = self._chain.singularity(arr, task_rows(task), tol)
        return SingularityReport(
            q=r.q,
            task=r.task,
            rank=r.rank,
            generic_rank=r.generic_rank,
            singular_values=r.singular_values,
            tol=r.tol,
            condition=r.condition,
            manipulability=r.manipulability,
            is_singular=r.is_singular,
            lost_directions=r.lost_directions,
            null_space=r.null_space,
            n=self.n,
            spans=r.spans,
            robot_name=self.name,
        )

    def symbolic(self) -> Any:
        """The exact symbolic view of this arm (needs sympy): ``fk()``, ``jacobian()``,
        ``det()``, ``singularities()`` as sympy expressions, with the table's parameters
        kept as symbols and their bound values in ``.values``. Built once and cached."""
        if self._symbolic is None:
            try:
                from .symbolic import SymbolicRobot
            except ImportError as e:  # pragma: no cover - sympy is an optional dependency
                raise ModelError(
                    "robot.symbolic() needs sympy: pip install 'robokin[symbolic]'"
                ) from e
            self._symbolic = SymbolicRobot.from_robot(self)
        return self._symbolic

    def within_limits(self, q: ArrayLike) -> np.ndarray | bool:
        """Whether each configuration lies within the joint limits, shape (...)."""
        q = self._chain.check(q)
        lim = self.qlim
        ok = np.all((q >= lim[:, 0]) & (q <= lim[:, 1]), axis=-1)
        return bool(ok) if np.ndim(ok) == 0 else ok

    def random_q(self, size: int | tuple[int, ...] | None = None, rng: Any = None) -> np.ndarray:
        """Random configurations within the limits (revolute joints without limits in [−π, π],
        prismatic in [−1, 1]), shape ``size + (n,)``."""
        if size is not None and not (
            isinstance(size, int | np.integer)
            or (isinstance(size, tuple) and all(isinstance(k, int | np.integer) for k in size))
        ):
            raise InputTypeError(f"size must be an int or a tuple of ints, got {size!r}")
        dims = () if size is None else (size,) if not isinstance(size, tuple) else size
        if any(k < 0 for k in dims):
            raise InputError(f"size must be >= 0 (the number of configurations), got {size!r}")
        rng = np.random.default_rng(rng)
        lim = self.qlim.copy()
        for i, t in enumerate(self.joint_types):
            if not np.all(np.isfinite(lim[i])):
                lim[i] = (-math.pi, math.pi) if t == "R" else (-1.0, 1.0)
        shape = (() if size is None else (size,) if isinstance(size, int) else tuple(size)) + (
            self.n,
        )
        return lim[:, 0] + (lim[:, 1] - lim[:, 0]) * rng.random(shape)

    # ----------------------------------------------------------------------------- motion
    #
    # robokin.trajectory's functions as methods: one signature and docstring, there.

    joint_trajectory = _trajectory.joint_trajectory
    cartesian_trajectory = _trajectory.cartesian_trajectory
    # ------------------------------------------------------------------------------ pictures
    #
    # Thin doors into robokin.plot (matplotlib, ``robokin[plot]``), robokin.viewer (viser,
    # ``robokin[viewer]``) and robokin.html (notebook tables); none is imported before use.

    def plot(
        self, q: ArrayLike | None = None, frames: str | None = "dh", ax: Any = None, **kw: Any
    ) -> Any:
        """The arm at ``q`` with its frames (see :func:`robokin.plot.arm`); returns the Axes."""
        from .plot import arm

        return arm(self, q, frames=frames, ax=ax, **kw)

    def plot_workspace(
        self, n: int | None = None, slice: Any = None, ax: Any = None, **kw: Any
    ) -> Any:
        """Sampled reachable tool positions (see :func:`robokin.plot.workspace`)."""
        from .plot import workspace

        return workspace(self, n, slice=slice, ax=ax, **kw)

    def plot_ellipsoid(
        self, q: ArrayLike | None = None, kind: str = "velocity", ax: Any = None, **kw: Any
    ) -> Any:
        """The manipulability ellipsoid at the tool (see :func:`robokin.plot.ellipsoid`)."""
        from .plot import ellipsoid

        return ellipsoid(self, q, kind, ax=ax, **kw)

    def plot_singularity_map(
        self, joints: tuple[int, int] = (0, 1), ax: Any = None, **kw: Any
    ) -> Any:
        """Manipulability over two joints with the singular curves (see
        :func:`robokin.plot.singularity_map`)."""
        from .plot import singularity_map

        return singularity_map(self, joints, ax=ax, **kw)

    def plot_ik_solutions(self, T: ArrayLike, ax: Any = None, **kw: Any) -> Any:
        """Every :meth:`ik_all` solution of ``T``, overlaid (see :func:`robokin.plot.ik_solutions`)."""
        from .plot import ik_solutions

        return ik_solutions(self, T, ax=ax, **kw)

    def show(self, q: ArrayLike | None = None, block: bool = True, port: int | None = None) -> Any:
        """The live 3D viewer in the browser (see :func:`robokin.viewer.show`); with
        ``block=False`` returns a handle with ``.url``, ``.set_q``, ``.play``, ``.stop``."""
        from .viewer import show

        return show(self, q, block=block, port=port)

    def _repr_html_(self) -> str:
        from .html import robot_html

        return robot_html(self)
