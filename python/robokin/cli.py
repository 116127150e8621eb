"""The ``robokin`` command: forward kinematics, Jacobians and singularity reports of a zoo
model or a table file, from the shell.

    robokin report                       # the default arm (the assignment's Stanford RRPR)
    robokin fk ur5 --q 0 -pi/2 0 -pi/2 0 0
    robokin jacobian scara.dh --q pi/6,pi/6,1,0 --param l1=0.5
    robokin singularity planar_2r --q 0.3 0
    robokin models
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from . import expr, models
from .errors import Error, ModelError
from .report import fmt_number, format_matrix
from .robot import Robot

DEFAULT_MODEL = "stanford_rrpr"


def _load(spec: str, params: dict[str, float]) -> Robot:
    p = Path(spec)
    if p.suffix.lower() in (".dh", ".toml", ".txt", ".md") or p.is_file() or "/" in spec:
        return Robot.load(p, **params)
    model = models.load(spec, **params)
    if not isinstance(model, Robot):
        raise ModelError(
            f"'{spec}' is a mechanism (bodies and their dynamics), not an arm these commands "
            "take; use it from Python: rk.models.load(name).symbolic()"
        )
    return model


def _params(items: Sequence[str]) -> dict[str, float]:
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise Error(f"--param expects name=value, got '{item}'")
        try:
            out[name.strip()] = expr.value(value)
        except expr.ExprError as e:
            raise Error(f"--param {name.strip()}: {e}") from None
    return out


def _q(robot: Robot, text: str | None) -> np.ndarray:
    if text is None:
        return robot.home
    parts = [t for t in text.replace(",", " ").split() if t]
    try:
        q = np.array([expr.value(t) for t in parts], dtype=float)
    except expr.ExprError as e:
        raise Error(f"--q: {e}") from None
    if len(q) != robot.n:
        raise Error(
            f"--q needs {robot.n} values for {robot.name or 'this robot'} ({robot.joint_types}), got {len(q)}"
        )
    return q


def _gather_q(argv: list[str]) -> list[str]:
    """Joins the values after ``--q`` into one argument, so that ``--q -pi/2 0`` works (argparse
    would take ``-pi/2`` for an option)."""
    out: list[str] = []
    i = 0
    while i < len(argv):
        tok = argv[i]
        if tok in ("--q", "-q"):
            vals = []
            i += 1
            while i < len(argv) and not (
                argv[i].startswith("--") or re.fullmatch(r"-[A-Za-z]", argv[i])
            ):
                vals.append(argv[i])
                i += 1
            out.append("--q=" + " ".join(vals))
            continue
        out.append(tok)
        i += 1
    return out


def _header(robot: Robot, q: np.ndarray) -> str:
    qs = ", ".join(fmt_number(x) for x in q)
    return f"{robot.name or 'robot'} ({robot.n} joints, {robot.joint_types}) at q = [{qs}]"


def cmd_fk(robot: Robot, q: np.ndarray, all_frames: bool = False) -> dict:
    if all_frames:
        frames = robot.fk_all(q)
        text = [_header(robot, q)] + [
            f"H_0^{i} =\n{format_matrix(h)}" for i, h in enumerate(frames)
        ]
        return {"text": "\n".join(text), "json": {"fk_all": frames.tolist()}}
    t = robot.fk(q)
    return {
        "text": f"{_header(robot, q)}\nT (base to tool) =\n{format_matrix(t)}",
        "json": {"fk": t.tolist()},
    }


def cmd_jacobian(robot: Robot, q: np.ndarray, frame: str = "base") -> dict:
    j = robot.jacobian(q, frame)
    text = f"{_header(robot, q)}\nJ ({frame} frame, rows [vx vy vz ωx ωy ωz]) =\n{format_matrix(j)}"
    return {"text": text, "json": {"jacobian": j.tolist(), "frame": frame}}


def cmd_singularity(
    robot: Robot, q: np.ndarray, task: str | None = None, tol: float | None = None
) -> dict:
    r = robot.singularity(q, task=task, tol=tol)
    return {"text": str(r), "json": {"singularity": r.to_dict()}}


def cmd_report(robot: Robot, q: np.ndarray) -> dict:
    parts = [cmd_fk(robot, q), cmd_jacobian(robot, q), cmd_singularity(robot, q)]
    text = "\n\n".join(
        [str(robot), parts[0]["text"], parts[1]["text"].split("\n", 1)[1], parts[2]["text"]]
    )
    data: dict = {}
    for p in parts:
        data.update(p["json"])
    return {"text": text, "json": data}


def cmd_models(args: argparse.Namespace) -> int:
    rows = []
    for name in models.available():
        r = models.load(name)
        joints = r.joint_types if isinstance(r, Robot) else "mechanism"
        rows.append({"name": name, "n": r.n, "joints": joints, "description": r.description or ""})
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        width = max(len(r["name"]) for r in rows)
        for r in rows:
            print(f"{r['name']:<{width}}  {r['n']:>2}  {r['joints']:<9} {r['description']}")
    return 0


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="robokin",
        description="Kinematics of robot manipulators: forward kinematics, Jacobians, singularities.",
        epilog="MODEL is a built-in model name (see 'robokin models') or a .dh/.toml file. "
        "--q takes one value per joint; expressions such as pi/4 or 90° are allowed.",
    )
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    def common(sp: argparse.ArgumentParser, model_required: bool = True) -> None:
        if model_required:
            sp.add_argument("model", metavar="MODEL", help="model name or .dh/.toml file")
        else:
            sp.add_argument(
                "model",
                metavar="MODEL",
                nargs="?",
                default=DEFAULT_MODEL,
                help=f"model name or .dh/.toml file (default: {DEFAULT_MODEL})",
            )
        sp.add_argument("--q", help="joint values (default: the model's home configuration)")
        sp.add_argument(
            "--param",
            "-p",
            action="append",
            default=[],
            metavar="NAME=VALUE",
            help="bind a table parameter, e.g. -p l1=0.5 (repeatable)",
        )
        sp.add_argument("--json", action="store_true", help="print JSON instead of text")

    rep = sub.add_parser("report", help="FK, Jacobian and singularity report (the default command)")
    common(rep, model_required=False)
    fk = sub.add_parser("fk", help="base-to-tool transform (or every frame with --all)")
    common(fk)
    fk.add_argument("--all", action="store_true", help="print H_0^0 … H_0^n")
    jac = sub.add_parser("jacobian", help="the 6 × n Jacobian, rows [v; ω]")
    common(jac)
    jac.add_argument("--frame", choices=("base", "tool"), default="base")
    sing = sub.add_parser("singularity", help="rank, singular values, lost directions")
    common(sing)
    sing.add_argument(
        "--task", help="task directions, e.g. 'vx vy ωz', 'position' (default: automatic)"
    )
    sing.add_argument("--tol", type=float, help="singular values at or below this are zero")
    mod = sub.add_parser("models", help="list the built-in models")
    mod.add_argument("--json", action="store_true")
    return p


_COMMANDS = {
    "fk": lambda robot, q, args: cmd_fk(robot, q, args.all),
    "jacobian": lambda robot, q, args: cmd_jacobian(robot, q, args.frame),
    "singularity": lambda robot, q, args: cmd_singularity(robot, q, args.task, args.tol),
    "report": lambda robot, q, args: cmd_report(robot, q),
}


def main(argv: Sequence[str] | None = None) -> int:
    argv = _gather_q(list(sys.argv[1:] if argv is None else argv))
    parser = _parser()
    if not argv or argv[0] not in (*_COMMANDS, "models", "-h", "--help"):
        argv = ["report", *argv]
    args = parser.parse_args(argv)
    try:
        if args.command == "models":
            return cmd_models(args)
        robot = _load(args.model, _params(args.param))
        q = _q(robot, args.q)
        out = _COMMANDS[args.command](robot, q, args)
    except (Error, ValueError, TypeError) as e:
        print(f"robokin: error: {e}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps({"model": robot.name, "q": q.tolist(), **out["json"]}, indent=2))
    else:
        print(out["text"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
