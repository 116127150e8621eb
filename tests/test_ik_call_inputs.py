"""The crossing of the IK calls (issue 16, ``crates/robokin-python/src/ik_call.rs``):
``robot.ik_all`` is the chain's own method, one pose given as a float64 array or a nested
list or tuple is read without the general conversion, and the (k, n) result may be an earlier
result the caller has let go of, reused.

Every input form of ``T`` must give what the general path gives (the same pose as an ndarray
subclass or a list subclass, which the fast reads refuse), bit for bit, and every bad input the
general path's error; ``free=`` and ``arm_angle=`` go through the bound method to
``robokin.ik_free`` and ``robokin.ik_arm_angle`` as before. The solutions themselves are
checked against an fk composed from tests/reference.py's DH matrices."""

from __future__ import annotations

import gc
import inspect
import threading
from collections.abc import Callable

import numpy as np
import pytest
from reference import dh_standard

import robokin as rk
from robokin import ik_arm_angle, ik_free
from robokin.errors import InputError, InputTypeError, ModelError
from robokin.ik_analytic import IKBatch, IKSolutions
from robokin.pose import target_poses

Q = np.array([0.3, -1.0, 1.2, 0.4, 0.8, -0.5])


@pytest.fixture(scope="module")
def ur5() -> rk.Robot:
    return rk.models.load("ur5")


def reference_fk(robot: rk.Robot, q: np.ndarray) -> np.ndarray:
    """``base · A_1(q_1) ⋯ A_n(q_n) · tool`` from the DH rows (revolute joints)."""
    T = robot.base
    for link, qi in zip(robot.links, q, strict=True):
        _, theta, d, a, alpha = link.row()
        T = T @ dh_standard(theta + qi, d, a, alpha)
    return T @ robot.tool


class Sub(np.ndarray):
    """An ndarray subclass: the fast read refuses it, the general path reads it."""


class L(list):
    """A list subclass: likewise."""


def general(T: object) -> object:
    """The same pose spelled so that only the general path reads it."""
    if isinstance(T, np.ndarray):
        return T.view(Sub)
    return L(L(row) if isinstance(row, list | tuple) else row for row in T)


def outcome(f: Callable[[], object]) -> tuple:
    """What a call gives: its values (arrays by dtype and bytes, records by repr) or its
    error's class and message."""
    try:
        r = f()
    except Exception as e:
        return ("error", type(e), str(e))
    if isinstance(r, np.ndarray):
        return ("array", r.dtype, r.shape, r.tobytes())
    return ("record", type(r).__name__, repr(r))


def pose(robot: rk.Robot, q: np.ndarray) -> np.ndarray:
    return robot.fk(q)


#: Spellings of one pose ``T`` (a float64 4×4 array).
FORMS: dict[str, Callable[[np.ndarray], object]] = {
    "array": lambda T: T.copy(),
    "Fortran order": lambda T: np.asfortranarray(T),
    "a strided view": lambda T: np.repeat(np.repeat(T, 2, 0), 2, 1)[::2, ::2],
    "a pose of a batch": lambda T: np.array([T, T])[1],
    "transposed twice": lambda T: T.T.copy().T,
    "read-only": lambda T: read_only(T.copy()),
    "big-endian": lambda T: T.astype(">f8"),
    "float32": lambda T: T.astype(np.float32),
    "nested lists": lambda T: T.tolist(),
    "nested tuples": lambda T: tuple(tuple(r) for r in T.tolist()),
    "a tuple of lists": lambda T: tuple(T.tolist()),
    "rows of np.float64": lambda T: [[np.float64(x) for x in r] for r in T],
    "rows as arrays": lambda T: list(T.copy()),
    "ints in the bottom row": lambda T: [*T.tolist()[:3], [0, 0, 0, 1]],
    "float32 scalars": lambda T: [[np.float32(x) for x in r] for r in T],
    "bools in the bottom row": lambda T: [*T.tolist()[:3], [False, False, False, True]],
}


def read_only(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


#: The calls of one pose, each as ``f(robot, T)``.
CALLS: dict[str, Callable[[rk.Robot, object], object]] = {
    "ik_all": lambda r, T: r.ik_all(T),
    "ik_all info": lambda r, T: r.ik_all(T, info=True),
    "ik_all limits=False": lambda r, T: r.ik_all(T, False, False),
    "ik_all orthonormalize": lambda r, T: r.ik_all(T, orthonormalize=True),
    "ik": lambda r, T: r.ik(T),
    "ik numeric": lambda r, T: r.ik(T, method="numeric"),
    "ik numeric q0": lambda r, T: r.ik(T, Q + 0.05, method="numeric"),
    "ik orthonormalize": lambda r, T: r.ik(T, orthonormalize=True),
}


#: Forms read as float64 that a float32 rounding leaves non-rigid at float64's tolerance (a
#: list of float32 scalars is no float32 array): refused on both paths alike.
REFUSED = {"float32 scalars"}


@pytest.mark.parametrize("name", CALLS.keys())
@pytest.mark.parametrize("form", FORMS.keys())
def test_every_form_gives_the_general_paths_outcome(ur5, name, form):
    T, call = FORMS[form](pose(ur5, Q)), CALLS[name]
    got = outcome(lambda: call(ur5, T))
    assert got == outcome(lambda: call(ur5, general(T)))
    assert (got[0] == "error") == (form in REFUSED and "orthonormalize" not in name)


def test_the_solutions_reach_the_pose_by_an_independent_fk(ur5):
    rng = np.random.default_rng(16)
    for q in rng.uniform(-np.pi, np.pi, (20, 6)):
        T = reference_fk(ur5, q)
        for spelled in (T, T.tolist()):
            sols = ur5.ik_all(spelled)
            assert sols.shape[1] == 6 and len(sols) >= 1
            for s in sols:
                np.testing.assert_allclose(reference_fk(ur5, s), T, atol=1e-9)
            # The given configuration is one of them (within the joint limits of ±2π).
            wrapped = (q + np.pi) % (2 * np.pi) - np.pi
            assert np.abs(sols - wrapped).max(axis=1).min() < 1e-8


def test_the_plain_result_is_the_info_results_exact_rows(ur5):
    T = pose(ur5, Q)
    info = ur5.ik_all(T, info=True)
    assert isinstance(info, IKSolutions)
    np.testing.assert_array_equal(ur5.ik_all(T), info.q[info.exact])
    assert info.family == ur5.ik_family() and info.task == ur5.task()
    assert info.exact.dtype == bool and info.q.flags.c_contiguous
    # Out of reach: no exact solution, the least-squares ones flagged.
    far = T.copy()
    far[:3, 3] = [5.0, 0.0, 0.0]
    assert ur5.ik_all(far).shape == (0, 6)
    nearest = ur5.ik_all(far, info=True)
    assert len(nearest) > 0 and not nearest.exact.any()


def test_a_batch_gives_an_ikbatch_of_the_single_answers(ur5):
    T = ur5.fk(np.array([Q, Q + 0.2, Q - 0.3]))
    for spelled in (T, T.tolist()):
        batch = ur5.ik_all(spelled)
        assert isinstance(batch, IKBatch)
        for k in range(3):
            np.testing.assert_array_equal(batch.q[k][batch.exact[k]], ur5.ik_all(T[k]))


BAD = [
    (lambda T: T[:3], InputError, r"T must have shape \(4, 4\) or \(\.\.\., 4, 4\)"),
    (lambda T: T.ravel(), InputError, r"got shape \(16,\)"),
    (lambda T: T.tolist()[:3], InputError, r"got shape \(3, 4\)"),
    (lambda T: [r[:3] for r in T.tolist()], InputError, r"got shape \(4, 3\)"),
    (lambda T: T @ np.diag([1.01, 1.0, 1.0, 1.0]), InputError, "rigid transform"),
    (lambda T: np.where(np.eye(4) > 0, np.nan, T), InputError, "NaN"),
    (lambda T: [*T.tolist()[:3], [0, 0, 0, float("inf")]], InputError, "inf"),
    (lambda T: [*T.tolist()[:3], [0.1, 0, 0, 1]], InputError, "bottom row"),
    (lambda T: T @ np.diag([1.0, 1.0, -1.0, 1.0]), InputError, "rigid transform"),
    (lambda T: [["a"] * 4] * 4, InputTypeError, "T must be an array of real numbers"),
    (lambda T: None, InputTypeError, "T must be an array of real numbers"),
    (lambda T: 1.0, InputError, r"got shape \(\)"),
]


@pytest.mark.parametrize("call", CALLS.values(), ids=CALLS.keys())
@pytest.mark.parametrize(("bad", "error", "message"), BAD)
def test_a_bad_pose_gives_the_general_paths_outcome(ur5, call, bad, error, message):
    T = bad(pose(ur5, Q))
    spelled = general(T) if isinstance(T, np.ndarray | list) else T
    assert outcome(lambda: call(ur5, T)) == outcome(lambda: call(ur5, spelled))


#: The calls that take ``T`` as it is (``orthonormalize=True`` accepts a nearly rigid one).
PLAIN = {name: f for name, f in CALLS.items() if "orthonormalize" not in name}


@pytest.mark.parametrize("call", PLAIN.values(), ids=PLAIN.keys())
@pytest.mark.parametrize(("bad", "error", "message"), BAD)
def test_a_bad_pose_is_named(ur5, call, bad, error, message):
    with pytest.raises(error, match=message):
        call(ur5, bad(pose(ur5, Q)))


def test_float32_poses_are_checked_at_float32s_precision(ur5):
    T32 = pose(ur5, Q).astype(np.float32)
    # Not rigid to float64's tolerance, rigid to float32's: projected, then solved.
    np.testing.assert_array_equal(ur5.ik_all(T32), ur5.ik_all(target_poses(T32)))
    with pytest.raises(InputError, match="rigid transform"):
        ur5.ik_all(T32.astype(np.float64))
    np.testing.assert_array_equal(
        ur5.ik_all(T32.astype(np.float64), orthonormalize=True), ur5.ik_all(target_poses(T32))
    )


def test_the_bound_method_keeps_the_public_signature_and_docs(ur5):
    assert ur5.ik_all.__self__ is ur5._chain
    public = inspect.signature(rk.Robot.ik_all).parameters
    bound = inspect.signature(ur5.ik_all).parameters
    assert [(p.name, p.kind, p.default) for p in bound.values()] == [
        (p.name, p.kind, p.default) for p in public.values() if p.name != "self"
    ]
    assert "analytically" in rk.Robot.ik_all.__doc__ and "arm_angle" in rk.Robot.ik_all.__doc__
    T = pose(ur5, Q)
    # Positional and keyword spellings of the defaults give the same answer.
    want = ur5.ik_all(T).tobytes()
    for got in (
        ur5.ik_all(T, False, True, None, False, None),
        ur5.ik_all(T=T, info=0, limits=1, free=None, orthonormalize=0, arm_angle=None),
        rk.Robot.ik_all(ur5, T),
    ):
        assert got.tobytes() == want
    with pytest.raises(TypeError):
        ur5.ik_all(T, nonsense=1)
    with pytest.raises(TypeError):
        ur5.ik_all()


@pytest.fixture(scope="module")
def panda() -> rk.Robot:
    return rk.models.load("panda")


@pytest.fixture(scope="module")
def iiwa() -> rk.Robot:
    """The KUKA iiwa (SRS arm; link lengths 360, 420, 400 and 126 mm)."""
    return rk.Robot.from_dh(
        [
            rk.Revolute(d=0.36, alpha=-np.pi / 2),
            rk.Revolute(alpha=np.pi / 2),
            rk.Revolute(d=0.42, alpha=np.pi / 2),
            rk.Revolute(alpha=-np.pi / 2),
            rk.Revolute(d=0.4, alpha=-np.pi / 2),
            rk.Revolute(alpha=np.pi / 2),
            rk.Revolute(d=0.126),
        ]
    )


QP = np.array([0.1, -0.5, 0.2, -2.0, 0.1, 1.6, 0.4])


def test_free_goes_to_ik_free_through_the_bound_method(panda):
    T = panda.fk(QP)
    for info in (False, True):
        for spelled in (T, T.tolist(), np.asfortranarray(T)):
            got = panda.ik_all(spelled, info, free={6: 0.4})
            want = ik_free.solve(panda, T, {6: 0.4}, info, True)
            assert outcome(lambda g=got: g) == outcome(lambda w=want: w)
    sols = panda.ik_all(T, free={6: 0.4})
    assert np.abs(sols - QP).max(axis=1).min() < 1e-9
    batch = panda.ik_all(np.array([T, T]), free={6: [0.4, 0.4]})
    assert isinstance(batch, IKBatch)
    np.testing.assert_array_equal(batch.q[1][batch.exact[1]], sols)
    np.testing.assert_array_equal(
        panda.ik_all(T, limits=False, free={6: 0.4}),
        ik_free.solve(panda, T, {6: 0.4}, False, False),
    )


def test_arm_angle_goes_to_ik_arm_angle_through_the_bound_method(iiwa):
    q = np.array([0.2, 0.5, -0.3, 1.0, 0.4, -0.6, 0.1])
    T = iiwa.fk(q)
    psi = iiwa.arm_angle(q)
    for info in (False, True):
        got = iiwa.ik_all(T.tolist(), info, arm_angle=psi)
        want = ik_arm_angle.solve(iiwa, T, psi, info, True)
        assert outcome(lambda g=got: g) == outcome(lambda w=want: w)
    assert np.abs(iiwa.ik_all(T, arm_angle=psi) - q).max(axis=1).min() < 1e-9
    with pytest.raises(InputError, match="give either free"):
        iiwa.ik_all(T, free={2: 0.0}, arm_angle=psi)
    T32 = T.astype(np.float32)
    np.testing.assert_array_equal(
        iiwa.ik_all(T32, arm_angle=psi),
        ik_arm_angle.solve(iiwa, target_poses(T32), psi, False, True),
    )


def test_a_chain_without_its_robot_says_so():
    robot = rk.models.load("panda")
    chain, T = robot._chain, robot.fk(QP)
    del robot
    gc.collect()
    with pytest.raises(ModelError, match="needs the robot of this chain"):
        chain.ik_all(T, free={6: 0.4})


def test_a_held_result_is_never_reused(ur5):
    """A freed (k, n) result may come back from the pool; one still referred to never does."""
    T1, T2 = pose(ur5, Q), pose(ur5, Q + 0.3)
    a = ur5.ik_all(T1)
    a_copy = a.copy()
    view = ur5.ik_all(T1)[1:]
    view_copy = view.copy()
    info = ur5.ik_all(T1, info=True)
    q_of_info, info_copy = info.q, info.q.copy()
    result = ur5.ik(T1)
    q_of_result, result_copy = result.q, result.q.copy()
    for _ in range(50):
        b = ur5.ik_all(T2)
        assert b is not a and b.base is None
        ur5.ik_all(T2, info=True)
        ur5.ik(T2)
        del b
    np.testing.assert_array_equal(a, a_copy)
    np.testing.assert_array_equal(view, view_copy)
    np.testing.assert_array_equal(q_of_info, info_copy)
    np.testing.assert_array_equal(info.q, info_copy)
    np.testing.assert_array_equal(q_of_result, result_copy)
    np.testing.assert_array_equal(result.q, result_copy)
    # A result let go of is written whole when it comes back.
    ids = {id(ur5.ik_all(T1)) for _ in range(20)}
    assert len(ids) < 20
    np.testing.assert_array_equal(ur5.ik_all(T1), a_copy)


def test_four_threads_get_the_serial_answers(ur5):
    rng = np.random.default_rng(7)
    poses = [pose(ur5, q) for q in rng.uniform(-3, 3, (40, 6))]
    serial = [outcome(lambda T=T: ur5.ik_all(T)) for T in poses]
    serial_info = [outcome(lambda T=T: ur5.ik_all(T.tolist(), info=True)) for T in poses]
    serial_ik = [outcome(lambda T=T: ur5.ik(T, method="numeric")) for T in poses[:10]]
    failures: list[str] = []

    def work() -> None:
        for _ in range(3):
            for T, want, want_info in zip(poses, serial, serial_info, strict=True):
                if outcome(lambda T=T: ur5.ik_all(T)) != want:
                    failures.append("ik_all")
                if outcome(lambda T=T: ur5.ik_all(T.tolist(), info=True)) != want_info:
                    failures.append("info")
            for T, want in zip(poses[:10], serial_ik, strict=True):
                if outcome(lambda T=T: ur5.ik(T, method="numeric")) != want:
                    failures.append("ik")

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert failures == []


def test_the_numeric_call_reads_its_mask_and_start_as_before(ur5):
    T = pose(ur5, Q)
    mid = ur5.qlim.mean(axis=1)
    zero = ur5.ik(ur5.fk(mid), method="numeric")
    assert zero.iterations == 0 and zero.success and zero.status == "converged"
    assert zero.method == "numeric" and np.array_equal(zero.q, mid)
    closed = ur5.ik(T)
    assert closed.method == "analytic" and closed.iterations == 0
    np.testing.assert_allclose(reference_fk(ur5, closed.q), T, atol=1e-9)
    masked = ur5.ik(T.tolist(), mask="xyz", method="numeric")
    assert masked.success
    np.testing.assert_allclose(reference_fk(ur5, masked.q)[:3, 3], T[:3, 3], atol=1e-9)
    assert repr(masked) == repr(ur5.ik(general(T.tolist()), mask="xyz", method="numeric"))
