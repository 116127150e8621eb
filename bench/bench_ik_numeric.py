"""Side-by-side benchmark of numeric inverse kinematics on the UR5: robokin's ``robot.ik``
against roboticstoolbox-python's C++ ``ets.ik_LM`` and TRAC-IK (``pytracik``).

Each solver gets the poses of the same random configurations, computed by its own model's
forward kinematics (the three UR5 models differ in base and tool frames and, for RTB, in d1),
and is timed solving all of them one call at a time, in the same run, repeats interleaved.
A table of accuracy follows: success rate by the solver's own flag, the share of targets
reached to 1e-10, and the worst errors, all measured with the solver's own model.

    python bench/bench_ik_numeric.py            # 1,000 targets, 7 repeats: 2-3 minutes
    python bench/bench_ik_numeric.py --quick    # 200 targets, 3 repeats
    python bench/bench_ik_numeric.py --json out.json

See bench/README.md.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytracik
import roboticstoolbox as rtb
from bench import FULL, QUICK, Case, Goal, Group, environment, measure, print_group, report
from bench import urdf_path as ur5_urdf

import robokin as rk

TOL = 1e-10
TARGETS = {"full": 1_000, "quick": 200}
TRACIK_TIMEOUT = 0.005  # pytracik's default, seconds per solve


def pose_errors(reached: np.ndarray, target: np.ndarray) -> tuple[float, float]:
    """Position distance and rotation angle between two poses; the angle from
    ``atan2(‖vee(R − Rᵀ)‖ / 2, (tr R − 1) / 2)`` of ``R = R_reached R_targetᵀ``, accurate near
    0 (where ``acos`` of the trace loses half the digits)."""
    r = reached[:3, :3] @ target[:3, :3].T
    w = 0.5 * np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    angle = math.atan2(float(np.linalg.norm(w)), (np.trace(r) - 1) / 2)
    return float(np.linalg.norm(reached[:3, 3] - target[:3, 3])), angle


@dataclass
class Solver:
    """One row: how to solve one target (returns q or None) and its model's fk."""

    lib: str
    call: str
    solve: Callable[[int], np.ndarray | None]
    fk: Callable[[np.ndarray], np.ndarray]
    targets: np.ndarray
    note: str = ""


@dataclass
class Accuracy:
    success: float
    reached: float
    worst_position: float
    worst_orientation: float


def accuracy(s: Solver) -> Accuracy:
    """Success by the solver's flag; errors of its answers by its own model's fk."""
    ok = reached = 0
    worst = [0.0, 0.0]
    for k, target in enumerate(s.targets):
        q = s.solve(k)
        if q is None:
            continue
        ok += 1
        dp, dr = pose_errors(s.fk(q), target)
        worst = [max(worst[0], dp), max(worst[1], dr)]
        reached += dp <= TOL and dr <= TOL
    n = len(s.targets)
    return Accuracy(ok / n, reached / n, *worst)


def tracik_quaternion(r: np.ndarray) -> tuple[float, float, float, float]:
    """(qx, qy, qz, qw) of a rotation matrix (Shepperd's method), as TRAC-IK takes it."""
    t = np.trace(r)
    if t > 0:
        s = 2 * math.sqrt(1 + t)
        return ((r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, s / 4)
    i = int(np.argmax(np.diag(r)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2 * math.sqrt(1 + r[i, i] - r[j, j] - r[k, k])
    v = [0.0, 0.0, 0.0]
    v[i], v[j], v[k] = s / 4, (r[j, i] + r[i, j]) / s, (r[k, i] + r[i, k]) / s
    return v[0], v[1], v[2], (r[k, j] - r[j, k]) / s


def solvers(Q: np.ndarray) -> tuple[list[Solver], dict[str, float]]:
    """The rows, each with targets from its own model's fk of ``Q``, and frame checks."""
    robot = rk.models.load("ur5")
    ets = rtb.models.DH.UR5().ets()
    urdf = ur5_urdf().read_text(encoding="utf-8")
    tracs = {
        eps: pytracik.TRAC_IK(
            "base_link", "tool0", urdf, TRACIK_TIMEOUT, eps, pytracik.SolveType.Speed
        )
        for eps in (1e-5, TOL)
    }

    def trac_fk(q: np.ndarray) -> np.ndarray:
        return pytracik.fk(tracs[1e-5], np.asarray(q, dtype=float))

    T_rk = robot.fk(Q)
    T_rtb = ets.eval(Q)
    T_urdf = np.array([trac_fk(q) for q in Q])
    # The URDF base frame is the DH base turned half a turn about z.
    rz_pi = np.diag([-1.0, -1.0, 1.0, 1.0])
    checks = {
        "urdf_vs_rz_pi_robokin": float(np.abs(T_urdf - rz_pi @ T_rk).max()),
        "rtb_vs_robokin": float(np.abs(T_rtb - T_rk).max()),
    }
    quats = [tracik_quaternion(t[:3, :3]) for t in T_urdf]
    seed = np.zeros(6)  # the middle of the limits, robokin's start without q0

    def trac(eps: float) -> Callable[[int], np.ndarray | None]:
        solver = tracs[eps]

        def solve(k: int) -> np.ndarray | None:
            p, (qx, qy, qz, qw) = T_urdf[k, :3, 3], quats[k]
            r = pytracik.ik(solver, seed, p[0], p[1], p[2], qx, qy, qz, qw)
            return np.asarray(r[1:]) if r[0] >= 0 else None

        return solve

    def rk_solve(method: str) -> Callable[[int], np.ndarray | None]:
        def solve(k: int) -> np.ndarray | None:
            r = robot.ik(T_rk[k], method=method)
            return r.q if r.success else None

        return solve

    def lm(tol: float) -> Callable[[int], np.ndarray | None]:
        def solve(k: int) -> np.ndarray | None:
            r = ets.ik_LM(T_rtb[k], tol=tol)
            return r.q if r.success else None

        return solve

    rows = [
        Solver(
            "robokin",
            f'robot.ik(T, method="numeric"), tol={TOL:g}',
            rk_solve("numeric"),
            robot.fk,
            T_rk,
            "Levenberg-Marquardt",
        ),
        Solver(
            "robokin",
            "robot.ik(T)",
            rk_solve("auto"),
            robot.fk,
            T_rk,
            "default: the closed-form solution nearest q0",
        ),
        Solver(
            "RTB",
            "ets.ik_LM(T)",
            lm(1e-6),
            ets.eval,
            T_rtb,
            "C++; default tol=1e-6 on E = ½ eᵀWe",
        ),
        Solver(
            "RTB",
            "ets.ik_LM(T, tol=1e-20)",
            lm(1e-20),
            ets.eval,
            T_rtb,
            "E ≤ 1e-20: |e| ≈ 1.4e-10",
        ),
        Solver(
            "TRAC-IK",
            "pytracik.ik(..), eps=1e-5",
            trac(1e-5),
            trac_fk,
            T_urdf,
            f"C++ (KDL + NLopt), default eps, timeout {TRACIK_TIMEOUT * 1e3:g} ms",
        ),
        Solver(
            "TRAC-IK",
            f"pytracik.ik(..), eps={TOL:g}",
            trac(TOL),
            trac_fk,
            T_urdf,
            f"timeout {TRACIK_TIMEOUT * 1e3:g} ms",
        ),
    ]
    return rows, checks


def loop(solve: Callable[[int], Any], count: int) -> None:
    for k in range(count):
        solve(k)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="200 targets, 3 short repeats")
    parser.add_argument("--json", metavar="FILE", type=Path, help="also write the numbers here")
    args = parser.parse_args(argv)
    settings = QUICK if args.quick else FULL
    count = TARGETS[settings.name]

    env = environment()
    env["pytracik"] = importlib.metadata.version("pytracik")
    print(f"robokin numeric IK benchmark, UR5 ({settings.name} mode, {count:,} targets)")
    print(f"python {env['python']} on {env['platform']}, {env['cpu']}")
    print(f"CPUs: {env['cpu_count']} ({env['cpus_usable']} usable by this process)")
    print(
        f"numpy {env['numpy']}, roboticstoolbox {env['roboticstoolbox']}, pytracik "
        f"{env['pytracik']}, example-robot-data {env['example_robot_data']}, robokin "
        f"{env['robokin']}"
    )
    Q = rk.models.load("ur5").random_q(count, rng=np.random.default_rng(2025))
    rows, checks = solvers(Q)
    print(
        "targets: the poses of the same random q, each by its solver's own model: robokin's "
        "DH UR5, RTB's DH UR5 (d1 = 0.089459, UR's is 0.089159; max |T_rtb - T_robokin| "
        f"{checks['rtb_vs_robokin']:.1e}), example-robot-data's URDF (base turned by pi about "
        f"z: max |T_urdf - Rz(pi) T_robokin| {checks['urdf_vs_rz_pi_robokin']:.1e})"
    )

    first = rows[0]
    batch_env = {"ik": rk.models.load("ur5").ik, "T": first.targets, "m": "numeric"}
    group = Group(
        f"numeric IK, UR5, {count:,} targets (time to solve all of them)",
        [
            Case(r.lib, r.call, "loop(s, n)", {"loop": loop, "s": r.solve, "n": count}, note=r.note)
            for r in rows
        ]
        + [
            Case(
                "robokin",
                f'robot.ik(T_all, method="numeric"), tol={TOL:g}',
                "ik(T, method=m)",
                batch_env,
                note="one call, parallel, GIL released",
            )
        ],
        count,
    )
    measure(group, settings)
    print_group(group)

    print("\naccuracy (errors by each solver's own model; 'reached' = both errors <= 1e-10)")
    width = max(len(r.call) for r in rows)
    print(
        f"  {'library':<8} {'call':<{width}} {'success':>8} {'reached':>8} {'worst pos':>10} {'worst ori':>10}"
    )
    acc = {}
    for r in rows:
        a = accuracy(r)
        acc[f"{r.lib}: {r.call}"] = a.__dict__
        print(
            f"  {r.lib:<8} {r.call:<{width}} {a.success:>8.1%} {a.reached:>8.1%} "
            f"{a.worst_position:>10.1e} {a.worst_orientation:>10.1e}"
        )

    mine = accuracy(first)
    lm_case = group.cases[2]  # after robokin's numeric and default rows
    goals = [Goal("robokin numeric ik at most a quarter of ik_LM's time", group, [lm_case], 4.0)]
    print("\ngoals")
    for goal in goals:
        ((median, best),) = goal.ratios()
        print(
            f"  {'PASS' if goal.passed() else 'MISS'}  {goal.text}  ({best:.2f}x min, {median:.2f}x median)"
        )
    for text, passed in (
        (f"robokin reaches {TOL:g} on every success", mine.reached == mine.success),
        ("robokin succeeds on >= 99.9 % of the targets", mine.success >= 0.999),
    ):
        print(f"  {'PASS' if passed else 'MISS'}  {text}")

    if args.json:
        data = report(settings, env, {"frames": checks}, [group], goals)
        data["accuracy"] = acc
        args.json.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
        print(f"\nwrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
