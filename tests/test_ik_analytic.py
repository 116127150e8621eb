"""Analytic inverse kinematics, ``Robot.ik_all``.

* Zoo arms (UR5, UR10e, UR3, PUMA 560, the classic Stanford arm, SCARA, planar 2R, the
  Cartesian arm, the assignment's RRPR and its spherical wrist) and random arms of each 6R
  family (spherical wrist with axes 1, 2 intersecting or axes 2, 3 parallel; UR-like with three
  parallel axes): from random configurations, ``ik_all(fk(q))`` contains ``q`` (modulo 2π) and
  every solution reproduces the pose on the arm's task directions to 1e-10.
* Random arms of the families of subproblems 5 and 6 (spherical wrist after general axes or at
  the base, three parallel axes 2, 3, 4 or 3, 4, 5 with the other axes general): the same round
  trip; arms perturbed off the geometry and generic 6R arms are not given a family.
* EAIK (``eaik``, a C++ IK-Geo implementation) as oracle on the 6R arms: the same number of
  solutions, and the same set.
* Singular poses (aligned wrist, UR wrist parallel to the shoulder axes), poses out of reach
  (least squares, flagged), reduced arms off their plane, joint limits, batches, bad input.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import oracle_module

import robokin as rk

PI = math.pi
TOL = 1e-10
SEEDS = st.integers(0, 2**32 - 1)
SOME = settings(max_examples=25, deadline=None)


def angle_dist(a: np.ndarray, b: np.ndarray, types: str) -> np.ndarray:
    """Largest joint difference, revolute joints modulo 2π; broadcasts over leading axes."""
    d = np.abs(np.asarray(a) - np.asarray(b))
    rev = np.array([t == "R" for t in types])
    d = np.where(rev, np.minimum(d % (2 * PI), 2 * PI - d % (2 * PI)), d)
    return d.max(axis=-1)


def rotation_vector(R: np.ndarray) -> np.ndarray:
    """Axis × angle of a rotation matrix (angles below π/2 suffice here)."""
    w = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    s = np.linalg.norm(w)
    angle = math.atan2(s, 0.5 * (np.trace(R) - 1.0))
    return w if s == 0 else w * angle / s


def task_error(robot: rk.Robot, T: np.ndarray, q: np.ndarray) -> float:
    """The pose error of q against T on the robot's task rows (v: position, ω: rotation)."""
    F = robot.fk(q)
    err = np.concatenate([T[:3, 3] - F[:3, 3], rotation_vector(T[:3, :3] @ F[:3, :3].T)])
    rows = [("vx", "vy", "vz", "ωx", "ωy", "ωz").index(r) for r in robot.task()]
    return float(np.abs(err[rows]).max())


def check_round_trip(robot: rk.Robot, q: np.ndarray) -> np.ndarray:
    T = robot.fk(q)
    res = robot.ik_all(T, info=True)
    assert len(res) >= 1 and res.exact.all() and not res.off_task
    for s in res.q:
        assert task_error(robot, T, s) < TOL, (q, s)
    assert angle_dist(res.q, q, robot.joint_types).min() < 1e-7, (q, res.q)
    np.testing.assert_array_equal(robot.ik_all(T), res.q)
    return res.q


ZOO = {
    "ur5": "three parallel axes (2, 3, 4), axes 5 and 6 intersect",
    "ur10e": "three parallel axes (2, 3, 4), axes 5 and 6 intersect",
    "ur3": "three parallel axes (2, 3, 4), axes 5 and 6 intersect",
    "puma560": "spherical wrist, axes 1 and 2 intersect",
    "stanford": "spherical wrist, axes 1 and 2 intersect, joint 3 prismatic",
    "scara": "scara",
    "planar_2r": "planar",
    "cartesian": "cartesian",
    "stanford_rrpr": "RRPR: parallel shoulder axes, boom normal to them, boom roll",
    "spherical_wrist": "spherical wrist",
}


@pytest.mark.parametrize("name", sorted(ZOO))
def test_zoo_family(name):
    assert rk.models.load(name).ik_family() == ZOO[name]


@pytest.mark.parametrize("name", sorted(ZOO))
@SOME
@given(seed=SEEDS)
def test_zoo_round_trip(name, seed):
    robot = rk.models.load(name)
    q = robot.random_q(rng=seed)
    sols = check_round_trip(robot, q)
    assert robot.within_limits(sols).all()


# --------------------------------------------------------------------------- EAIK oracle


def eaik_robot(robot: rk.Robot) -> tuple[Any, np.ndarray]:
    """The robot in EAIK's H, P form (axes and offsets at q = 0; no tool rotation), and the
    rotation of fk(0) that EAIK's poses lack."""
    F = robot.fk_all(np.zeros(robot.n))
    axes, points = F[:-1, :3, 2], F[:-1, :3, 3]
    M = robot.fk(np.zeros(robot.n))
    P = np.vstack([points[0], np.diff(points, axis=0), M[:3, 3] - points[-1]])
    return oracle_module("eaik.IK_HP").HPRobot(axes, P), M[:3, :3]


#: EAIK's solution and robokin's are one when this close (rad): EAIK's least precise ones (pose
#: error ~1e-7, near double roots) are off by up to a few 1e-6.
EAIK_MATCH = 1e-5


def eaik_solutions(er: Any, Te: np.ndarray) -> np.ndarray:
    """EAIK's distinct solutions that reproduce the pose (by its own forward kinematics, to
    1e-6: near a double root its SP5 and SP6 solutions are at times good to 1e-7 only, and
    flagged least squares then; EAIK 1.2.2 flags every solution of its SP5 family as least
    squares, exact or not). robokin's own are checked to 1e-10 by the round trip."""
    sol = er.IK(Te)
    out: list[np.ndarray] = []
    for q in np.asarray(sol.Q).reshape(-1, 6):
        exact = np.abs(er.fwdKin(q) - Te).max() < 1e-6
        if exact and (not out or angle_dist(np.array(out), q, "RRRRRR").min() > EAIK_MATCH):
            out.append(q)
    return np.array(out).reshape(-1, 6)


def compare_with_eaik(robot: rk.Robot, q: np.ndarray, match: float = 1e-6) -> None:
    """The same solution set as EAIK, each of its solutions within ``match`` (rad) of one of
    robokin's: 1e-6 where EAIK solves by SP1-SP4 (the UR and spherical-wrist families),
    ``EAIK_MATCH`` for its SP5 and SP6 solutions."""
    er, RM = eaik_robot(robot)
    T = robot.fk(q)
    Te = T.copy()
    Te[:3, :3] = T[:3, :3] @ RM.T
    theirs = eaik_solutions(er, Te)
    ours = robot.ik_all(T, limits=False)
    assert len(ours) == len(theirs), (q, ours, theirs)
    for s in theirs:
        assert angle_dist(ours, s, robot.joint_types).min() < match, (s, ours)


@pytest.mark.oracle("eaik")
@pytest.mark.parametrize("name", ["ur5", "ur10e", "puma560"])
@SOME
@given(seed=SEEDS)
def test_counts_and_sets_agree_with_eaik(name, seed):
    robot = rk.models.load(name)
    compare_with_eaik(robot, robot.random_q(rng=seed))


def random_arm(rng: np.random.Generator, family: str) -> rk.Robot:
    """A random 6R DH arm of a family: spherical wrist with axes 1, 2 intersecting (a1 = 0)
    or axes 2, 3 parallel (α2 = 0), or UR-like (α2 = α3 = 0, a5 = 0; ``ur-flipped``: α2, α3
    each 0 or π, so axes 3 and 4 may point against axis 2)."""

    def alpha():
        return rng.choice([1, -1]) * rng.uniform(0.3, PI - 0.3)

    def u(scale):
        return scale * rng.uniform(-1, 1)

    if family in ("ur", "ur-flipped"):

        def twist():
            return 0.0 if family == "ur" else float(rng.choice([0.0, PI]))

        rows = [
            (u(0.3), u(0.2), alpha()),
            (u(0.2), u(0.6), twist()),
            (u(0.2), u(0.6), twist()),
            (u(0.2), u(0.1), alpha()),
            (u(0.2), 0.0, alpha()),
            (u(0.2), u(0.1), u(PI)),
        ]
    else:
        a1 = 0.0 if family == "intersecting" else u(0.3)
        alpha2 = 0.0 if family == "parallel" else alpha()
        rows = [
            (u(0.5), a1, alpha()),
            (u(0.3), u(0.6), alpha2),
            (u(0.2), u(0.5), alpha()),
            (u(0.4), 0.0, alpha()),
            (0.0, 0.0, alpha()),
            (u(0.2), u(0.1), u(PI)),
        ]
    links = [rk.Revolute(d=d, a=a, alpha=al, offset=u(PI)) for d, a, al in rows]
    return rk.Robot.from_dh(links)


@pytest.mark.oracle("eaik")
@pytest.mark.parametrize("family", ["intersecting", "parallel", "ur"])
@settings(max_examples=30, deadline=None)
@given(seed=SEEDS)
def test_random_6r_arms(family, seed):
    rng = np.random.default_rng(seed)
    robot = random_arm(rng, family)
    q = robot.random_q(rng=rng)
    check_round_trip(robot, q)
    compare_with_eaik(robot, q)


@pytest.mark.oracle("eaik")
@pytest.mark.parametrize("family", ["intersecting", "ur"])
def test_random_arms_with_base_and_tool(family):
    rng = np.random.default_rng(5)
    arm = random_arm(rng, family)
    c, s = math.cos(0.7), math.sin(0.7)
    base = np.array([[1, 0, 0, 0.3], [0, c, -s, -0.2], [0, s, c, 0.5], [0, 0, 0, 1.0]])
    tool = np.array([[c, -s, 0, 0.01], [s, c, 0, 0.02], [0, 0, 1, 0.1], [0, 0, 0, 1.0]])
    robot = rk.Robot.from_dh(arm.links, base=base, tool=tool)
    for q in robot.random_q(10, rng=1):
        check_round_trip(robot, q)
        compare_with_eaik(robot, q)


def test_flipped_parallel_axes_equal_a_dense_multistart_search():
    """UR-like arms whose axes 3 and 4 may point against axis 2 (twists 0 or π; EAIK 1.2.2
    finds no solution of these), 8 arms x 4 poses: the round trip, and the solution set equals
    that of the numeric search from 3,000 random starts a pose (each of its distinct converged
    solutions within 1e-6 rad of one of robokin's, and as many)."""
    rng = np.random.default_rng(16)
    for _ in range(8):
        robot = random_arm(rng, "ur-flipped")
        q_true = robot.random_q(4, rng=rng)
        T = robot.fk(q_true)
        q, count, _ = robot._chain._multistart_ik(T, 3_000, int(rng.integers(2**32)))
        for k, qk in enumerate(q_true):
            ours = check_round_trip(robot, qk)
            theirs = q[k, : count[k]]
            assert max(task_error(robot, T[k], s) for s in theirs) < 1e-9
            assert len(ours) == len(theirs), (qk, ours, theirs)
            for s in theirs:
                assert angle_dist(ours, s, robot.joint_types).min() < 1e-6, (s, ours)


# ------------------------------------------------- the families of subproblems 5 and 6

#: per family: the DH rows (d, a, α) as functions of the random sources `u` (any sign, up to
#: the scale), `n` (a nonzero length: 0.3 to 1 times the scale, either sign) and `alpha` (a
#: twist away from 0 and ±π), and the family robokin must detect.
SP56 = {
    "spherical, general axes 1, 2, 3": "spherical wrist, axes 1, 2, 3 general",
    "spherical at the base": "spherical wrist at the base, axes 4, 5, 6 general",
    "spherical at the base, 5 ∩ 6": "spherical wrist at the base, axes 5 and 6 intersect",
    "spherical at the base, 4 ∥ 5": "spherical wrist at the base, axes 4 and 5 parallel",
    "spherical at the base, 5 ∥ 6": "spherical wrist at the base, axes 5 and 6 parallel",
    "parallel 2, 3, 4": "three parallel axes (2, 3, 4)",
    "parallel 3, 4, 5": "three parallel axes (3, 4, 5)",
    "parallel 3, 4, 5, 1 ∩ 2": "three parallel axes (3, 4, 5), axes 1 and 2 intersect",
}


def sp56_rows(rng: np.random.Generator, family: str) -> list[tuple[float, float, float]]:
    """Random DH rows (d, a, α) of a 6R arm whose geometry is exactly the family's: a spherical
    wrist is a = d = 0 where the axes must meet, parallel axes are α = 0; every other length
    and twist is kept away from the values that would add an intersection or a parallel."""

    def alpha():
        return rng.choice([1, -1]) * rng.uniform(0.3, PI - 0.3)

    def u(scale):
        return scale * rng.uniform(-1, 1)

    def n(scale):
        return scale * rng.choice([1, -1]) * rng.uniform(0.3, 1.0)

    if family == "spherical, general axes 1, 2, 3":
        rows = [(u(0.5), n(0.3), alpha()), (u(0.3), n(0.6), alpha()), (u(0.2), n(0.5), alpha())]
        return [*rows, (u(0.4), 0.0, alpha()), (0.0, 0.0, alpha()), (u(0.2), u(0.1), u(PI))]
    if family.startswith("spherical at the base"):
        a5 = 0.0 if family.endswith("5 ∩ 6") else n(0.2)
        alpha4 = 0.0 if family.endswith("4 ∥ 5") else alpha()
        alpha5 = 0.0 if family.endswith("5 ∥ 6") else alpha()
        rows = [(u(0.5), 0.0, alpha()), (0.0, 0.0, alpha()), (u(0.2), n(0.5), alpha())]
        return [*rows, (u(0.4), n(0.3), alpha4), (u(0.2), a5, alpha5), (u(0.2), u(0.1), u(PI))]
    first = 1 if family == "parallel 2, 3, 4" else 2
    a1 = 0.0 if family.endswith("1 ∩ 2") else n(0.2)
    rows = [(u(0.3), a1, alpha())]
    for i in range(1, 6):
        parallel = i in (first, first + 1)
        rows.append((u(0.2), n(0.6) if parallel else n(0.2), 0.0 if parallel else alpha()))
    return rows


def dh_arm(rng: np.random.Generator, rows: list[tuple[float, float, float]]) -> rk.Robot:
    links = [rk.Revolute(d=d, a=a, alpha=al, offset=rng.uniform(-PI, PI)) for d, a, al in rows]
    return rk.Robot.from_dh(links)


@pytest.mark.oracle("eaik")
@pytest.mark.parametrize("family", sorted(SP56))
@settings(max_examples=25, deadline=None)
@given(seed=SEEDS)
def test_random_arms_of_the_subproblem_5_and_6_families(family, seed):
    rng = np.random.default_rng(seed)
    robot = dh_arm(rng, sp56_rows(rng, family))
    assert robot.ik_family() == SP56[family]
    q = robot.random_q(rng=rng)
    check_round_trip(robot, q)
    compare_with_eaik(robot, q, EAIK_MATCH)
    # robot.ik answers from the closed form: the solution nearest q0.
    res = robot.ik(robot.fk(q), q0=q)
    assert res.success and res.method == "analytic"
    assert angle_dist(res.q, q, robot.joint_types) < 1e-9


@pytest.mark.oracle("eaik")
@pytest.mark.parametrize("family", sorted(SP56))
def test_subproblem_5_and_6_families_with_base_and_tool(family):
    rng = np.random.default_rng(11)
    arm = dh_arm(rng, sp56_rows(rng, family))
    c, s = math.cos(0.4), math.sin(0.4)
    base = np.array([[c, 0, s, 0.1], [0, 1, 0, -0.3], [-s, 0, c, 0.2], [0, 0, 0, 1.0]])
    tool = np.array([[1, 0, 0, 0.05], [0, c, -s, 0.0], [0, s, c, 0.12], [0, 0, 0, 1.0]])
    robot = rk.Robot.from_dh(arm.links, base=base, tool=tool)
    for q in robot.random_q(5, rng=2):
        check_round_trip(robot, q)
        compare_with_eaik(robot, q, EAIK_MATCH)


@pytest.mark.parametrize("family", sorted(SP56))
@settings(max_examples=10, deadline=None)
@given(seed=SEEDS)
def test_perturbed_family_arms_are_not_misdetected(family, seed):
    """Off the geometry by 1e-6 (a twist of a parallel pair, an offset where axes meet), the
    arm is in no family, or (a parallel pair perturbed that another family does not need) in
    one whose geometry it still has; it then solves the poses exactly."""
    rng = np.random.default_rng(seed)
    rows = sp56_rows(rng, family)
    # The zero a or α of the geometry (the first one the family has) moved off by 1e-6.
    i, k = next((i, k) for i, row in enumerate(rows) for k in (1, 2) if row[k] == 0.0)
    rows[i] = tuple(x + 1e-6 if j == k else x for j, x in enumerate(rows[i]))
    robot = dh_arm(rng, rows)
    try:
        name = robot.ik_family()
    except rk.ModelError as e:
        assert "robot.ik" in str(e)
        return
    assert name != SP56[family]
    check_round_trip(robot, robot.random_q(rng=rng))


@settings(max_examples=20, deadline=None)
@given(seed=SEEDS)
def test_generic_6r_arms_are_general_6r(seed):
    # No closed-form family: the general 6R solver (tests/test_ik_general6r.py).
    rng = np.random.default_rng(seed)
    rows = [
        (rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5), rng.uniform(0.3, 2.8)) for _ in range(6)
    ]
    assert dh_arm(rng, rows).ik_family() == "general 6R"


# ------------------------------------------------------------------------ singular poses


def test_aligned_wrist_fixes_only_q4_plus_q6():
    robot = rk.models.load("puma560")
    q = np.array([0.3, 0.5, -0.8, 0.7, 0.0, -0.2])
    T = robot.fk(q)
    res = robot.ik_all(T, info=True)
    aligned = [i for i in range(len(res)) if abs(res.q[i, 4]) < 1e-9]
    assert aligned
    for i in aligned:
        assert rk.FreeMotion("sum", (3, 5)) in res.free[i]
        assert res.q[i, 3] == 0.0  # the representative
        assert angle_dist(res.q[i, 3] + res.q[i, 5], q[3] + q[5], "R") < 1e-9
        assert "only q4 + q6 fixed" in str(res)
    for s in res.q:
        assert task_error(robot, T, s) < TOL


def test_ur_wrist_parallel_to_shoulder_axes_is_coupled():
    robot = rk.models.load("ur5")
    q = np.array([0.4, -1.0, 1.2, 0.3, 0.0, 0.7])
    T = robot.fk(q)
    res = robot.ik_all(T, info=True)
    assert len(res) >= 1
    for s, free in zip(res.q, res.free, strict=True):
        assert task_error(robot, T, s) < TOL
        if abs(s[4]) < 1e-9:
            assert rk.FreeMotion("coupled", (1, 2, 3, 5)) in free
    assert any(abs(s[4]) < 1e-9 for s in res.q)


def base_wrist_arm(alpha2: float) -> rk.Robot:
    """A spherical wrist at the base (a1 = a2 = d2 = 0: axes 1, 2, 3 through (0, 0, 0.4)),
    general axes 4, 5, 6."""
    links = [
        rk.Revolute(d=0.4, alpha=1.1),
        rk.Revolute(alpha=alpha2),
        rk.Revolute(d=0.1, a=0.35, alpha=0.8),
        rk.Revolute(d=0.2, a=0.3, alpha=-1.3),
        rk.Revolute(d=0.1, a=0.15, alpha=1.0),
        rk.Revolute(d=0.1, a=0.05, alpha=0.3),
    ]
    robot = rk.Robot.from_dh(links)
    assert robot.ik_family() == "spherical wrist at the base, axes 4, 5, 6 general"
    return robot


def test_base_wrist_aligned_fixes_only_q1_plus_q3():
    # α2 = −α1: q2 = 0 aligns axes 1 and 3.
    robot = base_wrist_arm(-1.1)
    q = np.array([0.3, 0.0, -0.8, 0.7, 0.4, -0.2])
    T = robot.fk(q)
    res = robot.ik_all(T, info=True)
    aligned = [i for i in range(len(res)) if abs(res.q[i, 1]) < 1e-9]
    assert aligned and res.exact.all()
    for i in aligned:
        assert rk.FreeMotion("sum", (0, 2)) in res.free[i]
        assert angle_dist(res.q[i, 0] + res.q[i, 2], q[0] + q[2], "R") < 1e-9
    for s in res.q:
        assert task_error(robot, T, s) < TOL


def test_axis_1_parallel_to_axes_3_4_5_is_coupled():
    # Axes 3, 4, 5 parallel (α3 = α4 = 0) and α2 = −α1: q2 = 0 puts axis 1 parallel to them.
    links = [
        rk.Revolute(d=0.3, a=0.1, alpha=1.2),
        rk.Revolute(d=0.1, a=0.2, alpha=-1.2),
        rk.Revolute(d=0.05, a=0.4),
        rk.Revolute(d=-0.1, a=0.35),
        rk.Revolute(d=0.1, a=0.1, alpha=0.9),
        rk.Revolute(d=0.1, a=0.05, alpha=0.4),
    ]
    robot = rk.Robot.from_dh(links)
    assert robot.ik_family() == "three parallel axes (3, 4, 5)"
    q = np.array([0.4, 0.0, 1.0, -0.6, 0.3, 0.7])
    T = robot.fk(q)
    res = robot.ik_all(T, info=True)
    coupled = [i for i in range(len(res)) if abs(res.q[i, 1]) < 1e-9]
    assert coupled and res.exact.all()
    for i in coupled:
        assert rk.FreeMotion("coupled", (0, 2, 3, 4)) in res.free[i]
    for s in res.q:
        assert task_error(robot, T, s) < TOL


def test_shoulder_singularity_frees_q1():
    # Without shoulder and elbow offsets the wrist centre can reach axis 1: q2 = π/2 puts the
    # upper arm straight up and q3 = −π/2 the forearm along it (a2 = d4).
    links = [
        rk.Revolute(d=0.6, alpha=PI / 2),
        rk.Revolute(a=0.4318),
        rk.Revolute(alpha=-PI / 2),
        rk.Revolute(d=0.4318, alpha=PI / 2),
        rk.Revolute(alpha=-PI / 2),
        rk.Revolute(),
    ]
    robot = rk.Robot.from_dh(links)
    q = np.array([0.4, PI / 2, -PI / 2, 0.3, 0.6, -0.5])
    T = robot.fk(q)
    res = robot.ik_all(T, info=True)
    assert len(res) >= 1
    for s, free in zip(res.q, res.free, strict=True):
        assert rk.FreeMotion("joint", (0,)) in free and s[0] == 0.0
        assert task_error(robot, T, s) < TOL
    assert "q1 free" in str(res)


def newton_zero(f, x: np.ndarray, steps: int = 10) -> np.ndarray:
    """A zero of f near x: Gauss–Newton steps, Jacobian by finite differences."""
    for _ in range(steps):
        jac = np.column_stack([(f(x + 1e-7 * e) - f(x)) / 1e-7 for e in np.eye(len(x))])
        x = x - np.linalg.lstsq(jac, f(x), rcond=None)[0]
    assert np.abs(f(x)).max() < 1e-15
    return x


def assert_joint_free(robot: rk.Robot, q: np.ndarray, joint: int) -> None:
    """Every solution of fk(q) exact, reproducing the pose, with `joint` free (at 0)."""
    T = robot.fk(q)
    res = robot.ik_all(T, info=True)
    assert len(res) >= 1 and res.exact.all()
    for s, free in zip(res.q, res.free, strict=True):
        assert rk.FreeMotion("joint", (joint,)) in free and s[joint] == 0.0
        assert task_error(robot, T, s) < TOL
    assert f"q{joint + 1} free" in str(res)


def test_wrist_centre_on_axis_1_of_a_general_arm_frees_q1():
    # Spherical wrist after general axes 1, 2, 3 (SP5); the wrist centre (frame 4's origin) is
    # put on axis 1 by Newton steps on (q2, q3), finite differences.
    links = [
        rk.Revolute(d=0.3, a=0.1, alpha=1.3),
        rk.Revolute(d=0.05, a=0.4, alpha=0.4),
        rk.Revolute(d=0.02, a=0.05, alpha=1.1),
        rk.Revolute(d=0.35, alpha=-1.4),
        rk.Revolute(alpha=1.2),
        rk.Revolute(d=0.1),
    ]
    robot = rk.Robot.from_dh(links)
    assert robot.ik_family() == "spherical wrist, axes 1, 2, 3 general"
    q = np.array([0.4, 2.75, -0.68, 0.5, -0.7, 0.3])

    def off_axis(x: np.ndarray) -> np.ndarray:
        return robot.fk_all(np.r_[q[0], x, q[3:]])[4, :2, 3]

    q[1:3] = newton_zero(off_axis, q[1:3])
    assert_joint_free(robot, q, 0)


def test_axis_6_through_the_base_wrist_frees_q6():
    # The reversed chain's shoulder singularity: axis 6 through the base wrist's point, put
    # there by Newton steps on q4, q5.
    robot = base_wrist_arm(-0.7)
    q = np.array([0.3, 0.5, -0.8, 3.3, 0.4, -0.2])

    def off_axis_6(x: np.ndarray) -> np.ndarray:
        frame = robot.fk_all(np.r_[q[:3], x, q[5]])[5]
        w = np.array([0.0, 0.0, 0.4]) - frame[:3, 3]
        return w - (w @ frame[:3, 2]) * frame[:3, 2]

    q[3:5] = newton_zero(off_axis_6, q[3:5])
    assert_joint_free(robot, q, 5)

    robot = rk.models.load("planar_2r")
    T = robot.fk([0.7, 0.0])
    np.testing.assert_allclose(robot.ik_all(T), [[0.7, 0.0]], atol=1e-7)


def test_scara_pose_tilted_off_its_axis():
    robot = rk.models.load("scara")
    T = robot.fk([0.3, 0.4, 0.5, 0.6])
    c, s = math.cos(0.1), math.sin(0.1)
    T[:3, :3] = T[:3, :3] @ np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    res = robot.ik_all(T, info=True)
    assert res.off_task and res.exact.all() and len(res) == 2
    for q in res.q:  # the position is reproduced, the tilt is off the task
        np.testing.assert_allclose(robot.fk(q)[:3, 3], T[:3, 3], atol=TOL)


def test_out_of_reach_is_least_squares_and_flagged():
    robot = rk.models.load("ur5")
    T = np.eye(4)
    T[:3, 3] = [3.0, 0.0, 0.0]
    assert robot.ik_all(T).shape == (0, 6)
    res = robot.ik_all(T, info=True)
    assert len(res) >= 1 and not res.exact.any()
    assert "least squares" in str(res)
    # The nearest configurations point the arm at the target: stretched toward +x.
    assert all(robot.fk(s)[0, 3] > 0.5 for s in res.q)


def test_planar_arm_off_its_plane():
    robot = rk.models.load("planar_2r")
    T = np.eye(4)
    T[:3, 3] = [1.2, 0.7, 0.3]
    res = robot.ik_all(T, info=True)
    assert res.off_task and res.exact.all() and len(res) == 2
    assert res.task == ("vx", "vy")
    for s in res.q:
        np.testing.assert_allclose(robot.fk(s)[:2, 3], T[:2, 3], atol=TOL)
    assert "out of reach in the other directions" in str(res)


def test_limits_drop_and_keep():
    robot = rk.models.load("puma560")
    q = np.array([0.3, 0.5, -0.8, 0.7, 0.6, -0.2])
    T = robot.fk(q)
    inside = robot.ik_all(T)
    every = robot.ik_all(T, limits=False)
    assert len(every) == 8 and 1 <= len(inside) < 8
    assert robot.within_limits(inside).all()
    assert not robot.within_limits(every).all()
    assert np.all(np.abs(every) <= PI)


# -------------------------------------------------------------------------------- batches


@pytest.mark.parametrize("shape", [(3,), (2, 3), (300,)])
def test_batch_equals_single_poses(shape):
    robot = rk.models.load("ur10e")
    Q = robot.random_q(shape, rng=7)
    T = robot.fk(Q)
    T[(0,) * len(shape)][:3, 3] = [5.0, 0, 0]  # one pose out of reach
    b = robot.ik_all(T)
    assert b.q.shape == (*shape, 8, 6) and b.count.shape == shape
    assert b.valid.shape == b.exact.shape == (*shape, 8)
    assert not b.reachable[(0,) * len(shape)] and b.reachable.sum() == np.prod(shape) - 1
    assert np.isfinite(b.q).all()
    np.testing.assert_array_equal(b.q[~b.valid], 0.0)
    for idx in [(0,) * len(shape), tuple(s - 1 for s in shape)]:
        one = robot.ik_all(T[idx], info=True)
        got = b.at(*idx)
        np.testing.assert_array_equal(got.q, one.q)
        np.testing.assert_array_equal(got.exact, one.exact)
        assert got.free == one.free
    assert "poses" in str(b)


# ---------------------------------------------------------------------------- bad input


def test_no_closed_form_points_to_ik():
    with pytest.raises(rk.ModelError, match=r"robot\.ik"):
        rk.models.load("panda").ik_all(np.eye(4))
    with pytest.raises(rk.ModelError, match=r"robot\.ik"):
        rk.models.load("planar_2r_wrist").ik_family()


def test_bad_poses():
    robot = rk.models.load("ur5")
    with pytest.raises(rk.InputError, match=r"\(4, 4\)"):
        robot.ik_all(np.eye(3))
    T = np.eye(4)
    T[0, 3] = np.nan
    with pytest.raises(rk.InputError, match="finite"):
        robot.ik_all(T)
    T = np.eye(4)
    T[0, 0] = 2.0
    with pytest.raises(rk.InputError, match="rigid"):
        robot.ik_all(T)
    T = np.eye(4)
    T[3, 0] = 1.0
    with pytest.raises(rk.InputError, match="bottom row"):
        robot.ik_all(np.stack([np.eye(4), T]))
    with pytest.raises(rk.InputTypeError):
        robot.ik_all("pose")


def test_cli_ik_all(capsys):
    from robokin.cli import main

    assert main(["ik", "ur5", "--all", "--from-q", "0.1", "-1", "1", "0.5", "0.2", "0.3"]) == 0
    out = capsys.readouterr().out
    assert "8 solutions" in out and "0.100000, -1.000000,  1.000000,  0.500000" in out
    assert main(["ik", "ur5", "--all", "--xyz", "5", "0", "0"]) == 1  # least squares only
    assert "out of reach" in capsys.readouterr().out
    assert main(["ik", "panda", "--all", "--from-q", "0", "0", "0", "-1", "0", "1", "0"]) == 2
    assert "use the numeric solver" in capsys.readouterr().err
