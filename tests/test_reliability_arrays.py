"""The array boundary (issue #18, items 1 and 3; issue #16's `out=` and float32 output).

Hostile arrays never abort the process or let a Rust panic reach Python: an input too large to
copy and an output numpy cannot make raise ``MemoryError`` or ``robokin.InputError``. Those
cases run in a subprocess, so that a regression (an abort) fails one test instead of killing
pytest. The batch methods write into the caller's ``out=`` array (checked: shape, dtype,
contiguity, writeable, no shared memory with an input) and give float32 on request, the
float64 values rounded once. Strided and broadcast inputs give what their contiguous copies
give, and the SIMD-lane batches give each configuration the bits of its single call, on any
number of threads."""

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import robokin as rk

UR5 = rk.models.load("ur5")
N = UR5.n


def run_isolated(code: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """Runs `code` in a fresh interpreter (with the environment `env`, or this one's),
    returning its result (an abort is a signal)."""
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
        env=env,
    )


def outcome(code: str) -> str:
    """The last line printed by `code`, which prints the type name of what it caught."""
    r = run_isolated(code)
    assert r.returncode == 0, f"the process died ({r.returncode}): {r.stderr[-2000:]}"
    return r.stdout.strip().splitlines()[-1]


CATCH = """
import numpy as np
import robokin as rk
ur5 = rk.models.load("ur5")
try:
    {call}
    print("returned")
except BaseException as e:
    print(type(e).__name__, e)
"""


def test_a_huge_broadcast_input_raises_memory_error_not_an_abort():
    # Read in place (not copied), so what does not fit is the (10⁹, 4, 4) output.
    last = outcome(CATCH.format(call="ur5.fk(np.broadcast_to(np.zeros(6), (10**9, 6)))"))
    assert last.startswith("MemoryError"), last
    assert "(1000000000, 4, 4)" in last


def test_a_huge_strided_input_that_must_be_copied_raises_memory_error():
    # Rows of a broadcast along an inner axis are not evenly spaced: a copy, reserved fallibly.
    call = "ur5.coriolis_matrix(np.broadcast_to(np.zeros((1, 2, 6)), (10**9, 2, 6)), np.zeros(6))"
    last = outcome(CATCH.format(call=call))
    assert last.startswith("MemoryError"), last


def test_too_many_output_dimensions_raise_input_error_not_a_panic():
    last = outcome(CATCH.format(call="ur5.fk_all(np.zeros((1,) * 62 + (6,)))"))
    assert last.startswith("InputError cannot make the output array of shape"), last
    assert "dimensions" in last


def test_an_output_too_large_for_memory_raises_memory_error():
    # A 1000-joint arm: a (10_000, 1000) q (80 MB) asks for an 80 GB mass-matrix batch.
    code = """
    import numpy as np
    import robokin as rk
    arm = rk.Robot.from_dh([rk.Revolute(a=0.01, mass=1.0, com=[0, 0, 0])] * 1000)
    try:
        arm.mass_matrix(np.zeros((10_000, 1000)))
        print("returned")
    except BaseException as e:
        print(type(e).__name__, e)
    """
    last = outcome(code)
    assert last.startswith("MemoryError"), last


# ------------------------------------------------------------------------------------ out=

RNG = np.random.default_rng(5)
Q = RNG.uniform(-3, 3, (37, N))
QD = RNG.uniform(-1, 1, (37, N))
TAU = RNG.uniform(-5, 5, (37, N))
WRENCH = RNG.uniform(-2, 2, (37, 6))
# Six joints with inertias (the zoo's UR5 has point masses: a singular mass matrix).
DYN = rk.Robot.from_dh(
    [
        rk.Revolute(
            a=0.3,
            alpha=(-1) ** k * 1.2,
            d=0.1,
            mass=2.0 - 0.2 * k,
            com=[-0.1, 0.02, 0.05],
            inertia=np.eye(3) * 1e-2,
            viscous=0.1 * k,
        )
        for k in range(N)
    ]
)


def _calls() -> dict:
    """Every batch method, as a function of `out=`/`dtype=` keywords."""
    r = DYN
    return {
        "fk": lambda **kw: r.fk(Q, **kw),
        "fk_all": lambda **kw: r.fk_all(Q, **kw),
        "jacobian": lambda **kw: r.jacobian(Q, **kw),
        "jacobian_tool": lambda **kw: r.jacobian(Q, "tool", **kw),
        "inverse_dynamics": lambda **kw: r.inverse_dynamics(Q, QD, TAU, **kw),
        "inverse_dynamics_wrench": lambda **kw: r.inverse_dynamics(Q, QD, TAU, wrench=WRENCH, **kw),
        "mass_matrix": lambda **kw: r.mass_matrix(Q, **kw),
        "coriolis_matrix": lambda **kw: r.coriolis_matrix(Q, QD, **kw),
        "gravity_torque": lambda **kw: r.gravity_torque(Q, **kw),
        "forward_dynamics": lambda **kw: r.forward_dynamics(Q, QD, TAU, **kw),
    }


CALLS = _calls()


@pytest.mark.parametrize("name", CALLS)
def test_out_is_written_and_returned(name):
    call = CALLS[name]
    want = call()
    assert want.dtype == np.float64
    out = np.full_like(want, np.nan)
    got = call(out=out)
    assert got is out
    assert np.array_equal(out, want)


@pytest.mark.parametrize("name", CALLS)
def test_float32_is_the_float64_result_rounded_once(name):
    call = CALLS[name]
    want = call().astype(np.float32)
    got = call(dtype=np.float32)
    assert got.dtype == np.float32
    assert np.array_equal(got, want)
    out = np.full(want.shape, np.nan, dtype=np.float32)
    assert call(out=out) is out
    assert np.array_equal(out, want)
    assert np.array_equal(call(dtype="float32", out=np.empty_like(out)), want)


def test_single_configurations_take_out_and_dtype():
    out = np.empty((4, 4))
    assert UR5.fk(Q[0], out=out) is out
    assert np.array_equal(out, UR5.fk(Q[0]))
    assert UR5.jacobian(Q[0], dtype=np.float32).dtype == np.float32
    m = np.empty((N, N))
    assert DYN.mass_matrix(Q[0], out=m) is m
    assert np.array_equal(m, DYN.mass_matrix(Q[0]))


@pytest.mark.parametrize(
    ("out", "says"),
    [
        (np.empty((36, 4, 4)), "got shape (36, 4, 4)"),
        (np.empty((37, 16)), "got shape (37, 16)"),
        (np.empty((37, 4, 4), dtype=np.int64), "got dtype int64"),
        (np.empty((37, 4, 4), order="F"), "got a non-contiguous array"),
        (np.empty((37, 4, 8))[:, :, ::2], "got a non-contiguous array"),
    ],
)
def test_a_wrong_out_says_what_was_expected(out, says):
    with pytest.raises(rk.InputError) as e:
        UR5.fk(Q, out=out)
    assert "out must be a C-contiguous, writeable numpy array" in str(e.value)
    assert "shape (37, 4, 4)" in str(e.value)
    assert says in str(e.value)


def test_a_read_only_out_is_refused():
    out = np.empty((37, 4, 4))
    out.flags.writeable = False
    with pytest.raises(rk.InputError, match="got a read-only array"):
        UR5.fk(Q, out=out)


def test_out_that_is_not_an_array_is_a_type_error():
    with pytest.raises(rk.InputTypeError, match="out must be"):
        UR5.fk(Q, out=[[0.0] * 4] * 4)


def test_out_sharing_memory_with_an_input_is_refused():
    buf = np.zeros(37 * 16)
    q = buf[: 37 * N].reshape(37, N)
    q[:] = Q
    with pytest.raises(rk.InputError, match="sharing memory with an input"):
        UR5.fk(q, out=buf.reshape(37, 4, 4))
    tau = np.zeros((37, N))
    with pytest.raises(rk.InputError, match="sharing memory with an input"):
        DYN.inverse_dynamics(Q, QD, tau, out=tau)


def test_dtype_must_be_float64_or_float32_and_agree_with_out():
    with pytest.raises(rk.InputError, match=r"dtype must be numpy\.float64 or numpy\.float32"):
        UR5.fk(Q, dtype=np.int32)
    with pytest.raises(rk.InputError, match=r"dtype must be numpy\.float64 or numpy\.float32"):
        UR5.fk(Q, dtype="not a dtype")
    with pytest.raises(rk.InputError, match="of dtype float32 and shape"):
        UR5.fk(Q, dtype=np.float32, out=np.empty((37, 4, 4)))
    assert UR5.fk(Q, dtype=np.float64).dtype == np.float64


# --------------------------------------------------------------------- strided inputs, lanes


def test_strided_and_broadcast_inputs_give_the_contiguous_results():
    wide = np.zeros((37, 2 * N))
    wide[:, ::2] = Q
    fortran = np.asfortranarray(Q)
    for q in (wide[:, ::2], fortran, Q[::-1][::-1]):
        assert not q.flags.c_contiguous or q is not Q
        assert np.array_equal(UR5.fk(q), UR5.fk(Q))
        assert np.array_equal(UR5.jacobian(q), UR5.jacobian(Q))
    one = np.broadcast_to(Q[3], (1000, N))
    assert np.array_equal(UR5.fk(one), np.broadcast_to(UR5.fk(Q[3]), (1000, 4, 4)))
    qd = np.broadcast_to(QD[0], (37, N))
    assert np.array_equal(DYN.coriolis_matrix(Q, qd), DYN.coriolis_matrix(Q, QD[0]))


@pytest.mark.parametrize("count", [1, 3, 4, 5, 9, rk._core.PARALLEL_MIN + 3])
def test_lane_batches_give_the_bits_of_single_calls(count):
    q = np.random.default_rng(count).uniform(-7, 7, (count, N))
    t, frames = UR5.fk(q), UR5.fk_all(q)
    jb, jt = UR5.jacobian(q), UR5.jacobian(q, "tool")
    for k in range(count):
        assert np.array_equal(t[k], UR5.fk(q[k]))
        assert np.array_equal(frames[k], UR5.fk_all(q[k]))
        assert np.array_equal(jb[k], UR5.jacobian(q[k]))
        assert np.array_equal(jt[k], UR5.jacobian(q[k], "tool"))


@pytest.mark.parametrize("threads", [1, 2, 3])
def test_batches_give_the_same_bits_on_any_number_of_threads(threads, tmp_path):
    # RAYON_NUM_THREADS threads in all: the caller and a pool of the others (named
    # robokin-batch-i, counted in /proc), each claiming blocks of the batch in turn.
    code = f"""
        import os, numpy as np, robokin as rk
        ur5 = rk.models.load("ur5")
        q = np.random.default_rng(7).uniform(-3, 3, (20_003, 6))
        qd, qdd = np.cos(q), np.sin(2 * q)
        np.savez({str(tmp_path / "out.npz")!r}, fk=ur5.fk(q), jacobian=ur5.jacobian(q),
                 rnea=ur5.inverse_dynamics(q, qd, qdd), crba=ur5.mass_matrix(q))
        names = [open(f"/proc/self/task/{{t}}/comm").read().strip()
                 for t in os.listdir("/proc/self/task")]
        print(sum(n.startswith("robokin-batch") for n in names))
    """
    r = run_isolated(code, env={**os.environ, "RAYON_NUM_THREADS": str(threads)})
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.split()[-1] == str(threads - 1)
    got = np.load(tmp_path / "out.npz")
    q = np.random.default_rng(7).uniform(-3, 3, (20_003, 6))
    qd, qdd = np.cos(q), np.sin(2 * q)
    assert np.array_equal(got["fk"], UR5.fk(q))
    assert np.array_equal(got["jacobian"], UR5.jacobian(q))
    assert np.array_equal(got["rnea"], UR5.inverse_dynamics(q, qd, qdd))
    assert np.array_equal(got["crba"], UR5.mass_matrix(q))


def test_ik_batch_results_too_large_for_memory_raise_memory_error():
    # The address space capped so that the poses and the solver's buffer fit and the result
    # arrays built from it do not: each of those is reserved fallibly too.
    code = """
    import resource
    import numpy as np
    import robokin as rk
    ur5 = rk.models.load("ur5")
    T = np.ascontiguousarray(np.broadcast_to(ur5.fk(np.full(6, 0.3)), (2_000_000, 4, 4)))
    used = int(open("/proc/self/statm").read().split()[0]) * resource.getpagesize()
    cap = used + int(1.6e9)  # the buffer (0.93 GB) fits, the 0.77 GB of solutions do not
    resource.setrlimit(resource.RLIMIT_AS, (cap, cap))
    try:
        ur5.ik_all(T)
        print("returned")
    except BaseException as e:
        print(type(e).__name__, e)
    """
    last = outcome(code)
    assert last.startswith("MemoryError"), last
