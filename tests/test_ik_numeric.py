"""Numeric inverse kinematics, ``robot.ik``: random DH arms (6R, 7R) and the Panda reach poses of
random configurations (checked with the numpy reference forward kinematics of
tests/reference.py, not robokin's), limits hold, masks, redundancy, singular and unreachable
targets, batches, bad input and the ``robokin ik`` command."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import dh_modified, dh_standard, rot_x, rot_z, trans

import robokin as rk
from robokin.cli import main

TOL = 1e-10


def random_arm(rng: np.random.Generator, n: int, qlim: float | None = None) -> rk.Robot:
    """A revolute standard-DH arm with random lengths, offsets and twists."""
    links = [
        rk.Revolute(
            d=rng.uniform(-0.5, 0.5),
            a=rng.uniform(-0.5, 0.5),
            alpha=rng.uniform(-math.pi, math.pi),
            offset=rng.uniform(-math.pi, math.pi),
            qlim=None if qlim is None else (-qlim, qlim),
        )
        for _ in range(n)
    ]
    return rk.Robot.from_dh(links)


def reference_fk(robot: rk.Robot, q: np.ndarray) -> np.ndarray:
    """``base · A_1 ⋯ A_n · tool`` from the DH rows, by the textbook matrices."""
    t = robot.base.copy()
    k = 0
    for link in robot.links:
        kind, theta, d, a, alpha = link.row()
        if kind == "R":
            theta += q[k]
        elif kind == "P":
            d += q[k]
        k += kind != "fixed"
        if robot.convention == "modified":
            t = t @ dh_modified(a, alpha, theta, d)
        else:
            t = t @ dh_standard(theta, d, a, alpha)
    return t @ robot.tool


def pose_distance(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """Position distance and rotation angle between two poses."""
    r = a[:3, :3] @ b[:3, :3].T
    angle = math.acos(max(-1.0, min(1.0, (np.trace(r) - 1) / 2)))
    return float(np.linalg.norm(a[:3, 3] - b[:3, 3])), angle


def check_solutions(robot: rk.Robot, T: np.ndarray, res: rk.IKResult) -> None:
    """Every success reaches its target to TOL by the reference fk, and reports that error."""
    for k in np.flatnonzero(res.success):
        dp, dr = pose_distance(reference_fk(robot, res.q[k]), T[k])
        # acos loses half the digits near 0: the angle is good to ~1e-8 only, so it is
        # compared with the reported error loosely and the rotation matrix tightly.
        assert dp <= TOL * (1 + 1e-6), (k, dp)
        assert dr <= 1e-7, (k, dr)
        assert res.error[k, 0] <= TOL and res.error[k, 1] <= TOL
        assert abs(res.error[k, 0] - dp) <= 1e-14
        r = reference_fk(robot, res.q[k])[:3, :3] @ T[k, :3, :3].T
        assert np.abs(r - np.eye(3)).max() <= 2 * TOL


@pytest.mark.parametrize("n", [6, 7])
def test_random_arms_reach_poses_of_random_configurations(n):
    # 10 random arms x 100 poses: 1000 solves per family, so 99.9 % means at most one miss.
    rng = np.random.default_rng(100 + n)
    ok = total = 0
    for _ in range(10):
        robot = random_arm(rng, n)
        T = robot.fk(robot.random_q(100, rng=rng))
        res = robot.ik(T)
        check_solutions(robot, T, res)
        assert np.all(np.abs(res.q) <= math.pi)  # unlimited revolute joints come wrapped
        ok += int(np.count_nonzero(res.success))
        total += len(T)
    assert ok >= 0.999 * total, f"{ok} of {total}"


def test_panda_reaches_poses_within_its_limits():
    panda = rk.models.load("panda")
    Q = panda.random_q(1000, rng=7)
    T = panda.fk(Q)
    res = panda.ik(T)
    assert np.count_nonzero(res.success) >= 999
    check_solutions(panda, T, res)
    assert np.all(panda.within_limits(res.q))


@settings(max_examples=25, deadline=None)
@given(n=st.integers(6, 7), seed=st.integers(0, 2**32 - 1))
def test_property_fk_of_ik_is_the_target(n, seed):
    rng = np.random.default_rng(seed)
    robot = random_arm(rng, n)
    T = robot.fk(robot.random_q(rng=rng))
    res = robot.ik(T, seed=seed)
    assert res.success and res.status == "converged"
    dp, _ = pose_distance(reference_fk(robot, res.q), T)
    assert dp <= TOL * (1 + 1e-6)
    assert np.abs(robot.fk(res.q) - T).max() <= 2 * TOL


def test_limits_hold_for_every_answer_solved_or_not():
    rng = np.random.default_rng(3)
    robot = random_arm(rng, 6, qlim=1.5)
    T = robot.fk(robot.random_q(200, rng=rng))
    T[:20, :3, 3] += 5.0  # out of reach
    res = robot.ik(T, restarts=5)
    assert np.all(robot.within_limits(res.q))
    assert not np.any(res.success[:20])
    assert np.all(res.status[:20] == "unreachable")
    check_solutions(robot, T, res)


def test_singular_targets_converge():
    ur5 = rk.models.load("ur5")
    stretched = ur5.fk([0.3, 0.0, 0.0, 0.0, 0.0, 0.0])  # elbow and wrist singular
    assert ur5.singularity([0.3, 0.0, 0.0, 0.0, 0.0, 0.0]).is_singular
    res = ur5.ik(stretched)
    assert res.success, res
    assert np.abs(ur5.fk(res.q) - stretched).max() <= 2 * TOL
    planar = rk.models.load("planar_2r")
    res = planar.ik(planar.fk([0.4, 0.0]), q0=[1.0, 1.0])
    assert res.success and abs(res.q[1]) < 1e-4


def test_unreachable_targets_give_a_status_and_the_nearest_configuration():
    ur5 = rk.models.load("ur5")
    far = ur5.fk(ur5.random_q(rng=0))
    far[:3, 3] = (10.0, 0.0, 0.0)
    res = ur5.ik(far, restarts=3)
    assert not res.success and res.status == "unreachable"
    assert np.all(np.isfinite(res.q)) and np.all(np.isfinite(res.error))
    assert res.error[0] > 8.0
    planar = rk.models.load("planar_2r")
    target = np.eye(4)
    target[:3, 3] = (5.0, 0.0, 0.0)
    res = planar.ik(target, q0=[0.5, 0.5], restarts=2)
    reach = np.linalg.norm(planar.fk([0.0, 0.0])[:3, 3])
    assert res.status == "unreachable"
    assert res.error[0] == pytest.approx(5.0 - reach, abs=1e-6)
    assert "unreachable" in str(res)


def test_running_out_of_iterations_is_a_status():
    ur5 = rk.models.load("ur5")
    T = ur5.fk([0.1, -1.0, 1.0, 0.5, 0.2, 0.3])
    res = ur5.ik(T, max_iterations=1, restarts=0, method="numeric")
    assert not res.success and res.status == "max_iterations" and res.method == "numeric"
    assert res.iterations == 2  # the attempt and the polish of its end, one step each
    assert np.all(np.isfinite(res.q)) and res.error[0] > TOL


def test_batch_equals_single_calls_and_keeps_the_leading_shape():
    ur5 = rk.models.load("ur5")
    Q = ur5.random_q((2, 3), rng=5)
    T = ur5.fk(Q)
    T[1, 2, :3, 3] = (3.0, 3.0, 3.0)  # one unreachable among them
    q0 = ur5.random_q(rng=6)
    res = ur5.ik(T, q0, seed=4)
    assert res.q.shape == (2, 3, 6) and res.error.shape == (2, 3, 2)
    assert res.success.shape == res.status.shape == res.iterations.shape == (2, 3)
    for idx in np.ndindex(2, 3):
        one = ur5.ik(T[idx], q0, seed=4)
        np.testing.assert_array_equal(one.q, res.q[idx])
        assert one.status == res.status[idx] and one.iterations == res.iterations[idx]
        assert one.error == tuple(res.error[idx])
    assert res.status[1, 2] == "unreachable" and np.count_nonzero(res.success) == 5
    # q0 per pose; a large batch runs in parallel and gives the same answers.
    big = np.broadcast_to(T[0, 0], (300, 4, 4))
    starts = ur5.random_q(300, rng=8)
    many = ur5.ik(big, starts)
    for k in (0, 151, 299):
        np.testing.assert_array_equal(ur5.ik(T[0, 0], starts[k]).q, many.q[k])


def test_masks():
    planar = rk.models.load("planar_2r")
    target = rot_x(0.5) @ rot_z(1.0) @ trans(0.8, 0.9, 0.4)
    res = planar.ik(target)  # default task: x, y
    assert res.success and res.error[1] == 0.0
    np.testing.assert_allclose(planar.fk(res.q)[:2, 3], target[:2, 3], atol=TOL)
    ur5 = rk.models.load("ur5")
    goal = ur5.fk(ur5.random_q(rng=2))
    goal[:3, :3] = rot_x(2.0)[:3, :3]
    for mask in ("position", "xyz", "x y z", [1, 1, 1, 0, 0, 0], ("vx", "vy", "vz")):
        res = ur5.ik(goal, mask=mask)
        assert res.success and res.error[1] == 0.0
        assert np.linalg.norm(ur5.fk(res.q)[:3, 3] - goal[:3, 3]) <= TOL
    # Weights change the merit, not the tolerance: a weighted full pose still converges.
    full = ur5.fk(ur5.random_q(rng=9))
    res = ur5.ik(full, mask=[1, 1, 1, 0.1, 0.1, 0.1])
    assert res.success and max(res.error) <= TOL
    for bad in ("sideways", [1, 1, 1], [1, 1, 1, 0, 0, -1], [0] * 6, [1, 1, 1, 0, 0, math.nan]):
        with pytest.raises(rk.InputError):
            ur5.ik(full, mask=bad)


def test_redundant_arm_prefers_solutions_near_q0():
    panda = rk.models.load("panda")
    rng = np.random.default_rng(11)
    Q = panda.random_q(50, rng=rng)
    q0 = np.clip(Q + rng.uniform(-0.1, 0.1, Q.shape), panda.qlim[:, 0], panda.qlim[:, 1])
    res = panda.ik(panda.fk(Q), q0)
    assert np.all(res.success)
    # A seven-joint arm has a circle of solutions through each pose: the answers stay by q0.
    assert np.max(np.linalg.norm(res.q - q0, axis=-1)) < 0.5


def test_result_reads_well():
    ur5 = rk.models.load("ur5")
    q = [0.1, -1.0, 1.0, 0.5, 0.2, 0.3]
    T = ur5.fk(q)
    res = ur5.ik(T, method="numeric")
    text = str(res)
    # The search's last digits are its own (here q[0] = 0.09999999996): the text shows them.
    assert np.allclose(res.q, q, atol=1e-8)
    assert text.startswith(f"IK converged after {res.iterations} iterations\n  q = [")
    assert f"q = [{res.q[0]:.10g}, {res.q[1]:.10g}," in text and "rad" in text
    assert str(ur5.ik(T)).startswith("IK converged (closed form)\n  q = [0.1")
    assert res.position_error == res.error[0] and res.orientation_error == res.error[1]
    batch = ur5.ik(ur5.fk(ur5.random_q(4, rng=1)))
    assert str(batch).startswith("IK of 4 poses: 4 succeeded (4 converged)")


@pytest.mark.parametrize(
    ("kwargs", "error", "fragment"),
    [
        ({"T": np.eye(3)}, rk.InputError, "shape (4, 4) or (..., 4, 4)"),
        ({"T": np.diag([1.0, 2.0, 1.0, 1.0])}, rk.InputError, "not orthonormal"),
        ({"T": np.diag([1.0, 1.0, -1.0, 1.0])}, rk.InputError, "reflection"),
        ({"T": np.full((4, 4), np.nan)}, rk.InputError, "T[0, 0] is NaN"),
        (
            {"T": np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1.0]])},
            rk.InputError,
            "bottom row",
        ),
        ({"T": [["a"] * 4] * 4}, rk.InputTypeError, "T must be an array of real numbers"),
        ({"q0": [0.0, 1.0]}, rk.InputError, "q0 must have shape (6,)"),
        ({"q0": [0, 0, 0, 0, 0, math.inf]}, rk.InputError, "q0 must be finite"),
        ({"tol": 0.0}, rk.InputError, "tol must be a finite number > 0"),
        ({"tol": "small"}, rk.InputTypeError, "tol must be a number"),
        ({"restarts": -1}, rk.InputError, "restarts must be >= 0"),
        ({"max_iterations": 0}, rk.InputError, "max_iterations must be at least 1"),
        ({"seed": 1.5}, rk.InputTypeError, "seed must be an integer"),
    ],
)
def test_bad_input_is_a_clear_error(kwargs, error, fragment):
    ur5 = rk.models.load("ur5")
    args = {"T": ur5.fk(np.zeros(6)), **kwargs}
    with pytest.raises(error) as e:
        ur5.ik(args.pop("T"), **args)
    assert fragment in str(e.value)


def test_a_robot_without_joints_has_nothing_to_solve():
    fixed = rk.Robot.from_dh([rk.Fixed(d=1.0)])
    with pytest.raises(rk.InputError, match="no joints"):
        fixed.ik(np.eye(4))


def test_a_bad_pose_in_a_batch_is_named():
    ur5 = rk.models.load("ur5")
    T = ur5.fk(ur5.random_q((2, 3), rng=1))
    T[1, 2, 0, 0] = 3.0
    with pytest.raises(
        rk.InputError, match=r"T\[1, 2\] must be a rigid transform: its rotation part"
    ):
        ur5.ik(T)
    with pytest.raises(rk.InputError, match="do not broadcast"):
        ur5.ik(T, np.zeros((4, 6)))


def test_docs_example_runs():
    page = (Path(__file__).resolve().parents[1] / "docs" / "ik.md").read_text(encoding="utf-8")
    (block,) = [b for b in re.findall(r"```python\n(.*?)```", page, re.S) if "ur5.ik(" in b]
    namespace: dict = {}
    exec(compile(block, "docs/ik.md IK block", "exec"), namespace)
    assert namespace["r"].success and np.all(namespace["R"].success)


# ------------------------------------------------------------------------------------ the CLI


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_from_q_and_json(capsys):
    code, out, _ = run(
        capsys, "ik", "ur5", "--from-q", "0.1", "-1", "1", "0.5", "0.2", "0.3", "--json"
    )
    assert code == 0
    data = json.loads(out)
    assert data["success"] is True and data["status"] == "converged"
    ur5 = rk.models.load("ur5")
    np.testing.assert_allclose(ur5.fk(data["q"]), data["target"], atol=2 * TOL)
    assert max(data["error"]["position"], data["error"]["orientation"]) <= TOL
    assert data["method"] == "analytic" and data["iterations"] == 0
    argv = ["ik", "ur5", "--from-q", "0.1 -1 1 0.5 0.2 0.3", "--method", "numeric", "--json"]
    code, out, _ = run(capsys, *argv)
    data = json.loads(out)
    assert code == 0 and data["method"] == "numeric" and data["iterations"] > 0


def test_cli_xyz_rpy_and_pose(capsys):
    code, out, _ = run(
        capsys, "ik", "ur5", "--xyz", "0.4", "-0.2", "0.3", "--rpy", "pi", "0", "-pi/2"
    )
    assert code == 0 and "IK converged" in out and "target T" in out
    want = rot_z(-math.pi / 2) @ rot_x(math.pi)  # Rz(yaw) Ry(pitch) Rx(roll)
    code, out, _ = run(
        capsys, "ik", "ur5", "--xyz", "0.4 -0.2 0.3", "--rpy", "pi 0 -pi/2", "--json"
    )
    reached = rk.models.load("ur5").fk(json.loads(out)["q"])
    np.testing.assert_allclose(reached[:3, :3], want[:3, :3], atol=2 * TOL)
    np.testing.assert_allclose(reached[:3, 3], [0.4, -0.2, 0.3], atol=2 * TOL)
    pose = " ".join(str(x) for x in reached.ravel())
    code, out, _ = run(capsys, "ik", "ur5", "--pose", pose, "--q0", "0 -1 1 0 1 0", "--json")
    assert code == 0 and json.loads(out)["success"] is True


def test_cli_planar_position_and_unreachable(capsys):
    code, out, _ = run(capsys, "ik", "planar_2r", "--xyz", "1", "1", "0", "--json")
    data = json.loads(out)
    assert code == 0 and data["success"] and data["error"]["orientation"] == 0.0
    code, out, _ = run(capsys, "ik", "planar_2r", "--xyz", "9", "0", "0")
    assert code == 1 and "unreachable" in out


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["ik", "ur5"], "exactly one target"),
        (
            ["ik", "ur5", "--xyz", "1", "2", "3", "--from-q", "0", "0", "0", "0", "0", "0"],
            "exactly one target",
        ),
        (["ik", "ur5", "--rpy", "0", "0", "0"], "--rpy goes with --xyz"),
        (["ik", "ur5", "--pose", "1", "0", "0"], "16 numbers"),
        (["ik", "ur5", "--xyz", "1", "2"], "3 numbers"),
        (["ik", "ur5", "--from-q", "1", "2"], "--from-q needs 6 values"),
        (["ik", "ur5", "--xyz", "0.3", "0", "0.3", "--q0", "1"], "--q0 needs 6 values"),
        (["ik", "ur5", "--xyz", "0.3", "0", "0.3", "--mask", "sideways"], "unknown task direction"),
        (["ik", "ur5", "--pose", *["2"] * 16], "bottom row"),
    ],
)
def test_cli_errors_exit_2(capsys, argv, fragment):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert err.startswith("robokin: error:") and fragment in err


# --------------------------------------------------------------- the closed form, where it applies


@pytest.mark.parametrize("name", ["ur5", "ur10e", "puma560", "stanford"])
def test_arms_with_a_closed_form_answer_with_the_solution_nearest_q0(name):
    robot = rk.models.load(name)
    rng = np.random.default_rng(3)
    Q = robot.random_q(50, rng=rng)
    T = robot.fk(Q)
    near = robot.ik(T, Q + rng.uniform(-0.01, 0.01, Q.shape))
    assert np.all(near.method == "analytic") and np.all(near.iterations == 0)
    assert np.all(near.success) and np.max(near.error) <= TOL
    assert np.max(np.abs(near.q - Q)) < 1e-8  # q itself is the nearest solution
    # From anywhere: the nearest of ik_all's solutions (turns: within the limits towards q0).
    q0 = robot.random_q(50, rng=rng)
    res = robot.ik(T, q0)
    revolute = np.array([t == "R" for t in robot.joint_types])
    lim = robot.qlim
    for k in range(len(T)):
        best = np.inf
        for s in robot.ik_all(T[k]):
            turns = np.where(revolute, np.round((q0[k] - s) / (2 * np.pi)), 0.0)
            shifted = s + 2 * np.pi * turns
            inside = (shifted >= lim[:, 0]) & (shifted <= lim[:, 1])
            s = np.where(inside, shifted, s)
            best = min(best, float(np.sum((s - q0[k]) ** 2)))
        assert res.method[k] == "analytic"
        assert np.sum((res.q[k] - q0[k]) ** 2) == pytest.approx(best, abs=1e-9)
        assert np.all((res.q[k] >= lim[:, 0]) & (res.q[k] <= lim[:, 1]))
    np.testing.assert_allclose(robot.fk(res.q), T, atol=1e-10)


def test_the_closed_form_leaves_partial_masks_unreachable_targets_and_numeric_to_the_search():
    ur5 = rk.models.load("ur5")
    T = ur5.fk([0.1, -1.0, 1.0, 0.5, 0.2, 0.3])
    assert ur5.ik(T, mask="position").method == "numeric"
    assert ur5.ik(T, method="numeric").iterations > 0
    far = np.eye(4)
    far[0, 3] = 3.0
    res = ur5.ik(far)
    assert res.method == "numeric" and res.status == "unreachable"
    # A tolerance below the closed form's rounding: the search starts from its answer.
    tight = ur5.ik(T, tol=1e-300, max_iterations=3, restarts=0)
    assert (
        tight.method == "numeric"
        and np.max(np.abs(tight.q - [0.1, -1.0, 1.0, 0.5, 0.2, 0.3])) < 1e-9
    )
    # Arms without a closed form search, whatever the method; a 7-joint arm answers by the
    # closed form of its free joint (tests/test_ik_sweep.py), a 5-joint one searches.
    assert rk.models.load("panda").ik(rk.models.load("panda").fk(np.zeros(7))).method == "analytic"
    five = rk.Robot.from_dh([rk.Revolute(d=0.1 * k, a=0.2, alpha=0.3 * k + 0.2) for k in range(5)])
    assert five.ik(five.fk(np.full(5, 0.3))).method == "numeric"
    with pytest.raises(rk.InputError, match="method must be one of auto, numeric"):
        ur5.ik(T, method="fast")


def test_a_call_reads_nothing_an_earlier_call_on_another_arm_left() -> None:
    """The search's vectors are kept per thread between calls and refilled for other joints:
    a target solved before and after a call on an arm of the same size with other limits
    gets the same answer, bit for bit, within its own limits."""
    free = random_arm(np.random.default_rng(16), 6)
    # The same geometry within limits whose middle (the start) is not the free arm's 0.
    limited = rk.Robot.from_dh(
        [
            rk.Revolute(d=d, a=a, alpha=alpha, offset=theta, qlim=(-1.0, 2.5))
            for _, theta, d, a, alpha in (link.row() for link in free.links)
        ]
    )
    target = limited.fk(np.random.default_rng(3).uniform(-0.9, 2.4, 6))
    first = limited.ik(target, method="numeric")
    other = free.ik(target, method="numeric")
    again = limited.ik(target, method="numeric")
    assert first.success and other.success
    assert np.all((first.q >= -1.0) & (first.q <= 2.5))
    assert not np.array_equal(first.q, other.q)
    assert np.array_equal(first.q, again.q) and first.iterations == again.iterations
    assert first.error == again.error
