"""CasADi functions evaluated as compiled C instead of in CasADi's SX virtual machine.

IPOPT evaluates one interval's Hessian and Jacobian (transcription/derivatives.py) 50 times per
call, a few calls per iteration. Compiled with the system C compiler at -O1 they evaluate about
five times faster (Hessian 9.3 -> 1.7 ms, Jacobian 5.0 -> 1.0 ms for 50 intervals), a predictive
solve 12-18 % faster, with the same values to the bit: no fused multiply-adds, the same operations
in the same order. Compiling costs about 8 s per function pair, once: the library is kept in the
cache folder under a digest of the function's serialised graph (which holds every number of the
model and the cost), the compiler flags and CasADi's version, so every later build of the same
model and cost family, in any process, loads it in milliseconds. Two processes asking for the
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
from pathlib import Path
from typing import TextIO

import casadi as ca

from .cache import cache_dir

COMPILE_ENV = "OPTIGAIT_COMPILE"  # "0": never compile; anything else or unset: compile when a C compiler is found
COMPILER_ENV = "CC"  # the C compiler; default gcc
# -O1: -O2 compiles the Hessian 4x longer (18.9 against 4.6 s) and evaluates no faster;
# -ffp-contract=off: no fused multiply-adds, so the compiled code rounds as the virtual machine does
FLAGS = ("-O1", "-ffp-contract=off", "-fPIC", "-shared")
FOLDER = "compiled"


class CompileError(RuntimeError):
    """The C compiler failed on generated code."""


def compiler() -> str | None:
    """The C compiler's path, or None when compiling is off or no compiler is found."""
    if os.environ.get(COMPILE_ENV, "").strip() == "0":
        return None
    return shutil.which(os.environ.get(COMPILER_ENV) or "gcc")


def key(f: ca.Function) -> str:
    graph = f.serialize()
    text = "\n".join([ca.__version__, " ".join(FLAGS), graph if isinstance(graph, str) else graph.decode("latin-1")])
    return hashlib.sha256(text.encode("latin-1", "replace")).hexdigest()[:20]


def compiled(f: ca.Function, progress: TextIO | None = None, folder: Path | None = None) -> ca.Function:
    """``f`` as a compiled library, compiled now if no earlier process did; ``f`` itself when
    there is no compiler."""
    cc = compiler()
    if cc is None:
        return f
    folder = Path(folder or cache_dir() / FOLDER)
    folder.mkdir(parents=True, exist_ok=True)
    name = f"{f.name()}_{key(f)}"
    library = folder / f"{name}.so"
    if not library.exists():
        with open(folder / f"{name}.lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
            if not library.exists():
                try:
                    _compile(f, name, library, cc, progress)
                except CompileError as exc:  # slower, not wrong: go on in the virtual machine
                    warnings.warn(f"{exc}; evaluating {f.name()} in CasADi's virtual machine instead", stacklevel=2)
                    return f
    return ca.external(f.name(), str(library))


def _compile(f: ca.Function, name: str, library: Path, cc: str, progress: TextIO | None) -> None:
    t0 = time.perf_counter()
    if progress is not None:
        progress.write(f"compiling {f.name()} ({f.n_instructions()} operations; once per model and cost family, kept in {library.parent})\n")
        progress.flush()
    with tempfile.TemporaryDirectory(dir=library.parent) as tmp:
        source = ca.CodeGenerator(f"{name}.c", {"with_header": False})
        source.add(f)
        source.generate(tmp + os.sep)
        built = Path(tmp) / library.name
        run = subprocess.run([cc, *FLAGS, str(Path(tmp) / f"{name}.c"), "-o", str(built), "-lm"], capture_output=True, text=True)
        if run.returncode != 0:
            raise CompileError(f"{cc} failed on the generated {name}.c: {run.stderr.strip()[:400]}")
        os.replace(built, library)  # whole or not at all: a killed compile leaves no library
    if progress is not None:
        progress.write(f"compiled {f.name()} in {time.perf_counter() - t0:.1f} s\n")
        progress.flush()
