"""The inverse-kinematics methods of :class:`robokin.Robot`: the numeric search, every
closed-form solution, the free joint of a redundant arm (robot.py builds the robot and holds
its kinematics)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from . import ik, ik_arm_angle, ik_free
from .errors import InputError
from .ik_analytic import IKBatch, IKSolutions
from .pose import target_poses

ArrayLike = Any


class IKMethods:
    """Inverse kinematics of a :class:`robokin.Robot` (mixed into it; ``self._chain`` is the
    compiled chain)."""

    _chain: Any

    def ik(
        self,
        T: ArrayLike,
        q0: ArrayLike | None = None,
        *,
        tol: float = 1e-10,
        mask: str | Sequence[Any] | None = None,
        max_iterations: int = 100,
        restarts: int = 50,
        seed: int = 0,
        method: str = "auto",
        orthonormalize: bool = False,
    ) -> ik.IKResult:
        """Inverse kinematics: joint values whose :meth:`fk` is the pose ``T``, near ``q0``.

        ``method="auto"`` (default): an arm with a closed form (:meth:`ik_all`; 6-joint
        families, which solve the whole pose) answers a target under the full mask with its
        exact solution within the limits nearest ``q0`` (least ``Σ (q_i − q0_i)²``, revolute
        joints moved by whole turns towards ``q0`` where the limits allow), without a search:
        ``method`` of the result is then ``"analytic"`` and ``iterations`` 0. Any other arm,
        mask or target (one out of reach has no exact solution) gets the numeric search
        below, as does ``method="numeric"`` always.

        Minimises ``½ eᵀ W e`` with ``e = [p* − p(q); log(R* R(q)ᵀ)]`` (position error and
        rotation vector, base frame) by Levenberg–Marquardt steps ``(Jᵀ W J + λ I) h = Jᵀ W e``
        with Nielsen's adaptive damping, from ``q0`` (default: the middle of the joint limits),
        then from random configurations within the limits (``restarts`` of them, seeded by
        ``seed``), until ``‖p* − p‖ ≤ tol`` and ``‖log(R* Rᵀ)‖ ≤ tol`` (metres, radians).
        Every configuration tried stays within the joint limits. ``mask`` weighs the rows
        ``W = diag(w)`` (see :func:`robokin.ik.mask_weights`); by default the rows of
        :meth:`task`, so a planar 2R solves for x, y. A redundant arm (more joints than the
        task's rank, e.g. a Panda) adds a null-space step towards ``q0`` (or the middle of the
        limits) while far from the target. ``max_iterations`` counts trial steps per attempt.

        ``T`` of shape (..., 4, 4) solves a batch in parallel (``q0`` of shape (n,) or
        (..., n)); the :class:`~robokin.ik.IKResult` then holds arrays of the leading shape.
        An unreachable target is not an error: ``success`` is False, ``status`` says why and
        ``q`` is the configuration of least error found; ``off_task`` says the target differs
        outside the mask (a planar arm's target off its plane). A ``T`` that is not a rigid
        transform is an :class:`~robokin.InputError` (stating ``max |RᵀR − I|`` and the
        tolerance); ``orthonormalize=True`` takes a nearly rigid one (typed with four
        decimals) as its nearest rigid pose, and float32 poses are checked at float32's
        precision (see :func:`robokin.pose.target_poses`)."""
        # Bound on each robot as its chain's own method (see Robot._bind_single_calls): the
        # binding takes this signature and reads the mask by ik.mask_weights.
        return self._chain.ik(
            T,
            q0,
            tol=tol,
            mask=mask,
            max_iterations=max_iterations,
            restarts=restarts,
            seed=seed,
            method=method,
            orthonormalize=orthonormalize,
        )

    def ik_all(
        self,
        T: ArrayLike,
        info: bool = False,
        limits: bool = True,
        free: Any = None,
        orthonormalize: bool = False,
        arm_angle: Any = None,
    ) -> np.ndarray | IKSolutions | IKBatch:
        """Every inverse-kinematics solution of the pose ``T``, analytically.

        The family is found from the chain's geometry at ``q = 0`` (axes ``h_i`` and points on
        them, ``fk(q) = e^{ξ_1 q_1} ⋯ e^{ξ_n q_n} fk(0)``) and ``T fk(0)⁻¹`` split into the
        canonical subproblems of IK-Geo: Cartesian, planar 2R/3R, SCARA, spherical-wrist 6R
        (PUMA, the Stanford arm: wrist centre from the first three joints, by SP5 when they
        have no special axes, then the wrist by SP4 and SP1) and 6R with three parallel axes 2,
        3, 4 (the UR family; SP6 when axes 5, 6 do not meet), each also with the wrist or the
        parallel axes at the base (solved on the reversed chain); up to 8 solutions. Arms with
        fewer than six joints are solved on the directions they control (:meth:`task`).

        ``T`` of shape (4, 4) gives an array (k, n) of the exact solutions (k = 0 out of
        reach). ``info=True`` gives an :class:`~robokin.ik_analytic.IKSolutions` (``.q``, ``.exact``,
        ``.free``, ``.family``, ``.off_task``): out of reach, it holds the least-squares nearest
        configurations, flagged ``exact=False``. ``T`` of shape (..., 4, 4) gives an
        :class:`~robokin.ik_analytic.IKBatch` (padded ``.q`` (..., K, n), ``.count``, ``.valid``,
        ``.exact``), solved in parallel with the GIL released. Revolute angles are wrapped to
        (−π, π] and shifted by ±2π into the joint limits where needed; solutions outside the
        limits are dropped unless ``limits=False``. Duplicates (singular poses) are merged.
        An arm without a closed form raises :class:`ModelError` (use :meth:`ik`).

        ``free={j: v}`` (a redundant arm, e.g. ``free={6: v}`` fixes the Panda's q7) locks
        joint ``j`` (0-based) at ``v`` (a number, or one per pose of a batch) and solves the
        other joints by the family of the locked chain (see :mod:`robokin.ik_free`); the
        solutions are full configurations with ``v`` in place ``j``. With ``limits``, a ``v``
        outside the joint's limits has no solution. ``orthonormalize`` and float32 poses as
        in :meth:`ik`.

        ``arm_angle=ψ`` (an SRS arm: the KUKA iiwa and LWR4, see :meth:`arm_angle`; a number
        or one per pose) gives every solution whose arm angle is ψ: up to 8 (two elbows, two
        shoulders, two wrists), family ``"SRS arm angle"``; a pose out of reach has none.
        A :class:`ModelError` on an arm that is not SRS, an :class:`InputError` where ψ is
        undefined at the pose (elbow straight, reference plane degenerate) or with both
        ``free`` and ``arm_angle``."""
        # Bound on each robot as its chain's own method (see Robot._bind_single_calls): the
        # binding takes this signature and hands free= and arm_angle= to _ik_all_redundant.
        return self._chain.ik_all(T, info, limits, free, orthonormalize, arm_angle)

    def ik_self_motion(
        self,
        T: ArrayLike,
        joint: int | None = None,
        n: int = 100,
        limits: bool = True,
        jump: float = 0.5,
        *,
        arm_angle: bool = False,
    ) -> Any:
        """The self-motion of a redundant arm at the pose ``T``: every :meth:`ik_all`
        solution with ``free={joint: v}`` for ``n`` values ``v`` evenly over the joint's
        limits (over [−π, π] without them), joined into continuous curves (neighbouring
        values' solutions within ``jump``, the largest joint change). A
        :class:`robokin.ik_free.SelfMotion` (``.values``, ``.branches`` each with ``.values``
        and ``.q``).

        ``arm_angle=True`` (an SRS arm, no ``joint``) sweeps the arm angle ψ instead: ``n``
        values evenly over [−π, π), ``.values`` and each branch's ``.values`` are ψ and
        ``.joint`` is None (see :func:`robokin.ik_arm_angle.self_motion`)."""
        if arm_angle:
            if joint is not None:
                raise InputError("give either a joint or arm_angle=True, not both")
            return ik_arm_angle.self_motion(self, T, n, limits, jump)
        if joint is None:
            raise InputError("ik_self_motion needs the free joint (0-based) or arm_angle=True")
        return ik_free.self_motion(self, T, joint, n, limits, jump)

    def arm_angle(self, q: ArrayLike, strict: bool = True) -> float | np.ndarray:
        """The arm angle ψ of an SRS arm (spherical shoulder, revolute elbow 4, spherical
        wrist: the KUKA iiwa and LWR4) at ``q`` (7,) → float, or (..., 7) → (...), in
        (−π, π]: the rotation, right-handed about the shoulder→wrist unit vector, taking the
        reference arm plane (shoulder, elbow, wrist points of the configuration with joint 3
        at ``q3°``, where axis 4 is parallel to axis 2: 0 on the KUKA arms, at the same
        shoulder–wrist vector and elbow angle) to the actual one (Shimizu et al., IEEE T-RO
        2008; the exact rule for the reference's two shoulder solutions in docs/ik.md).

        Where ψ is undefined (the elbow straight; the shoulder→wrist line along axis 1, where
        the reference plane is not defined) an :class:`InputError` naming the first such
        configuration, or NaN there with ``strict=False``. A :class:`ModelError` on an arm
        that is not SRS.

        >>> import numpy as np, robokin as rk
        >>> arm = rk.Robot.from_dh([rk.Revolute(d=0.36, alpha=-np.pi / 2),
        ...     rk.Revolute(alpha=np.pi / 2), rk.Revolute(d=0.42, alpha=np.pi / 2),
        ...     rk.Revolute(alpha=-np.pi / 2), rk.Revolute(d=0.4, alpha=-np.pi / 2),
        ...     rk.Revolute(alpha=np.pi / 2), rk.Revolute(d=0.126)])
        >>> abs(arm.arm_angle([0.0, 0.5, 0.0, 1.0, 0.0, 0.0, 0.0])) < 1e-12  # the reference
        True
        >>> round(arm.arm_angle([0.0, 0.5, 0.3, 1.0, 0.0, 0.0, 0.0]), 6)
        1.610325"""
        return ik_arm_angle.arm_angle(self, q, strict)

    def ik_family(self) -> str:
        """The analytic IK family of this arm (see :meth:`ik_all`); :class:`ModelError` if it
        has none."""
        return self._chain.ik_family()


def _ik_all_redundant(
    robot: Any,
    T: ArrayLike,
    info: bool,
    limits: bool,
    free: Any,
    orthonormalize: bool,
    arm_angle: Any,
) -> np.ndarray | IKSolutions | IKBatch:
    """:meth:`Robot.ik_all` with ``free`` or ``arm_angle`` given (the binding calls it for the
    robot bound to the chain): the locked joint's solve (:func:`robokin.ik_free.solve`) or the
    arm angle's (:func:`robokin.ik_arm_angle.solve`), on ``target_poses(T, orthonormalize)``.

    >>> import robokin as rk
    >>> panda = rk.models.load("panda")
    >>> q = [0.1, -0.5, 0.2, -2.0, 0.1, 1.6, 0.4]
    >>> sols = _ik_all_redundant(panda, panda.fk(q), False, True, {6: 0.4}, False, None)
    >>> bool((abs(sols - q).max(axis=1) < 1e-9).any())
    True"""
    if arm_angle is None:
        return ik_free.solve(robot, target_poses(T, orthonormalize), free, info, limits)
    if free is not None:
        raise InputError(
            "give either free={joint: value} or arm_angle=psi, not both: each fixes the "
            "one redundant degree of freedom"
        )
    T = target_poses(T, orthonormalize)
    # As ik_free.solve reads it: a list of poses is an array for the arm angle's solve too.
    T = np.asarray(T, dtype=float) if not isinstance(T, np.ndarray) else T
    return ik_arm_angle.solve(robot, T, arm_angle, info, limits)
