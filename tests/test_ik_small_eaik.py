"""EAIK as the oracle of the closed forms for fewer than six joints (issue #17.3): the 4R
"waist + three parallel axes" arms (the AL5D), the 5R arms with a roll (the youBot, the
AL5D with its wrist rotate) and the planar 3R, against EAIK's solution sets.

How EAIK takes such an arm, and why an earlier comparison found its answers wrong:

* ``eaik.IK_HP.HPRobot(H, P)`` takes the axes ``H`` (n × 3) and the offsets ``P`` ((n+1) × 3:
  base to joint 1, joint to joint, last joint to the tool) at q = 0, and always builds its
  robot with the end-effector rotation ``R6T = I``: its tool frame has the base frame's
  orientation at q = 0. A robokin pose ``T`` is EAIK's as ``T.R · M.Rᵀ`` (``M = fk(0)``).
  Passing ``T`` itself on the AL5D (``M.R ≠ I``) makes every subproblem least squares: EAIK
  then returns candidates with q1 = 0, all flagged ``is_LS``, which is what was seen. The
  youBot's ``M.R`` is the identity (the candle pose), so it works either way.
* For 4 and 5 joints EAIK solves the full 6-D pose: it places the last joint's point with the
  whole target rotation (``p − P0 − R · P_n``) and gets the rest from it. Its answers are exact
  only for poses the arm reaches in full (``T = fk(q)``); robokin's 4R solves the position
  and the approach's pitch, so its set also holds the reach over the top (q1 + π), whose tool
  is turned about the approach: only the subset reproducing the whole ``T`` is EAIK's.
* EAIK flags ``is_LS`` per candidate and returns spurious ones (cross pairings of its
  subproblems): its answers are taken by the pose they reproduce, as in the 6R tests.

Where EAIK is wrong. On the AL5D, whose waist is the base z axis and whose parallel axes are
the base y axis, EAIK's class is "4R-THIRD_FOURTH_INTERSECTING" (the chain reversed) and
its solutions are at times good to ``√ε ≈ 1.5e-8`` in the pose only, and its flags can be
the wrong way round (an exact solution flagged ``is_LS``, the inexact one not). Minimal example (EAIK 1.2.2)::

    R = rk.Revolute
    arm = rk.Robot.from_dh([R(d=0.1, alpha=pi/2), R(a=0.15), R(a=0.18), R(a=0.09)])
    H, P, R0 = axes_offsets(arm)
    q = [0.3, -2.8, 1.5, 0.2]; T = arm.fk(q); T[:3, :3] = T[:3, :3] @ R0.T
    HPRobot(H, P).IK(T)  # 8 candidates, 2 of them solutions: q itself, exact to 2e-16 but
                         # flagged is_LS; (0.3, -1.131022, -1.5, 1.531022), the other elbow,
                         # off by 1.3e-8 in the pose and flagged exact

The same arm on a tilted base (the base rotated by Rx(0.3) Ry(0.2)) is solved to 3e-12
on 300 random poses with no exact solution flagged ``is_LS`` (the AL5D tilted: 2e-10):
the defect comes with the coordinate-aligned axes. The comparison is therefore made at EAIK's accuracy (its candidates reproducing the pose to 1e-6, matched to
1e-5 rad), on every arm here, and robokin's own solutions are held to 1e-10; the scipy
multi-start oracle of ``test_ik_small.py`` stays the oracle of the task-level sets.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import axes_offsets, oracle_module, rot_x, rot_y
from test_ik_analytic import angle_dist
from test_ik_small import desktop_4r, youbot_like_5r

import robokin as rk

eaik_hp = oracle_module("eaik.IK_HP")

PI = math.pi
R = rk.Revolute
EAIK_POSE_TOL = 1e-6  # EAIK's candidates reproducing the pose this well are its solutions
EAIK_ANGLE_TOL = 1e-5  # and match robokin's to this (its √ε-accurate ones included)
OURS_TOL = 1e-10


def pose_error(robot: rk.Robot, q: np.ndarray, T: np.ndarray) -> float:
    """Largest entry of ``fk(q) − T`` (position in metres, rotation matrix entries)."""
    return float(np.abs(robot.fk(q) - T).max())


# EAIK is given each problem in a base tilted off the coordinate axes by this rotation (the
# same joint values solve it): on coordinate-aligned axes its answers depend on the pose's
# last bits. With the chain's quarter turns exact (issue #16), the AL5D's poses differ from
# the old ones by 2e-16 and EAIK, given them as they are, found no solution of any.
TILT = (rot_x(0.3) @ rot_y(0.2))[:3, :3]


def eaik_solutions(robot: rk.Robot, T: np.ndarray, tilt: np.ndarray = TILT) -> np.ndarray:
    """EAIK's solutions of the full pose ``T``: its candidates that reproduce ``T``, with
    the pose converted to its tool frame (``T.R · M.Rᵀ``, see the module docstring), the arm
    and the pose turned by ``tilt`` about the base origin (axes, offsets and the pose's
    rotation and position all premultiplied: the joint values are the same)."""
    H, P, R0 = axes_offsets(robot)
    Te = np.eye(4)
    Te[:3, :3] = tilt @ T[:3, :3] @ R0.T @ tilt.T
    Te[:3, 3] = tilt @ T[:3, 3]
    Q = np.asarray(eaik_hp.HPRobot(H @ tilt.T, P @ tilt.T).IK(Te).Q).reshape(-1, robot.n)
    return Q[[pose_error(robot, x, T) < EAIK_POSE_TOL for x in Q]]


def compare(robot: rk.Robot, q: np.ndarray) -> None:
    """robokin's solutions of ``fk(q)`` that reproduce the whole pose are EAIK's, and both
    sets contain ``q``."""
    T = robot.fk(q)
    res = robot.ik_all(T, limits=False, info=True)
    assert not res.off_task and res.exact.all(), (q, res)
    full = np.array([s for s in res.q if pose_error(robot, s, T) < OURS_TOL])
    # The others are solutions of the task only (the 4R's reach over the top): far off in
    # the whole pose, never EAIK's near misses.
    for s in res.q:
        assert pose_error(robot, s, T) < OURS_TOL or pose_error(robot, s, T) > 1e-3, s
    theirs = eaik_solutions(robot, T)
    assert len(full) == len(theirs), (q, full, theirs)
    assert angle_dist(full, q, robot.joint_types).min() < 1e-7
    for s in theirs:
        assert angle_dist(full, s, robot.joint_types).min() < EAIK_ANGLE_TOL, (q, s, full)


def offset_4r(rng: np.random.Generator) -> rk.Robot:
    """A waist whose axis misses the shoulder's (offset a1): EAIK's SECOND_THIRD_PARALLEL."""
    a1, d1, a2, a3, a4 = rng.uniform(0.03, 0.3, 5)
    return rk.Robot.from_dh(
        [R(d=d1, a=a1, alpha=PI / 2), R(a=a2), R(a=a3), R(a=a4, offset=rng.uniform(-PI, PI))]
    )


def planar_3r(rng: np.random.Generator) -> rk.Robot:
    """Three parallel axes: the position in the plane and the heading (EAIK's 3R)."""
    return rk.Robot.from_dh([R(a=rng.uniform(0.2, 1.0)) for _ in range(3)])


def tilted(make):
    """An arm of ``make`` on a base tilted off the coordinate axes."""
    return lambda rng: rk.Robot.from_dh(make(rng).links, base=rot_x(0.3) @ rot_y(0.2))


RANDOM = {
    "4r": (desktop_4r, "4R-THIRD_FOURTH_INTERSECTING"),
    "4r tilted": (tilted(desktop_4r), "4R-THIRD_FOURTH_INTERSECTING"),
    "4r offset": (offset_4r, "4R-SECOND_THIRD_PARALLEL"),
    "5r": (youbot_like_5r, "5R-SECOND_THIRD_FOURTH_PARALLEL"),
    "3r": (planar_3r, "3R"),
}


@pytest.mark.oracle("eaik")
@pytest.mark.parametrize("name", ["al5d", "al5d_roll", "youbot"])
def test_zoo_arms_agree_with_eaik(name):
    robot = rk.models.load(name)
    rng = np.random.default_rng(17)
    for q in robot.random_q(40, rng=rng):
        compare(robot, q)


@pytest.mark.oracle("eaik")
@pytest.mark.parametrize("kind", sorted(RANDOM))
@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_random_arms_agree_with_eaik(kind, seed):
    make, eaik_class = RANDOM[kind]
    rng = np.random.default_rng(seed)
    robot = make(rng)
    H, P, _ = axes_offsets(robot)
    assert eaik_hp.HPRobot(H, P).getKinematicFamily() == eaik_class
    for q in robot.random_q(5, rng=rng):
        compare(robot, q)


@pytest.mark.oracle("eaik")
def test_eaik_needs_its_tool_frame_and_is_coarse_on_the_axis_aligned_4r():
    """The two facts of the module docstring, on the AL5D: the raw robokin pose gives EAIK
    nothing exact, and its solutions of the converted pose are good to ~1.5e-8 only, or
    missing (robokin's to 1e-15); on a tilted base the same arm is solved by EAIK to better
    than 1e-9 (and :func:`eaik_solutions` tilts it once more)."""
    robot = rk.models.load("al5d")
    H, P, R0 = axes_offsets(robot)
    rng = np.random.default_rng(5)
    qs = robot.random_q(100, rng=rng)
    raw = [
        min(pose_error(robot, x, robot.fk(q)) for x in eaik_hp.HPRobot(H, P).IK(robot.fk(q)).Q)
        for q in qs
    ]
    assert min(raw) > 1e-3

    def best(q: np.ndarray) -> float:
        """EAIK's closest candidate to ``fk(q)`` given the aligned arm as it is."""
        T = robot.fk(q)
        Te = T.copy()
        Te[:3, :3] = T[:3, :3] @ R0.T
        return min(pose_error(robot, x, T) for x in eaik_hp.HPRobot(H, P).IK(Te).Q)

    # Coarse (about 1.5e-8 at best: the module docstring) or, on the exact quarter turns of
    # the chain, no solution at all: not within 1e-9 on every pose.
    assert max(best(q) for q in qs) > 1e-9
    # (the AL5D's ±90° waist leaves out the reach over the top: every solution is of the pose)
    ours = max(pose_error(robot, s, robot.fk(q)) for q in qs for s in robot.ik_all(robot.fk(q)))
    assert ours < 1e-13
    tilt = rk.Robot.from_dh(robot.links, base=rot_x(0.3) @ rot_y(0.2))
    worst_tilted = max(
        pose_error(tilt, s, tilt.fk(q)) for q in qs for s in eaik_solutions(tilt, tilt.fk(q))
    )
    assert worst_tilted < 1e-9
