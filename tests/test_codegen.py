"""The built extension's lane kernels are whole: no SIMD operation is left out of line.

The AVX2 copy of the lane batches runs in ``Avx4`` (``crates/robokin/src/lanes/avx4.rs``), whose
every operation is one ``core::arch`` intrinsic. Inlined into the AVX2 group function it is one
instruction; in a function the optimiser leaves out of line (a closure, a ``fold``) it is compiled
without AVX and becomes a *call* per operation, which made a batch up to 60 % slower without any
answer changing (``bench/README.md``, Round 6). No test of values can see that, so this one reads
the machine code of the extension as built (``objdump -d``) and names every function that calls an
intrinsic. Allowed: the dynamics' workspace constructor (its lane splats, made once per worker on
an AVX2 processor) and the standard library's feature detection.
"""

import platform
import re
import shutil
import subprocess
from pathlib import Path

import pytest
import robokin._core as core

SO = Path(core.__file__)
ALLOWED = re.compile(r"Workspace<R>::new|std_detect::|compiler_builtins::")


def _objdump(*args: str) -> str:
    return subprocess.run(
        ["objdump", *args, str(SO)], capture_output=True, text=True, check=True
    ).stdout


@pytest.mark.skipif(platform.machine() != "x86_64", reason="the AVX2 copy is x86-64's")
@pytest.mark.skipif(shutil.which("objdump") is None, reason="needs objdump (binutils)")
def test_no_function_of_the_extension_calls_a_simd_intrinsic():
    if ".debug_info" in _objdump("-h"):
        pytest.skip("a debug build (maturin develop without --release) inlines nothing")
    calling: set[str] = set()
    function = ""
    for line in _objdump("-d", "-C", "--no-show-raw-insn").splitlines():
        head = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if head:
            function = head.group(1)
        elif "call" in line and "core_arch" in line:
            calling.add(function)
    assert function, "objdump listed no function: is the extension stripped?"
    assert sorted(f for f in calling if not ALLOWED.search(f)) == []
