"""CasADi functions evaluated as compiled C instead of in CasADi's SX virtual machine.

IPOPT evaluates one interval's Hessian and Jacobian (transcription/derivatives.py) 50 times per
call, a few calls per iteration. Compiled with the system C compiler at -O1 they evaluate about
five times faster (Hessian 9.3 -> 1.7 ms, Jacobian 5.0 -> 1.0 ms for 50 intervals), a predictive
solve 12-28 % faster, with the same values to the bit: no fused multiply-adds, the same operations
in the same order. Compiling costs 8 s of CPU per interval (the Hessian's 4.6 s and the Jacobian's
3.4 s, side by side where a core is free), once: the library is kept in the cache folder under a
digest of the function's serialised graph (which holds every number of the model, the cost and
the mesh), the compiler and its version, the flags, the platform and CasADi's version, so every
later build of the same model, cost family and mesh, in any process, loads it in milliseconds.
Two processes asking for the same function at once (a study's workers) compile it once: the
second waits on a lock file.

A library is loaded only when it is still what was compiled for its function: its sha256 and
the job it was made for are written beside it (``<name>.json``) once it is in place, and checked
before it is loaded (a library cut short on disk kills the process that loads it with SIGBUS,
changed bytes with SIGSEGV); once loaded, its inputs, outputs and sparsity patterns and its
values at one fixed input must be the function's (a library of another mesh has the same
signature and other constants). A library that fails is compiled again, with a warning saying why.

Compiling only ever makes a solve faster, never different or impossible: without a compiler,
with ``OPTIGAIT_COMPILE=0``, or when anything on the way fails (the cache folder, the compiler,
loading the library), the function stays in the virtual machine, with a warning.
"""

from __future__ import annotations

import fcntl
import functools
import os
import platform
import shlex
import shutil
import signal
import subprocess
import sys
import time
import warnings
from contextlib import ExitStack
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence, TextIO

import casadi as ca
import numpy as np

from .cache import cache_dir, graph_digest, seal_problem, write_seal
from .interrupt import check_interrupt

COMPILE_ENV = "OPTIGAIT_COMPILE"  # 0, no, off or false: never compile; otherwise compile when a compiler is found
OFF = ("0", "no", "off", "false")
COMPILER_ENV = "CC"  # the C compiler, with arguments if need be
DEFAULT_COMPILER = "gcc"
# -O1: -O2 compiles the Hessian 4x longer (18.9 against 4.6 s) and evaluates no faster;
# -ffp-contract=off: no fused multiply-adds, so the compiled code rounds as the virtual machine does
FLAGS = ("-O1", "-ffp-contract=off", "-fPIC", "-shared")
CODEGEN_OPTIONS = {"with_header": False}
FOLDER = "compiled"
TIMEOUT_S = 600.0  # a compiler that has not finished by then is stopped, and the function not compiled
POLL_S = 0.1  # how often a wait for the compilers looks for a stop request (Ctrl-C, SIGTERM)

_failed: set[str] = set()  # digests whose compile failed in this process: not tried again


@dataclass(frozen=True)
class _Job:
    function: ca.Function
    name: str  # the function's name and digest: the library's and its build folder's name
    library: Path

    @property
    def build(self) -> Path:
        return self.library.with_suffix(".build")

    @property
    def seal(self) -> Path:
        return self.library.with_suffix(".json")

    @property
    def made_for(self) -> dict:
        return {"function": self.function.name(), "job": self.name}

    def problem(self) -> str | None:
        """Why the library on disk must not be loaded (None: it may)."""
        if not self.library.exists():
            return "not compiled yet"
        return seal_problem(self.seal, self.made_for, [self.library])

    def discard(self) -> None:
        self.seal.unlink(missing_ok=True)  # first: a library without its seal is never loaded
        self.library.unlink(missing_ok=True)


def compiler() -> list[str] | None:
    """The C compiler's command line, or None when compiling is off or no compiler is found
    (a CC that is set but not found is warned about)."""
    if os.environ.get(COMPILE_ENV, "").strip().lower() in OFF:
        return None
    given = os.environ.get(COMPILER_ENV, "").strip()
    command = shlex.split(given) if given else [DEFAULT_COMPILER]
    path = shutil.which(command[0])
    if path is None and given:
        warnings.warn(f"{COMPILER_ENV}={given!r}: not found; evaluating in CasADi's virtual machine", stacklevel=3)
    return None if path is None else [path, *command[1:]]


@functools.lru_cache(maxsize=None)
def _identity(cc: tuple[str, ...]) -> str:
    """What besides the function decides the library (asked of the compiler once per process)."""
    try:
        version = subprocess.run([*cc, "--version"], capture_output=True, text=True, timeout=30).stdout.splitlines()[:1]
    except (OSError, subprocess.SubprocessError):
        version = []
    return "\n".join([" ".join(cc), *version, " ".join(FLAGS), repr(CODEGEN_OPTIONS), platform.machine(), sys.platform, ca.__version__])


def compiled(functions: Sequence[ca.Function], progress: TextIO | None = None, folder: Path | None = None) -> list[ca.Function]:
    """Each function as a compiled library, those no earlier process compiled compiled now,
    side by side (as many at once as there are cores); a function itself when there is no
    compiler or anything on the way fails."""
    cc = compiler()
    if cc is None:
        return list(functions)
    identity = _identity(tuple(cc))
    folder = Path(folder or cache_dir() / FOLDER)
    jobs = [_Job(f, name := f"{f.name()}_{graph_digest(f, identity)[:20]}", folder / f"{name}.so") for f in functions]
    try:
        folder.mkdir(parents=True, exist_ok=True)
        _ensure([j for j in jobs if j.name not in _failed and j.problem() is not None], cc, folder, progress)
    except (OSError, RuntimeError) as exc:  # slower, not wrong
        warnings.warn(f"cannot compile in {folder} ({exc}); evaluating in CasADi's virtual machine", stacklevel=2)
        return list(functions)
    return [_load(j, cc, progress) for j in jobs]


def _load(job: _Job, cc: list[str], progress: TextIO | None) -> ca.Function:
    """The job's library, checked against the function it replaces; one that does not load
    (copied from another machine) or is not the function (``_differs``) is compiled again once."""
    for attempt in range(2):
        if job.name in _failed or not job.library.exists():
            return job.function
        try:
            loaded = ca.external(job.function.name(), str(job.library))
            why = _differs(loaded, job.function)
        except RuntimeError as exc:
            loaded, why = None, f"does not load ({str(exc).splitlines()[0][:200]})"
        if why is None:
            return loaded
        # unloaded (CasADi closes a library with its last Function): dlopen would otherwise
        # hand the same path's library back instead of the one compiled again
        del loaded
        if attempt == 0:
            warnings.warn(f"{job.library}: {why}; compiling it again", stacklevel=3)
        else:
            warnings.warn(f"{job.library} compiled again: still {why}; evaluating it in CasADi's virtual machine", stacklevel=3)
        job.discard()
        if attempt == 0:
            _ensure([job], cc, job.library.parent, progress)
    _failed.add(job.name)
    return job.function


def _differs(loaded: ca.Function, f: ca.Function) -> str | None:
    """Why a loaded library is not ``f`` compiled (None: it is): other inputs or outputs, other
    sparsity patterns, or other values at one fixed input (the compiled code rounds as the
    virtual machine does, so equal to the bit). The evaluation costs one call of each."""
    if (loaded.name_in(), loaded.name_out()) != (f.name_in(), f.name_out()):
        return f"its inputs and outputs {loaded.name_in()} -> {loaded.name_out()} are not the function's {f.name_in()} -> {f.name_out()}"
    for kind, mine, theirs in (("input", f.sparsity_in, loaded.sparsity_in), ("output", f.sparsity_out, loaded.sparsity_out)):
        names = f.name_in() if kind == "input" else f.name_out()
        for i, name in enumerate(names):
            if mine(i) != theirs(i):
                return f"its {kind} {name} has another sparsity pattern than the function's"
    rng = np.random.default_rng(0)  # away from 0 and 1, where powers and logarithms are special
    x = [ca.DM(f.sparsity_in(i), rng.uniform(0.25, 0.75, f.sparsity_in(i).nnz())) for i in range(f.n_in())]
    for name, a, b in zip(f.name_out(), loaded.call(x), f.call(x)):
        if not np.array_equal(np.asarray(a.nonzeros()), np.asarray(b.nonzeros()), equal_nan=True):
            return f"its output {name} at a fixed input differs from the function's (a library of another function or mesh?)"
    return None


def _ensure(jobs: list[_Job], cc: list[str], folder: Path, progress: TextIO | None) -> None:
    """Compile the jobs whose library is still missing or must not be loaded once their locks
    are held (another process may have compiled it meanwhile)."""
    if not jobs:
        return
    jobs = sorted({j.name: j for j in jobs}.values(), key=lambda j: j.name)  # a lock taken twice would wait on itself
    with ExitStack() as locks:
        for j in jobs:  # in one order in every process: two never wait on each other
            lock = locks.enter_context(open(folder / f"{j.name}.lock", "a"))
            try:
                fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                if progress is not None:
                    progress.write(f"waiting for another process compiling {j.function.name()} ({folder})\n")
                    progress.flush()
                fcntl.flock(lock, fcntl.LOCK_EX)
        todo = [j for j in jobs if _stale(j)]
        cores = os.cpu_count() or 1
        t0 = time.perf_counter()
        if todo and progress is not None:
            what = ", ".join(f"{j.function.name()} ({j.function.n_instructions()} operations)" for j in todo)
            progress.write(f"compiling {what}: once per model, cost family and mesh, kept in {folder}\n")
            progress.flush()
        for start in range(0, len(todo), cores):
            _compile(todo[start : start + cores], cc)
        if todo and progress is not None:
            done = sum(j.library.exists() for j in todo)
            progress.write(f"compiled {done} of {len(todo)} in {time.perf_counter() - t0:.1f} s\n")
            progress.flush()


def _stale(job: _Job) -> bool:
    """Whether the job must be compiled (its lock held): no library, or one that must not be
    loaded, which is then removed, with a warning saying why."""
    why = job.problem()
    if why is not None and job.library.exists():
        warnings.warn(f"compiled code in {job.library.parent}: {why}; compiling it again", stacklevel=5)
        job.discard()
    return why is not None


def _compile(jobs: list[_Job], cc: list[str]) -> None:
    """One compiler per job, side by side; each build in its own folder beside the library
    (a killed process's leftover is cleared first: its lock is held), moved in whole. On any
    way out (Ctrl-C, SIGTERM from the command line) the compilers still running are stopped,
    each with the processes it started (its own process group: gcc runs cc1 and as): orphans
    would hold cores for seconds."""
    running = []
    try:
        for j in jobs:
            shutil.rmtree(j.build, ignore_errors=True)
            j.build.mkdir()
            source = ca.CodeGenerator(f"{j.name}.c", CODEGEN_OPTIONS)
            source.add(j.function)
            source.generate(str(j.build) + os.sep)
            command = [*cc, *FLAGS, str(j.build / f"{j.name}.c"), "-o", str(j.build / j.library.name), "-lm"]
            running.append((j, subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, start_new_session=True)))
        for j, process in running:
            _finish(j, process)
    finally:
        for j, process in running:
            _stop(process)
            shutil.rmtree(j.build, ignore_errors=True)


def _stop(process: subprocess.Popen) -> None:
    """The compiler and every process of its group, killed (a no-op once it has ended)."""
    if process.poll() is None:  # not reaped: its pid, the group's id, is still its own
        try:
            os.killpg(process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        process.wait()


def _finish(job: _Job, process: subprocess.Popen) -> None:
    """Wait for the job's compiler (a stop request is raised meanwhile as a KeyboardInterrupt);
    on success move the library into place, then write its seal."""
    err, deadline = None, time.monotonic() + TIMEOUT_S
    while err is None:
        try:
            _, err = process.communicate(timeout=POLL_S)
        except subprocess.TimeoutExpired:
            check_interrupt()  # Ctrl-C or SIGTERM deferred while CasADi builds: stop now
            if time.monotonic() > deadline:
                _stop(process)
                err = f"stopped after {TIMEOUT_S:g} s"
    if process.returncode == 0:
        os.replace(job.build / job.library.name, job.library)  # whole or not at all
        write_seal(job.seal, job.made_for, [job.library])
        return
    _failed.add(job.name)
    tail = " | ".join(err.strip().splitlines()[-3:])[:300]
    warnings.warn(f"compiling {job.function.name()} failed ({tail}); evaluating it in CasADi's virtual machine", stacklevel=4)
