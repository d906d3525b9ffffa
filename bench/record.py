"""Every benchmark's figures, printed and kept: ``with recorded("solve"):`` copies what the
script prints into bench/results/<date>-<name>-<commit>.txt, headed by the machine, the commit,
the BLAS thread count and the command, so that docs/performance.md can cite a dated file."""

from __future__ import annotations

import contextlib
import os
import platform
import subprocess
import sys
from datetime import datetime, timezone
from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "results"


def _commit() -> str:
    def git(*args: str) -> str:
        return subprocess.run(["git", *args], capture_output=True, text=True, cwd=RESULTS.parent).stdout.strip()

    head = git("rev-parse", "--short", "HEAD") or "unknown"
    return head + ("-dirty" if git("status", "--porcelain", "--untracked-files=no") else "")


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


class _Tee:
    def __init__(self, *streams):
        self.streams = streams

    def write(self, text: str) -> int:
        for s in self.streams:
            s.write(text)
        return len(text)

    def flush(self) -> None:
        for s in self.streams:
            s.flush()


@contextlib.contextmanager
def recorded(name: str):
    import casadi
    import numpy

    import optigait  # sets the BLAS thread count, as every front end

    now = datetime.now(timezone.utc)
    commit = _commit()
    RESULTS.mkdir(exist_ok=True)
    path = RESULTS / f"{now:%Y-%m-%d}-{name}-{commit}.txt"
    header = [
        f"# {name}: {' '.join(['python', *sys.argv])}",
        f"# date {now:%Y-%m-%d %H:%M} UTC; commit {commit}; optigait {optigait.__version__}, casadi {casadi.__version__}, numpy {numpy.__version__}",
        f"# machine: {_cpu()}, {os.cpu_count()} cores, {platform.system()} {platform.machine()}; "
        f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS')}, OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS')}",
    ]
    with open(path, "w") as fh:
        fh.write("\n".join(header) + "\n")
        out = sys.stdout
        sys.stdout = _Tee(out, fh)
        try:
            yield path
        finally:
            sys.stdout = out
    print(f"recorded in {path.relative_to(RESULTS.parent.parent)}")
