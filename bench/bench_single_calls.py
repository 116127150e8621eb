"""Where a single call's time goes: each public single call of the UR5 with inertias
(``bench.ur5()``) next to the PyO3 method under it and the peer's call, in one process.

Run ``python bench/bench_single_calls.py`` (about 20 s). Each statement runs 2,000 times (500
for the IK calls) per repeat, 7 repeats interleaved over the statements, garbage collection
off; the table gives the min and the median per call and each min over the first row of its
block. A ``Robot`` binds its chain's ``fk``, ``jacobian``, dynamics and ``ik`` on the instance
(``Robot._bind_single_calls``), so ``robot.fk`` and ``robot._chain.fk`` are one method: their
difference is the attribute lookup of the statement. ``ik_all`` keeps a Python frame (for
``free=``): the difference of its two rows is that frame. ``robot.jacobian(a list)`` is the
same call with ``q`` as a list of floats (read without numpy's conversion).
"""

from __future__ import annotations

import gc
import statistics
import timeit
from collections.abc import Callable

import pinocchio as pin
from bench import ur5  # bench.py puts tests/ on the path
from bench_dynamics import Q_CALL, QD_CALL, QDD_CALL
from bench_ik_analytic import hp, peer_pose
from eaik.IK_HP import HPRobot
from reference import pinocchio_from_dh

REPEATS = 7


def blocks() -> list[list[tuple[str, Callable[[], object], int]]]:
    """The statements, in blocks: robokin's public call first, then what it is compared with."""
    robot = ur5()
    chain = robot._chain
    q, qd, qdd = Q_CALL.copy(), QD_CALL.copy(), QDD_CALL.copy()
    T = robot.fk(q)
    axes, offsets, r0 = hp(robot)
    eaik, te = HPRobot(axes, offsets), peer_pose(T, r0)
    model, fid = pinocchio_from_dh(robot)
    data = model.createData()
    g = (0.0, 0.0, -9.81)
    q_list = q.tolist()
    many, few = 2000, 500

    def pin_fk():
        pin.framesForwardKinematics(model, data, q)
        return data.oMf[fid].homogeneous

    return [
        [
            ("robot.fk(q)", lambda: robot.fk(q), many),
            ("robot._chain.fk(q)", lambda: chain.fk(q), many),
            ("Pinocchio framesForwardKinematics + oMf", pin_fk, many),
        ],
        [
            ("robot.jacobian(q)", lambda: robot.jacobian(q), many),
            ("robot._chain.jacobian(q, 'base')", lambda: chain.jacobian(q, "base"), many),
            ("robot.jacobian(a list)", lambda: robot.jacobian(q_list), many),
            (
                "Pinocchio computeFrameJacobian",
                lambda: pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED),
                many,
            ),
        ],
        [
            ("robot.inverse_dynamics(q, qd, qdd)", lambda: robot.inverse_dynamics(q, qd, qdd), many),
            ("robot._chain.inverse_dynamics(.., g)", lambda: chain.inverse_dynamics(q, qd, qdd, g), many),
            ("Pinocchio rnea", lambda: pin.rnea(model, data, q, qd, qdd), many),
        ],
        [
            ("robot.mass_matrix(q)", lambda: robot.mass_matrix(q), many),
            ("Pinocchio crba", lambda: pin.crba(model, data, q), many),
        ],
        [
            ("robot.forward_dynamics(q, qd, tau)", lambda: robot.forward_dynamics(q, qd, qdd), many),
            ("Pinocchio aba", lambda: pin.aba(model, data, q, qd, qdd), many),
        ],
        [
            ("robot.ik_all(T)", lambda: robot.ik_all(T), few),
            ("robot._chain.ik_all(T)", lambda: chain.ik_all(T), few),
            ("robot.ik_all(T, info=True)", lambda: robot.ik_all(T, info=True), few),
            ("robot.ik(T)", lambda: robot.ik(T), few),
            ("robot.ik(T, method='numeric')", lambda: robot.ik(T, method="numeric"), few),
            ("EAIK IK(T)", lambda: eaik.IK(te), few),
        ],
        [("lambda: None (the statement's own cost)", lambda: None, many)],
    ]  # fmt: skip


def main() -> None:
    groups = blocks()
    samples: dict[str, list[float]] = {name: [] for b in groups for name, _, _ in b}
    gc.disable()
    try:
        for _ in range(REPEATS):
            for b in groups:
                for name, f, number in b:
                    samples[name].append(timeit.Timer(f).timeit(number) / number)
    finally:
        gc.enable()
    print(f"single calls, UR5 with inertias: min and median of {REPEATS} repeats, per call")
    print(f"  {'call':<44} {'min':>9} {'median':>9}  min / first row")
    for b in groups:
        first = min(samples[b[0][0]])
        for name, _, _ in b:
            best, median = min(samples[name]), statistics.median(samples[name])
            print(f"  {name:<44} {best * 1e9:>7.0f} ns {median * 1e9:>7.0f} ns  {best / first:.3f}")
        print()


if __name__ == "__main__":
    main()
