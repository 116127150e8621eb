"""The goal table of ``bench/`` (issue 16) without timing: each row must set robokin against
the peer its goal names (a Python loop over Pinocchio for the batches, never robokin's own
``out=`` call), and a row's ratio and verdict must follow from the samples it is given."""

import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

BENCH = Path(__file__).resolve().parents[1] / "bench"


def _goal_table():
    """``bench/goal_table.py`` and ``bench/bench.py`` (imported here: they need the oracles)."""
    if str(BENCH) not in sys.path:
        sys.path.insert(0, str(BENCH))
    import bench
    import goal_table

    return bench, goal_table


def _rows():
    """The goal rows ``goal_groups`` builds over a few states of the bench's UR5."""
    bench, goal_table = _goal_table()
    from reference import pinocchio_from_dh

    robot = bench.ur5()
    subjects = SimpleNamespace(
        robot=robot, pins={"DH": bench.PinModel.of(*pinocchio_from_dh(robot))}
    )
    rng = np.random.default_rng(7)
    Q = robot.random_q(8, rng=rng)
    QD, QDD = rng.uniform(-1, 1, (2, 8, robot.n))
    _, _, rows = goal_table.goal_groups(subjects, Q, QD, QDD, "quick")
    return {r.operation: r for r in rows}


@pytest.mark.oracle("pinocchio", "roboticstoolbox", "eaik")
def test_dynamics_batch_rows_time_robokin_against_the_pinocchio_loop():
    rows = _rows()
    for key, loop in (("RNEA", "loop: rnea"), ("CRBA", "loop: crba")):
        row = rows[f"{key}, batch of 100,000"]
        peer = row.goal.references[0]
        assert (peer.lib, peer.call) == ("Pinocchio DH", loop)
        assert row.goal.group.cases[0].lib == "robokin"
        assert row.speedup


@pytest.mark.oracle("pinocchio", "roboticstoolbox", "eaik")
def test_every_row_has_a_peer_of_another_library_in_its_group():
    for name, row in _rows().items():
        peer = row.goal.references[0]
        assert peer.lib != "robokin", name
        assert any(peer is c for c in row.goal.group.cases), name


@pytest.mark.oracle("pinocchio", "roboticstoolbox", "eaik")
def test_a_batch_row_passes_on_its_min_ratio():
    """robokin 1 (min) / 3 (median), the loop 24 / 30: 24x faster by the min, 10x by the
    median; the goal 20x holds on the min, and not at 25x."""
    bench, goal_table = _goal_table()
    me = bench.Case("robokin", "mine", "pass", {}, samples=[1.0, 3.0, 5.0])
    peer = bench.Case("Pinocchio DH", "loop", "pass", {}, samples=[24.0, 30.0, 40.0])
    group = bench.Group("batch", [me, peer], 3)
    row = goal_table.GoalRow.of("batch", group, peer, 1 / 20, speedup=True)
    assert row.ratios() == pytest.approx((1 / 24, 3 / 30))
    assert row.passed()
    assert not goal_table.GoalRow.of("batch", group, peer, 1 / 25, speedup=True).passed()


def _gone(pid: int) -> bool:
    """True once process ``pid`` has exited (a zombie not yet reaped counts as exited)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] == "Z"
    except FileNotFoundError:
        return True


def _wait_gone(pid: int, seconds: float = 10.0) -> bool:
    import time

    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if _gone(pid):
            return True
        time.sleep(0.05)
    return _gone(pid)


# The spinners of ``--stress``, started by a benchmark process of their own (so that none is left
# in the test session): they run while it does, and stop when it exits or is killed.
_STRESSED = """
import sys, time
sys.path.insert(0, {bench!r})
import bench
args, settings = bench.command_line("doc", ["--quick", "--stress", "2"])
print(settings.stress, *[p.pid for p in bench.STRESS_PROCS], flush=True)
time.sleep(60)
"""


@pytest.mark.oracle("pinocchio", "roboticstoolbox")
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
@pytest.mark.parametrize("how", ["exit", "kill"])
def test_stress_spinners_run_beside_the_benchmark_and_stop_with_it(how):
    import os
    import signal
    import subprocess

    code = _STRESSED.format(bench=str(BENCH))
    if how == "exit":
        code = code.replace("time.sleep(60)", "time.sleep(0.5)")
    run = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    count, *pids = map(int, run.stdout.readline().split())
    assert count == 2 and len(pids) == 2
    assert not any(_gone(p) for p in pids)
    if how == "kill":
        os.kill(run.pid, signal.SIGKILL)
    run.wait(timeout=30)
    assert all(_wait_gone(p) for p in pids)


@pytest.mark.oracle("pinocchio", "roboticstoolbox")
def test_stress_takes_a_count():
    bench, _ = _goal_table()
    with pytest.raises(SystemExit):
        bench.command_line("doc", ["--stress", "-1"])
