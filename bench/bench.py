"""Side-by-side benchmark of robokin against Pinocchio and roboticstoolbox-python (RTB), UR5.

Times, from Python and in one run, forward kinematics and the base-frame Jacobian per call and
over a batch of 100,000 configurations, prints tables of times (median and min of interleaved
repeats) and of ratios to robokin, and checks robokin against its performance goals. Before timing it verifies that the
Pinocchio model built from robokin's DH rows computes the same fk and Jacobian (to 1e-12).

    python bench/bench.py            # full run, about a minute
    python bench/bench.py --quick    # about 25 s: fewer and shorter repeats
    python bench/bench.py --json out.json

See bench/README.md for what each row measures and how to read the table.
"""

from __future__ import annotations

import argparse
import atexit
import importlib.metadata
import json
import os
import platform
import statistics
import subprocess
import sys
import timeit
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import roboticstoolbox as rtb

import robokin as rk

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from reference import pinocchio_from_dh

BATCH = 100_000
TOLERANCE = 1e-12
CHECK_CONFIGS = 1_000
# The configuration of the criterion benchmark of the core (crates/robokin/benches).
Q_CALL = np.array([0.1, -1.2, 0.8, 0.3, -0.5, 1.1])
URDF_TAIL = "ur_description/urdf/ur5_robot.urdf"
FFK = "framesForwardKinematics + oMf[fid].homogeneous"
FK_UPDATE = "forwardKinematics + updateFramePlacement(fid).homogeneous"
FRAME_JACOBIAN = "computeFrameJacobian(..., LOCAL_WORLD_ALIGNED)"
ENV_VARS = (
    "OPENBLAS_CORETYPE",
    "OPENBLAS_L2_SIZE",
    "OPENBLAS_NUM_THREADS",
    "OMP_NUM_THREADS",
    "RAYON_NUM_THREADS",
)


@dataclass(frozen=True)
class Settings:
    """How long to measure: repeats per case, seconds per repeat, RTB batch subset size."""

    name: str
    repeats: int
    target: float
    rtb_subset: int
    stress: int = 0


FULL = Settings("full", repeats=7, target=0.2, rtb_subset=2_000)
QUICK = Settings("quick", repeats=3, target=0.05, rtb_subset=200)


@dataclass
class Case:
    """One timed statement. ``scale`` turns a run over a subset into the full batch's time."""

    lib: str
    call: str
    stmt: str
    env: dict[str, Any]
    scale: float = 1.0
    note: str = ""
    samples: list[float] = field(default_factory=list)

    @property
    def median(self) -> float:
        return statistics.median(self.samples)

    @property
    def best(self) -> float:
        return min(self.samples)


@dataclass
class Group:
    """Cases timed together, repeats interleaved; the first case (robokin) is the reference."""

    title: str
    cases: list[Case]
    configs: int = 1


@dataclass
class Goal:
    """Passes when every reference takes at least ``factor`` times as long as robokin, judged on
    the min times: each row's quietest repeat, the least disturbed by other work on the machine."""

    text: str
    group: Group
    references: list[Case]
    factor: float

    def ratios(self) -> list[tuple[float, float]]:
        """(ratio of medians, ratio of mins) of each reference to robokin."""
        me = self.group.cases[0]
        return [(ref.median / me.median, ref.best / me.best) for ref in self.references]

    def passed(self) -> bool:
        return all(best >= self.factor for _, best in self.ratios())


# ------------------------------------------------------------------------------------ models

# A uniform ball of this radius about each centre of mass: UR publishes no inertia tensors for
# the UR5 (see its data file), and point masses leave joint 6 without inertia. The values do
# not change the work done, only the numbers.
BALL_RADIUS = 0.05


def ur5() -> rk.Robot:
    """The zoo's UR5 (DH rows, masses and centres of mass from Universal Robots) with each
    link's inertia that of a uniform ball of radius ``BALL_RADIUS`` about its centre of mass."""
    robot = rk.models.load("ur5")
    links = [
        replace(link, inertia=0.4 * link.mass * BALL_RADIUS**2 * np.eye(3))
        for link in robot.links or []
    ]
    return rk.Robot.from_dh(links, "standard", robot.name, robot.base, robot.tool)


def urdf_path() -> Path:
    """The UR5 URDF of example-robot-data. Its PyPI (cmeel) package ships the robot files
    under site-packages/cmeel.prefix/share but no ``example_robot_data`` module."""
    for f in importlib.metadata.files("example-robot-data") or []:
        if f.as_posix().endswith(URDF_TAIL):
            return Path(str(f.locate()))
    sys.exit(f"example-robot-data does not contain {URDF_TAIL}")


@dataclass
class PinModel:
    """A Pinocchio model with its data and the id of its tool frame."""

    model: pin.Model
    data: pin.Data
    fid: int

    @classmethod
    def of(cls, model: pin.Model, fid: int) -> PinModel:
        return cls(model, model.createData(), fid)

    def env(self, **extra: Any) -> dict[str, Any]:
        return {"pin": pin, "m": self.model, "d": self.data, "f": self.fid, **extra}


@dataclass
class Subjects:
    """The UR5 of each library: robokin's (with inertias, :func:`ur5`), Pinocchio's two (the
    DH one with the same inertias), RTB's (and its ETS)."""

    robot: rk.Robot
    pins: dict[str, PinModel]
    rtb_robot: rtb.DHRobot
    ets: rtb.ETS

    @classmethod
    def load(cls) -> Subjects:
        robot = ur5()
        urdf = pin.buildModelFromUrdf(str(urdf_path()))
        rtb_robot = rtb.models.DH.UR5()
        return cls(
            robot,
            {
                "DH": PinModel.of(*pinocchio_from_dh(robot)),
                "URDF": PinModel.of(urdf, urdf.getFrameId("tool0")),
            },
            rtb_robot,
            rtb_robot.ets(),
        )


# ---------------------------------------------------------------------- loops over peer calls


def pin_fk_loop(model: pin.Model, data: pin.Data, fid: int, Q: np.ndarray) -> np.ndarray:
    """Tool poses by ``framesForwardKinematics`` and ``oMf[fid].homogeneous``, one q at a time."""
    out = np.empty((len(Q), 4, 4))
    for k, q in enumerate(Q):
        pin.framesForwardKinematics(model, data, q)
        out[k] = data.oMf[fid].homogeneous
    return out


def pin_fk_update_loop(model: pin.Model, data: pin.Data, fid: int, Q: np.ndarray) -> np.ndarray:
    """Tool poses by ``forwardKinematics`` and ``updateFramePlacement`` (only that frame)."""
    out = np.empty((len(Q), 4, 4))
    for k, q in enumerate(Q):
        pin.forwardKinematics(model, data, q)
        out[k] = pin.updateFramePlacement(model, data, fid).homogeneous
    return out


def pin_jacobian_loop(model: pin.Model, data: pin.Data, fid: int, Q: np.ndarray) -> np.ndarray:
    """Jacobians by ``computeFrameJacobian`` (LOCAL_WORLD_ALIGNED, fk included), one at a time."""
    out = np.empty((len(Q), 6, model.nv))
    for k, q in enumerate(Q):
        out[k] = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
    return out


def rtb_fkine_loop(robot: rtb.DHRobot, Q: np.ndarray) -> np.ndarray:
    """Tool poses by RTB's ``DHRobot.fkine(q).A``, one q at a time."""
    out = np.empty((len(Q), 4, 4))
    for k, q in enumerate(Q):
        out[k] = robot.fkine(q).A
    return out


def loop(f: Callable[[np.ndarray], np.ndarray], Q: np.ndarray) -> np.ndarray:
    """``f(q)`` for each row of ``Q``, stacked."""
    first = f(Q[0])
    out = np.empty((len(Q), *first.shape))
    for k, q in enumerate(Q):
        out[k] = f(q)
    return out


# ---------------------------------------------------------------------------------- checks


def max_diff(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)))


def verify_dh_model(robot: rk.Robot, p: PinModel, Q: np.ndarray) -> dict[str, float]:
    """Largest differences between robokin (per call and batched) and the DH Pinocchio model."""
    model, data, fid = p.model, p.data, p.fid
    fk_pin = pin_fk_loop(model, data, fid, Q)
    jac_pin = pin_jacobian_loop(model, data, fid, Q)
    return {
        "fk": max(
            max_diff(robot.fk(Q), fk_pin),
            max_diff(loop(robot.fk, Q), fk_pin),
            max_diff(pin_fk_update_loop(model, data, fid, Q), fk_pin),
        ),
        "jacobian": max(
            max_diff(robot.jacobian(Q), jac_pin), max_diff(loop(robot.jacobian, Q), jac_pin)
        ),
    }


def verify_rtb_paths(robot: rtb.DHRobot, ets: rtb.ETS, Q: np.ndarray) -> dict[str, float]:
    """Largest differences between RTB's C (ETS) path and its Python DHRobot path."""
    return {
        "fk": max_diff(ets.eval(Q), rtb_fkine_loop(robot, Q)),
        "jacobian": max_diff(loop(ets.jacob0, Q), loop(robot.jacob0, Q)),
    }


# ------------------------------------------------------------------------------------ timing


def calibrate(timer: timeit.Timer, target: float) -> int:
    """A number of runs that takes about ``target`` seconds (the calls so far warm up)."""
    number = 1
    while (elapsed := timer.timeit(number)) < target / 10:
        number *= 10
    return max(1, round(number * target / elapsed))


def measure(group: Group, settings: Settings) -> None:
    """Fills each case's samples (seconds per run, scaled); repeats of the cases interleave
    so that drift of the machine's speed hits all of them alike."""
    timers = [timeit.Timer(c.stmt, globals=c.env) for c in group.cases]
    numbers = [calibrate(t, settings.target) for t in timers]
    for _ in range(settings.repeats):
        for case, timer, number in zip(group.cases, timers, numbers, strict=True):
            case.samples.append(timer.timeit(number) / number * case.scale)


def fmt_time(seconds: float) -> str:
    for unit, size in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6)):
        if seconds >= size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds / 1e-9:.3g} ns"


def print_group(group: Group) -> None:
    ref = group.cases[0]
    batch = group.configs > 1
    width = max(len(c.call) for c in group.cases)
    print(f"\n{group.title}")
    head = f"  {'library':<15} {'call':<{width}} {'median':>9} {'min':>9}"
    head += f" {'per config':>10}" if batch else ""
    print(f"{head} {'vs robokin':>10} {'(min)':>7}  note")
    for c in group.cases:
        row = f"  {c.lib:<15} {c.call:<{width}} {fmt_time(c.median):>9} {fmt_time(c.best):>9}"
        row += f" {fmt_time(c.median / group.configs):>10}" if batch else ""
        ratios = f"{c.median / ref.median:>9.2f}x {c.best / ref.best:>6.2f}x"
        print(f"{row} {ratios}  {c.note}".rstrip())


# ------------------------------------------------------------------------------------ setup


def environment() -> dict[str, Any]:
    cpu = platform.processor()
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.exists():
        names = [ln for ln in cpuinfo.read_text().splitlines() if ln.startswith("model name")]
        cpu = names[0].split(":", 1)[1].strip() if names else cpu
    blas = np.show_config(mode="dicts")["Build Dependencies"]["blas"]
    return {
        "python": f"{platform.python_version()} ({platform.python_implementation()})",
        "platform": f"{platform.system()} {platform.machine()}",
        "cpu": cpu,
        "cpu_count": os.cpu_count(),
        "cpus_usable": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
        "numpy": np.__version__,
        "numpy_blas": f"{blas.get('name')} {blas.get('version')}",
        "pinocchio": pin.__version__,
        "roboticstoolbox": importlib.metadata.version("roboticstoolbox-python"),
        "spatialmath": importlib.metadata.version("spatialmath-python"),
        "example_robot_data": importlib.metadata.version("example-robot-data"),
        "robokin": rk.__version__,
        "env": {name: os.environ.get(name) for name in ENV_VARS},
    }


def print_environment(env: dict[str, Any], settings: Settings) -> None:
    print(f"robokin side-by-side benchmark, UR5 ({settings.name} mode)")
    print(f"python {env['python']} on {env['platform']}, {env['cpu']}")
    print(f"CPUs: {env['cpu_count']} ({env['cpus_usable']} usable by this process)")
    print(
        f"numpy {env['numpy']} (BLAS {env['numpy_blas']}), pinocchio {env['pinocchio']}, "
        f"roboticstoolbox {env['roboticstoolbox']} (spatialmath {env['spatialmath']}), "
        f"example-robot-data {env['example_robot_data']}, robokin {env['robokin']}"
    )
    print("  ".join(f"{k}={'unset' if v is None else v}" for k, v in env["env"].items()))
    if settings.stress:
        print(f"stress: {settings.stress} processes spinning beside this run (--stress)")
    print(
        f"times: median and min of {settings.repeats} interleaved repeats of about "
        f"{settings.target:g} s each; vs robokin = median / robokin's median, (min) = min / "
        "robokin's min (>1: robokin faster); goals are judged on the min ratios"
    )


# ------------------------------------------------------------------------------------ groups


def call_groups(s: Subjects, q: np.ndarray) -> tuple[list[Group], list[Goal]]:
    """Per-call fk and Jacobian of every library, and the breakdown of robokin's call."""
    ffk = {
        k: Case(
            f"Pinocchio {k}",
            FFK,
            "pin.framesForwardKinematics(m, d, q); d.oMf[f].homogeneous",
            p.env(q=q),
        )
        for k, p in s.pins.items()
    }
    update = [
        Case(
            f"Pinocchio {k}",
            FK_UPDATE,
            "pin.forwardKinematics(m, d, q); pin.updateFramePlacement(m, d, f).homogeneous",
            p.env(q=q),
        )
        for k, p in s.pins.items()
    ]
    fk = Group(
        "forward kinematics, one call (q of shape (6,) -> 4x4 array)",
        [
            Case("robokin", "robot.fk(q)", "fk(q)", {"fk": s.robot.fk, "q": q}),
            *ffk.values(),
            *update,
            Case(
                "RTB",
                "DHRobot.fkine(q)",
                "fkine(q)",
                {"fkine": s.rtb_robot.fkine, "q": q},
                note="returns an SE3; pure Python",
            ),
            Case(
                "RTB",
                "ets.eval(q)",
                "ev(q)",
                {"ev": s.ets.eval, "q": q},
                note="C path (_fknm_c), returns ndarray",
            ),
        ],
    )
    frame_jac = {
        k: Case(
            f"Pinocchio {k}",
            FRAME_JACOBIAN,
            "pin.computeFrameJacobian(m, d, q, f, w)",
            p.env(q=q, w=pin.LOCAL_WORLD_ALIGNED),
            note="fk included",
        )
        for k, p in s.pins.items()
    }
    jac = Group(
        "Jacobian, one call (base frame, rows [v; w], 6x6 array)",
        [
            Case("robokin", "robot.jacobian(q)", "jac(q)", {"jac": s.robot.jacobian, "q": q}),
            *frame_jac.values(),
            Case(
                "RTB",
                "DHRobot.jacob0(q)",
                "j0(q)",
                {"j0": s.rtb_robot.jacob0, "q": q},
                note="pure Python",
            ),
            Case(
                "RTB",
                "ets.jacob0(q)",
                "j0(q)",
                {"j0": s.ets.jacob0, "q": q},
                note="C path (_fknm_c)",
            ),
        ],
    )
    goals = [
        Goal("fk per call no slower than Pinocchio's", fk, list(ffk.values()), 1.0),
        Goal("jacobian per call no slower than Pinocchio's", jac, list(frame_jac.values()), 1.0),
    ]
    return [fk, jac, overhead_group(s.robot, q)], goals


def overhead_group(robot: rk.Robot, q: np.ndarray) -> Group:
    """robokin's call against its parts: the PyO3 method alone, a call into the extension
    that returns an array (or an int) without computing anything, and numpy's own floor."""
    chain = robot._chain
    return Group(
        "where robokin's per-call time goes (vs robokin = share of robot.fk(q))",
        [
            Case("robokin", "robot.fk(q)", "fk(q)", {"fk": robot.fk, "q": q}),
            Case(
                "robokin",
                "robot._chain.fk(q)",
                "fk(q)",
                {"fk": chain.fk, "q": q},
                note="the PyO3 method itself: Robot binds it on the instance as robot.fk",
            ),
            Case("robokin", "robot.jacobian(q)", "jac(q)", {"jac": robot.jacobian, "q": q}),
            Case(
                "robokin",
                "robot._chain.jacobian(q, 'base')",
                "jac(q, 'base')",
                {"jac": chain.jacobian, "q": q},
            ),
            Case(
                "robokin",
                "robot._chain.base",
                "c.base",
                {"c": chain},
                note="PyO3 getter making a new 4x4 array: no q, no kinematics",
            ),
            Case(
                "robokin",
                "robot._chain.n",
                "c.n",
                {"c": chain},
                note="PyO3 getter returning an int: the cost of crossing into Rust",
            ),
            Case(
                "numpy",
                "np.empty((4, 4))",
                "empty((4, 4))",
                {"empty": np.empty},
                note="floor: any call that returns a new array",
            ),
        ],
    )


def batch_groups(s: Subjects, Q: np.ndarray, subset: int) -> tuple[list[Group], list[Goal]]:
    """fk and Jacobian over all of ``Q``; RTB's Python loops run on ``Q[:subset]``, scaled."""
    Q_sub = Q[:subset]
    scale = len(Q) / subset
    sub = f"measured on {subset:,} configs, x{scale:g}"
    n = len(Q)

    def loop_case(kind: str, label: str, run: Callable[..., np.ndarray]) -> Case:
        env = s.pins[kind].env(run=run, Q=Q)
        return Case(
            f"Pinocchio {kind}", f"loop: {label}", "run(m, d, f, Q)", env, note="Python loop"
        )

    fk_loops = [loop_case(k, FFK, pin_fk_loop) for k in s.pins]
    jac_loops = [loop_case(k, FRAME_JACOBIAN, pin_jacobian_loop) for k in s.pins]
    robokin_note = "parallel, GIL released"

    def into_case(name: str, f: Callable[..., np.ndarray], tail: tuple[int, ...]) -> Case:
        """robokin's batch into a preallocated array (no allocation, no page faults)."""
        env = {"f": f, "Q": Q, "O": np.zeros((n, *tail))}
        note = "into the caller's array"
        return Case("robokin", f"robot.{name}(Q, out=O)", "f(Q, out=O)", env, note=note)

    fk = Group(
        f"forward kinematics, batch of {n:,} (Q of shape ({n:,}, 6) -> ({n:,}, 4, 4))",
        [
            Case("robokin", "robot.fk(Q)", "fk(Q)", {"fk": s.robot.fk, "Q": Q}, note=robokin_note),
            into_case("fk", s.robot.fk, (4, 4)),
            *fk_loops,
            *(loop_case(k, FK_UPDATE, pin_fk_update_loop) for k in s.pins),
            Case("RTB", "ets.eval(Q)", "ev(Q)", {"ev": s.ets.eval, "Q": Q}, note="batched in C"),
            Case(
                "RTB",
                "loop: DHRobot.fkine(q).A",
                "run(r, Q)",
                {"run": rtb_fkine_loop, "r": s.rtb_robot, "Q": Q_sub},
                scale,
                sub,
            ),
        ],
        n,
    )
    jac = Group(
        f"Jacobian, batch of {n:,} (Q of shape ({n:,}, 6) -> ({n:,}, 6, 6))",
        [
            Case(
                "robokin",
                "robot.jacobian(Q)",
                "jac(Q)",
                {"jac": s.robot.jacobian, "Q": Q},
                note=robokin_note,
            ),
            into_case("jacobian", s.robot.jacobian, (6, 6)),
            Case(
                "numpy",
                "J.fill(1.0)",
                "J.fill(1.0)",
                {"J": np.zeros((n, 6, 6))},
                note="the write-bandwidth floor: the same bytes, no work",
            ),
            *jac_loops,
            Case(
                "RTB",
                "loop: ets.jacob0(q)",
                "run(j0, Q)",
                {"run": loop, "j0": s.ets.jacob0, "Q": Q_sub},
                scale,
                sub,
            ),
            Case(
                "RTB",
                "loop: DHRobot.jacob0(q)",
                "run(j0, Q)",
                {"run": loop, "j0": s.rtb_robot.jacob0, "Q": Q_sub},
                scale,
                sub,
            ),
        ],
        n,
    )
    goals = [
        Goal(
            f"fk batch of {n:,} >= 20x faster than a Python loop over Pinocchio", fk, fk_loops, 20.0
        ),
        Goal(
            f"jacobian batch of {n:,} >= 20x faster than a Python loop over Pinocchio",
            jac,
            jac_loops,
            20.0,
        ),
    ]
    return [fk, jac], goals


def report(
    settings: Settings,
    env: dict[str, Any],
    checks: dict[str, dict[str, float]],
    groups: list[Group],
    goals: list[Goal],
) -> dict[str, Any]:
    """Everything printed, as plain data for ``--json``."""
    return {
        "mode": settings.name,
        "stress": settings.stress,
        "environment": env,
        "checks": checks,
        "groups": [
            {
                "title": g.title,
                "configs": g.configs,
                "cases": [
                    {
                        "library": c.lib,
                        "call": c.call,
                        "note": c.note,
                        "scale": c.scale,
                        "median_s": c.median,
                        "min_s": c.best,
                        "samples_s": c.samples,
                        "vs_robokin_median": c.median / g.cases[0].median,
                        "vs_robokin_min": c.best / g.cases[0].best,
                    }
                    for c in g.cases
                ],
            }
            for g in groups
        ],
        "goals": [
            {
                "goal": g.text,
                "passed": g.passed(),
                "factor": g.factor,
                "references": [ref.lib for ref in g.references],
                "ratios_median_min": g.ratios(),
            }
            for g in goals
        ],
    }


# Spins until its parent is gone, so that a killed benchmark leaves no spinner behind.
_SPIN = "import os, sys\nwhile os.getppid() == int(sys.argv[1]):\n    sum(range(100_000))"


# The spinners this process started (``spin``).
STRESS_PROCS: list[subprocess.Popen[bytes]] = []


def spin(count: int) -> None:
    """Starts ``count`` processes that each keep a core busy until this one exits: a loaded
    machine on purpose, the same from run to run, for goals that must hold under load. With
    ``k`` spinners on ``c`` cores each thread gets about ``c / (k + threads)`` of a core, so a
    batch on two threads keeps less of its lead over a one-thread loop than on a quiet machine.
    The processes are kept in ``STRESS_PROCS``."""
    procs = [
        subprocess.Popen([sys.executable, "-c", _SPIN, str(os.getpid())]) for _ in range(count)
    ]
    STRESS_PROCS.extend(procs)

    def stop() -> None:
        for p in procs:
            p.kill()
            p.wait()

    atexit.register(stop)


def command_line(doc: str, argv: list[str] | None) -> tuple[argparse.Namespace, Settings]:
    """The options every benchmark script takes (``--quick``, ``--json FILE``, ``--stress N``)
    and the settings they pick; ``doc`` is the script's docstring. ``--stress N`` starts ``N``
    spinning processes (:func:`spin`) for the rest of the run."""
    parser = argparse.ArgumentParser(description=doc.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="short run: fewer, shorter repeats")
    parser.add_argument("--json", metavar="FILE", type=Path, help="also write the numbers here")
    parser.add_argument(
        "--stress",
        metavar="N",
        type=int,
        default=0,
        help="run beside N processes that each keep a core busy (a loaded machine on purpose)",
    )
    args = parser.parse_args(argv)
    if args.stress < 0:
        parser.error("--stress takes a count of processes, 0 or more")
    spin(args.stress)
    return args, replace(QUICK if args.quick else FULL, stress=args.stress)


def main(argv: list[str] | None = None) -> int:
    from goal_table import goal_groups, kinematics_rows, print_goal_table

    args, settings = command_line(__doc__, argv)
    load_start = os.getloadavg()
    env = environment()
    print_environment(env, settings)
    s = Subjects.load()
    rng = np.random.default_rng(2024)
    Q = s.robot.random_q(BATCH, rng=rng)
    QD, QDD = rng.uniform(-1, 1, (2, BATCH, s.robot.n))
    checks = {
        "pinocchio_dh_vs_robokin": verify_dh_model(s.robot, s.pins["DH"], Q[:CHECK_CONFIGS]),
        "rtb_ets_vs_dhrobot": verify_rtb_paths(s.rtb_robot, s.ets, Q[:CHECK_CONFIGS]),
    }
    err, rtb_err = checks["pinocchio_dh_vs_robokin"], checks["rtb_ets_vs_dhrobot"]
    print(
        f"\ncheck: Pinocchio DH model vs robokin, {CHECK_CONFIGS:,} random q (per call and "
        f"batched): max |fk err| {err['fk']:.1e}, max |jacobian err| {err['jacobian']:.1e} "
        f"(tolerance {TOLERANCE:g})"
    )
    print(
        f"check: RTB ets (C) vs RTB DHRobot (Python): max |fk err| {rtb_err['fk']:.1e}, "
        f"max |jacobian err| {rtb_err['jacobian']:.1e}"
    )
    if max(err.values()) > TOLERANCE:
        print("the Pinocchio DH model does not agree with robokin: not timing", file=sys.stderr)
        return 1

    call, call_goals = call_groups(s, Q_CALL.copy())
    batch, batch_goals = batch_groups(s, Q, settings.rtb_subset)
    more_calls, more_batches, rows = goal_groups(s, Q, QD, QDD, settings.name)
    # Every per-call group before the batches (whose worker threads may still be winding down).
    groups = call + more_calls + batch + more_batches
    goals = call_goals + batch_goals
    rows = kinematics_rows(groups) + rows
    run(groups, goals, settings)
    print_goal_table(rows, load_start, os.getloadavg(), settings.stress)
    if args.json:
        data = report(settings, env, checks, groups, goals)
        data["goal_table"] = [r.as_dict() for r in rows]
        write_json(args.json, data)
    return 0


def run(groups: list[Group], goals: list[Goal], settings: Settings) -> None:
    """Times and prints every group, then the goals with their ratios."""
    for group in groups:
        measure(group, settings)
        print_group(group)
    print("\ngoals")
    for goal in goals:
        detail = "; ".join(
            f"{ref.lib}: {best:.2f}x min, {median:.2f}x median"
            for ref, (median, best) in zip(goal.references, goal.ratios(), strict=True)
        )
        print(f"  {'PASS' if goal.passed() else 'MISS'}  {goal.text}  ({detail})")


def write_json(path: Path, data: dict[str, Any]) -> None:
    path.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    print(f"\nwrote {path}")


if __name__ == "__main__":
    sys.exit(main())
