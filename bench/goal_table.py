"""The goal table of issue 16: every per-call, batch and IK goal, measured in one run.

``bench.py`` times its own groups (fk and Jacobian against Pinocchio and RTB, per call and over
a batch), then the groups built here, then prints :func:`print_goal_table`: one row per goal with
robokin's time over the peer's (min and median of interleaved repeats), PASS or MISS (judged on
the min ratio, as every goal of ``bench/``), and the machine's load average at the start and at
the end of the run.

The model is one UR5-class arm with inertias in every library: ``bench.ur5()`` (the zoo's UR5
with ball inertias), Pinocchio's model of its DH rows and inertias, EAIK's ``HPRobot`` of its
axes and offsets. RTB's ``ik_LM`` solves on RTB's own UR5 (d1 differs by 0.3 mm; each solver
gets the poses of the same configurations by its own model's fk, as in
``bench_ik_numeric.py``). The measurement code is the other scripts': ``bench.measure``,
``bench_dynamics.call_groups``/``batch_groups``, ``bench_ik_analytic.hp``/``peer_pose``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import roboticstoolbox as rtb
from bench import BATCH, Case, Goal, Group, Subjects
from bench_dynamics import batch_groups as dynamics_batch_groups
from bench_dynamics import call_groups as dynamics_call_groups
from bench_ik_analytic import hp, peer_pose
from eaik.IK_HP import HPRobot

#: poses the numeric searches solve, one call each, per repeat
IK_TARGETS = {"full": 200, "quick": 50}
#: the seed of bench_ik_numeric.py's configurations
IK_SEED = 2025
#: RTB's ik_LM stops at E = ½ eᵀe ≤ tol: 1e-20 is an error of about 1.4e-10, robokin's 1e-10
LM_TOL = 1e-20


@dataclass
class GoalRow:
    """One line of the table: ``goal`` holds robokin's case first and the peer's; ``limit``
    bounds robokin's time over the peer's (a batch goal "≥ 20x faster" is a limit of 1/20)."""

    operation: str
    goal: Goal
    limit: float
    speedup: bool = False

    @classmethod
    def of(cls, operation: str, group: Group, peer: Case, limit: float, speedup: bool = False):
        return cls(operation, Goal(operation, group, [peer], 1.0 / limit), limit, speedup)

    def ratios(self) -> tuple[float, float]:
        """robokin's time over the peer's: (min, median)."""
        ((median, best),) = self.goal.ratios()
        return 1.0 / best, 1.0 / median

    def passed(self) -> bool:
        return self.ratios()[0] <= self.limit

    def as_dict(self) -> dict[str, Any]:
        best, median = self.ratios()
        return {
            "operation": self.operation,
            "peer": self.goal.references[0].call,
            "limit_robokin_over_peer": self.limit,
            "min": best,
            "median": median,
            "passed": self.passed(),
        }


def _find(groups: list[Group], title_start: str) -> Group:
    return next(g for g in groups if g.title.startswith(title_start))


def pin_dh(group: Group) -> Case:
    """The group's Pinocchio DH case: the peer of its goal. Chosen by library, not position:
    the dynamics batch groups hold robokin twice (the plain call and ``out=O``) before it."""
    return next(c for c in group.cases if c.lib == "Pinocchio DH")


def ik_loop(solve: Callable[[Any], Any], targets: np.ndarray) -> None:
    """``solve(T)`` for each target pose, one call each."""
    for t in targets:
        solve(t)


def ik_groups(s: Subjects, Q: np.ndarray, count: int) -> tuple[list[Group], list[GoalRow]]:
    """``ik_all`` and the default ``robot.ik`` per call against EAIK's ``IK``, and the numeric
    ``robot.ik`` against RTB's ``ik_LM`` over ``count`` targets."""
    robot = s.robot
    axes, offsets, r0 = hp(robot)
    eaik = HPRobot(axes, offsets)
    t = robot.fk(Q[0])
    te = peer_pose(t, r0)
    eaik_case = Case("EAIK", "robot.IK(T)", "ik(t)", {"ik": eaik.IK, "t": te})
    ik_all = Group(
        "goal table: analytic IK, one call",
        [
            Case("robokin", "robot.ik_all(T)", "ik(t)", {"ik": robot.ik_all, "t": t}),
            eaik_case,
            Case(
                "robokin",
                "robot.ik_all(T, info=True)",
                "ik(t, info=True)",
                {"ik": robot.ik_all, "t": t},
                note="every solution with its flags: an IKSolutions built in Rust; no goal",
            ),
            Case(
                "robokin",
                "robot._chain.ik_all(T)",
                "ik(t)",
                {"ik": robot._chain.ik_all, "t": t},
                note="the PyO3 method, bound on the robot as robot.ik_all",
            ),
        ],
    )
    default = Group(
        "goal table: default robot.ik, one call (the closed-form solution nearest q0)",
        [Case("robokin", "robot.ik(T)", "ik(t)", {"ik": robot.ik, "t": t}), eaik_case],
    )
    # The targets of bench_ik_numeric.py (its seed), the first `count` of them.
    Q_ik = robot.random_q(count, rng=np.random.default_rng(IK_SEED))
    targets = robot.fk(Q_ik)
    ets = rtb.models.DH.UR5().ets()
    rtb_targets = ets.eval(Q_ik)
    numeric = Group(
        f"goal table: numeric IK at 1e-10, {count} targets, one call each",
        [
            Case(
                "robokin",
                'loop: robot.ik(T, method="numeric")',
                "run(lambda t: ik(t, method='numeric'), T)",
                {"run": ik_loop, "ik": robot.ik, "T": targets},
                note="tol 1e-10 on both error norms",
            ),
            Case(
                "RTB",
                f"loop: ets.ik_LM(T, tol={LM_TOL:g})",
                f"run(lambda t: lm(t, tol={LM_TOL!r}), T)",
                {"run": ik_loop, "lm": ets.ik_LM, "T": rtb_targets},
                note="RTB's UR5; E <= 1e-20: |e| about 1.4e-10",
            ),
        ],
        count,
    )
    rows = [
        GoalRow.of("ik_all, one call", ik_all, eaik_case, 0.35),
        GoalRow.of('robot.ik, method="numeric"', numeric, numeric.cases[1], 0.1),
        GoalRow.of("robot.ik default (closed form)", default, eaik_case, 1.0),
    ]
    return [ik_all, numeric, default], rows


def goal_groups(
    s: Subjects, Q: np.ndarray, QD: np.ndarray, QDD: np.ndarray, mode: str
) -> tuple[list[Group], list[Group], list[GoalRow]]:
    """The groups bench.py does not time itself, with their goal rows: the per-call ones
    (dynamics, IK), timed before any batch, and the dynamics batches."""
    p = s.pins["DH"]
    dyn_call, _ = dynamics_call_groups(s.robot, p, keys=("rnea", "crba", "aba"))
    dyn_batch, _ = dynamics_batch_groups(s.robot, p, Q, QD, QDD, keys=("rnea", "crba"))
    ik, ik_rows = ik_groups(s, Q, IK_TARGETS[mode])
    rows = [
        *(
            GoalRow.of(f"{key}, one call", g, pin_dh(g), limit)
            for key, g, limit in zip(
                ("RNEA", "CRBA", "forward dynamics (ABA)"), dyn_call, (0.75, 0.75, 0.6), strict=True
            )
        ),
        *(
            GoalRow.of(f"{key}, batch of {BATCH:,}", g, pin_dh(g), 1 / 20, speedup=True)
            for key, g in zip(("RNEA", "CRBA"), dyn_batch, strict=True)
        ),
        *ik_rows,
    ]
    return dyn_call + ik, dyn_batch, rows


def kinematics_rows(groups: list[Group]) -> list[GoalRow]:
    """The fk and Jacobian rows over bench.py's own groups (their Pinocchio DH case)."""
    fk, jac = _find(groups, "forward kinematics, one"), _find(groups, "Jacobian, one")
    fkb, jacb = _find(groups, "forward kinematics, batch"), _find(groups, "Jacobian, batch")
    return [
        GoalRow.of("fk, one call", fk, pin_dh(fk), 0.2),
        GoalRow.of("Jacobian, one call", jac, pin_dh(jac), 0.3),
        GoalRow.of(f"fk, batch of {BATCH:,}", fkb, pin_dh(fkb), 1 / 20, speedup=True),
        GoalRow.of(f"Jacobian, batch of {BATCH:,}", jacb, pin_dh(jacb), 1 / 20, speedup=True),
    ]


def print_goal_table(
    rows: list[GoalRow],
    load_start: tuple[float, ...],
    load_end: tuple[float, ...],
    stress: int = 0,
) -> None:
    """The table: robokin's time / the peer's, min and median, the goal, PASS or MISS;
    ``stress`` the spinning processes the run was made beside (``--stress``)."""

    def load(avg: tuple[float, ...]) -> str:
        return " / ".join(f"{x:.2f}" for x in avg)

    print("\ngoal table (issue 16): robokin's time / the peer's; PASS when the min ratio holds")
    print(f"  load average (1, 5, 15 min): start {load(load_start)}, end {load(load_end)}")
    if stress:
        print(f"  made beside {stress} spinning processes (--stress {stress})")
    width = max(len(r.operation) for r in rows)
    peer_width = max(len(r.goal.references[0].call) for r in rows)
    print(f"  {'operation':<{width}}  {'peer':<{peer_width}}  {'min':>7} {'median':>7}  goal")
    for r in rows:
        best, median = r.ratios()
        if r.speedup:
            goal = f">= {1 / r.limit:g}x faster"
            cells = f"{1 / best:>6.1f}x {1 / median:>6.1f}x"
        else:
            goal = f"<= {r.limit:g}x"
            cells = f"{best:>6.3f}x {median:>6.3f}x"
        peer = r.goal.references[0].call
        verdict = "PASS" if r.passed() else "MISS"
        print(f"  {r.operation:<{width}}  {peer:<{peer_width}}  {cells}  {goal:<16} {verdict}")
    print("  (batch rows: the peer's time / robokin's, a Python loop over Pinocchio)")
