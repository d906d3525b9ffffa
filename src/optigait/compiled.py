"""CasADi functions evaluated as compiled C instead of in CasADi's SX virtual machine.

IPOPT evaluates one interval's Hessian and Jacobian (transcription/derivatives.py) 50 times per
call, a few calls per iteration. Compiled with the system C compiler at -O1 they evaluate about
five times faster (Hessian 9.3 -> 1.7 ms, Jacobian 5.0 -> 1.0 ms for 50 intervals), a predictive
solve 12-18 % faster, with the same values to the bit: no fused multiply-adds, the same operations
in the same order. Compiling costs 8 s of CPU per interval (the Hessian's 4.6 s and the Jacobian's
3.4 s, side by side where a core is free), once: the library is kept in the cache folder under a
digest of the function's serialised graph (which holds every number of the model, the cost and
the mesh), the compiler flags and CasADi's version, so every later build of the same model, cost
family and mesh, in any process, loads it in milliseconds. Two processes asking for the
same function at once (a study's workers) compile it once: the second waits on a lock file.

Without a C compiler, or with ``OPTIGAIT_COMPILE=0``, the functions stay in the virtual machine;
the results are the same.
"""

from __future__ import annotations

import fcntl
import hashlib
import os
import shutil
import subprocess
import tempfile
import time
import warnings
from contextlib import ExitStack
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence, TextIO

import casadi as ca

from .cache import cache_dir

COMPILE_ENV = "OPTIGAIT_COMPILE"  # "0": never compile; anything else or unset: compile when a C compiler is found
COMPILER_ENV = "CC"  # the C compiler; default gcc
# -O1: -O2 compiles the Hessian 4x longer (18.9 against 4.6 s) and evaluates no faster;
# -ffp-contract=off: no fused multiply-adds, so the compiled code rounds as the virtual machine does
FLAGS = ("-O1", "-ffp-contract=off", "-fPIC", "-shared")
FOLDER = "compiled"


def compiler() -> str | None:
    """The C compiler's path, or None when compiling is off or no compiler is found."""
    if os.environ.get(COMPILE_ENV, "").strip() == "0":
        return None
    return shutil.which(os.environ.get(COMPILER_ENV) or "gcc")


def key(f: ca.Function) -> str:
    graph = f.serialize()
    text = "\n".join([ca.__version__, " ".join(FLAGS), graph if isinstance(graph, str) else graph.decode("latin-1")])
    return hashlib.sha256(text.encode("latin-1", "replace")).hexdigest()[:20]


@dataclass(frozen=True)
class _Job:
    function: ca.Function
    name: str  # the function's name and digest: the library's and its source's file name
    library: Path


def compiled(functions: Sequence[ca.Function], progress: TextIO | None = None, folder: Path | None = None) -> list[ca.Function]:
    """Each function as a compiled library, those no earlier process compiled compiled now,
    side by side (one compiler per function: the Hessian's 4.6 s and the Jacobian's 3.4 s overlap
    where a core is free); a function itself when there is no compiler or its compile fails."""
    cc = compiler()
    if cc is None:
        return list(functions)
    folder = Path(folder or cache_dir() / FOLDER)
    folder.mkdir(parents=True, exist_ok=True)
    jobs = [_Job(f, name := f"{f.name()}_{key(f)}", folder / f"{name}.so") for f in functions]
    failed: set[str] = set()
    if missing := sorted({j.name: j for j in jobs if not j.library.exists()}.values(), key=lambda j: j.name):
        with ExitStack() as locks:
            for j in missing:  # in one order in every process: two never wait on each other
                fcntl.flock(locks.enter_context(open(folder / f"{j.name}.lock", "w")), fcntl.LOCK_EX)
            failed = _compile([j for j in missing if not j.library.exists()], cc, progress)
    return [j.function if j.name in failed else ca.external(j.function.name(), str(j.library)) for j in jobs]


def _compile(jobs: list[_Job], cc: str, progress: TextIO | None) -> set[str]:
    """Compile the jobs side by side; the names of those that failed (warned about)."""
    if not jobs:
        return set()
    t0 = time.perf_counter()
    if progress is not None:
        what = ", ".join(f"{j.function.name()} ({j.function.n_instructions()} operations)" for j in jobs)
        progress.write(f"compiling {what}: once per model, cost family and mesh, kept in {jobs[0].library.parent}\n")
        progress.flush()
    failed = set()
    with tempfile.TemporaryDirectory(dir=jobs[0].library.parent) as tmp:
        running = []
        for j in jobs:
            source = ca.CodeGenerator(f"{j.name}.c", {"with_header": False})
            source.add(j.function)
            source.generate(tmp + os.sep)
            built = Path(tmp) / j.library.name
            command = [cc, *FLAGS, str(Path(tmp) / f"{j.name}.c"), "-o", str(built), "-lm"]
            running.append((j, built, subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)))
        for j, built, process in running:
            _, err = process.communicate()
            if process.returncode == 0:
                os.replace(built, j.library)  # whole or not at all: a killed compile leaves no library
            else:  # slower, not wrong: go on in the virtual machine
                failed.add(j.name)
                warnings.warn(f"{cc} failed on the generated {j.name}.c ({err.strip()[:300]}); evaluating {j.function.name()} in CasADi's virtual machine instead", stacklevel=3)
    if progress is not None:
        progress.write(f"compiled in {time.perf_counter() - t0:.1f} s\n")
        progress.flush()
    return failed
