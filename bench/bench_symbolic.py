"""Symbolic Jacobians: robokin against the Robotics Toolbox for Python, side by side.

    python bench/bench_symbolic.py [--quick] [--json FILE]

For each arm: robokin's ``robot.symbolic().jacobian()`` (built from scratch, sympy's cache
cleared) against RTB's ``jacob0`` on sympy symbols followed by ``sympy.simplify`` of every
entry, which is what it takes there to reach a readable form. Also reported: whether the
result holds Float atoms (RTB's ``1.0*l1``), and RTB's time without simplification. Times are
the best of a few runs; the ratio is RTB's time over robokin's (> 1: robokin is faster).
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable
from typing import Any

import roboticstoolbox as rtb
import sympy as sp
from sympy.core.cache import clear_cache

import robokin as rk

l1, l2 = sp.symbols("l1 l2", real=True)


def rtb_arm(name: str) -> tuple[rtb.DHRobot, list[sp.Symbol]]:
    """The same arm in RTB, with the same symbols (lengths symbolic where robokin's are)."""
    if name == "planar_2r":
        links = [rtb.RevoluteDH(a=l1), rtb.RevoluteDH(a=l2)]
    elif name == "stanford_rrpr":
        links = [
            rtb.RevoluteDH(a=l1),
            rtb.RevoluteDH(a=l2, alpha=sp.pi / 2),
            rtb.PrismaticDH(),
            rtb.RevoluteDH(),
        ]
    elif name == "scara":
        links = [rtb.RevoluteDH(a=l1), rtb.RevoluteDH(a=l2, alpha=sp.pi), rtb.PrismaticDH()]
        links.append(rtb.RevoluteDH())
    else:
        robot = rk.models.load(name)
        links = []
        for link in robot.links:
            a, alpha, d = (rk.symbolic.exact.exact(x) for x in (link.a, link.alpha, link.d))
            links.append(rtb.RevoluteDH(a=a, alpha=alpha, d=d, offset=link.offset))
    robot = rtb.DHRobot(links)
    return robot, list(sp.symbols(f"q1:{robot.n + 1}", real=True))


def best(f: Callable[[], Any], repeat: int) -> tuple[float, Any]:
    times, out = [], None
    for _ in range(repeat):
        clear_cache()
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    return min(times), out


def run(name: str, repeat: int, with_rtb_simplify: bool) -> dict[str, Any]:
    robot = rk.models.load(name)

    def ours() -> sp.Matrix:
        return rk.symbolic.SymbolicRobot.from_robot(robot).jacobian()

    t_rk, J = best(ours, repeat)
    arm, q = rtb_arm(name)
    t_raw, _ = best(lambda: sp.Matrix(arm.jacob0(q)), repeat)
    row: dict[str, Any] = {
        "arm": name,
        "robokin_s": t_rk,
        "robokin_floats": bool(J.atoms(sp.Float)),
        "rtb_jacob0_s": t_raw,
    }
    if with_rtb_simplify:
        t_simp, Js = best(lambda: sp.Matrix(arm.jacob0(q)).applyfunc(sp.simplify), 1)
        row.update(
            rtb_simplified_s=t_simp,
            rtb_floats=bool(Js.atoms(sp.Float)),
            ratio=t_simp / t_rk,
        )
    return row


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="one run each, the small arms only")
    p.add_argument("--json", help="also write the results to this file")
    args = p.parse_args(argv)
    repeat = 1 if args.quick else 3
    arms = ["planar_2r", "stanford_rrpr", "scara"]
    rows = [run(a, repeat, True) for a in arms]
    if not args.quick:
        # RTB's simplify of a 6R Jacobian takes many minutes: its raw jacob0 is timed only.
        rows += [run(a, 1, False) for a in ("puma560", "ur5")]
    print(f"{'arm':<15}{'robokin':>10}{'floats':>8}{'RTB+simplify':>14}{'floats':>8}"
          f"{'ratio':>8}{'RTB raw':>10}")  # fmt: skip
    for r in rows:
        simp = f"{r['rtb_simplified_s']:.2f} s" if "ratio" in r else "-"
        ratio = f"{r['ratio']:.1f}x" if "ratio" in r else "-"
        rtb_f = ("yes" if r["rtb_floats"] else "no") if "ratio" in r else "-"
        print(
            f"{r['arm']:<15}{r['robokin_s']:>8.2f} s{'yes' if r['robokin_floats'] else 'no':>8}"
            f"{simp:>14}{rtb_f:>8}{ratio:>8}{r['rtb_jacob0_s']:>8.2f} s"
        )
    goal = next(r for r in rows if r["arm"] == "stanford_rrpr")
    print(f"goal: Stanford RRPR Jacobian simplified in under 1 s: {goal['robokin_s']:.2f} s ->",
          "PASS" if goal["robokin_s"] < 1 else "FAIL")  # fmt: skip
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
