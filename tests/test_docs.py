"""The walkthrough docs/assignment.md (and the README's example) runs: each ```python block executes (in one namespace,
in order) and prints exactly the ```text block that follows it.

``python tests/test_docs.py`` rewrites the output blocks from a fresh run, for after a change;
the diff is then reviewed like code."""

from __future__ import annotations

import contextlib
import io
import re
import sys
from pathlib import Path

DOC = Path(__file__).resolve().parents[1] / "docs" / "assignment.md"
BLOCK = re.compile(r"```python\n(.*?)```\n(?:\n?```text\n(.*?)```\n)?", re.S)


def run_blocks(text: str) -> list[tuple[re.Match[str], str]]:
    """Runs every python block; returns each match with the output it printed."""
    namespace: dict = {}
    out = []
    for m in BLOCK.finditer(text):
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            exec(compile(m.group(1), f"{DOC.name} block", "exec"), namespace)
        out.append((m, buf.getvalue()))
    return out


def _clean(s: str) -> str:
    return "\n".join(line.rstrip() for line in s.strip().splitlines())


def test_assignment_walkthrough_output_is_current():
    text = DOC.read_text(encoding="utf-8")
    results = run_blocks(text)
    assert len(results) >= 10
    for m, printed in results:
        if m.group(2) is None:
            assert printed == "", f"block prints but has no output block:\n{m.group(1)}"
        else:
            assert _clean(printed) == _clean(m.group(2)), f"output differs for:\n{m.group(1)}"


def test_readme_example_runs():
    readme = (DOC.parents[1] / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", readme, re.S)
    assert blocks
    printed = []
    for block in blocks:
        with contextlib.redirect_stdout(io.StringIO()) as out:
            exec(compile(block, "README.md block", "exec"), {})
        printed.append(out.getvalue())
    assert "Singularity report" in printed[0]


def update() -> None:
    text = DOC.read_text(encoding="utf-8")
    pieces, last = [], 0
    for m, printed in run_blocks(text):
        pieces.append(text[last : m.start()])
        block = f"```python\n{m.group(1)}```\n"
        if printed:
            block += f"\n```text\n{_clean(printed)}\n```\n"
        pieces.append(block)
        last = m.end()
    pieces.append(text[last:])
    DOC.write_text("".join(pieces), encoding="utf-8")


if __name__ == "__main__":
    update()
    sys.exit(0)
