"""One IK call of the zoo's UR5 in a loop, for callgrind: the instructions of one call are the
difference of two runs (3,000 and 1,000 calls) divided by 2,000, so start-up and the first
call's setup cancel. No timing here (bench_single_calls.py times the same calls).

    export PYTHONHASHSEED=0 OPENBLAS_NUM_THREADS=1  # no hash or BLAS-thread noise
    valgrind --tool=callgrind python bench/ik_call_loop.py ik_all 1000   # and 3000
    # the PyO3 method alone: --toggle-collect='*__pymethod_ik_all__*' (or '*__pymethod_ik__*')

Modes: ``chain`` (``robot._chain.ik_all(T)``), ``ik_all``, ``info`` (``info=True``), ``ik``
(the default, closed form), ``numeric0`` (``method="numeric"`` at a pose the default start,
the middle of the limits, already reaches: zero iterations, the call's overhead and the
search's setup), ``numeric0q`` (the same with ``q0`` given at the target's configuration).
"""

from __future__ import annotations

import sys
from collections.abc import Callable

import numpy as np

import robokin as rk


def calls() -> dict[str, Callable[[], object]]:
    """The statements by mode, on the UR5 at one fixed configuration."""
    robot = rk.models.load("ur5")
    chain = robot._chain
    q = np.array([0.3, -1.0, 1.2, 0.4, 0.8, -0.5])
    T = robot.fk(q)
    T0 = robot.fk(robot.qlim.mean(axis=1))
    return {
        "chain": lambda: chain.ik_all(T),
        "ik_all": lambda: robot.ik_all(T),
        "info": lambda: robot.ik_all(T, info=True),
        "ik": lambda: robot.ik(T),
        "numeric0": lambda: robot.ik(T0, method="numeric"),
        "numeric0q": lambda: robot.ik(T, q, method="numeric"),
    }


def main() -> None:
    mode, n = sys.argv[1], int(sys.argv[2])
    f = calls()[mode]
    f()  # the first call's setup (the solver, the pool) outside the counted loop
    for _ in range(n):
        f()


if __name__ == "__main__":
    main()
