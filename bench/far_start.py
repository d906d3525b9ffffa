"""Benchmark: a solve that starts far from feasibility (tracking of Winter's data from its mean
kinematics, cold) under IPOPT's default MUMPS scaling and under ``solve.FAR_START_IPOPT``, on
the meshes given: iterations, objective, seconds, and IPOPT's own split of the time (linear
solver against function evaluations). Prints figures; asserts nothing.

    .venv/bin/python bench/far_start.py [--intervals 15 25] [--compile]
"""

from __future__ import annotations

import argparse
import io
import os
import re
import sys
import time
from contextlib import redirect_stdout
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from record import recorded  # noqa: E402


def _tracking_nlp(intervals: int):
    from optigait import pipeline
    from optigait.model import Model
    from optigait.problem.costs import tracking_cost
    from optigait.problem.guess import data_guess
    from optigait.problem.winter import winter_data
    from optigait.settings import Settings

    model, w = Model(), winter_data()
    s = pipeline.tracking_settings(Settings(intervals=intervals, tolerance=1e-4, max_iterations=400), None, w)
    lo, hi = s.duration_bounds
    guess = data_guess(model, intervals, s.speed, min(max(w.cycle_duration / 2.0, lo), hi), w, cycle="half")
    return pipeline.build_gait(model, tracking_cost(w, s.tracking_effort_weight), s), guess


def _linear_seconds(ipopt_output: str) -> float:
    found = re.search(r"PDSystemSolverTotal\.*:\s*([0-9.]+)", ipopt_output)
    return float(found.group(1)) if found else float("nan")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--intervals", type=int, nargs="+", default=[15, 25])
    ap.add_argument("--compile", action="store_true", help="compiled derivatives (default: CasADi's virtual machine, as the suite)")
    args = ap.parse_args()
    os.environ.setdefault("OPTIGAIT_COMPILE", "1" if args.compile else "0")
    from optigait.solve import FAR_START_IPOPT

    with recorded("far-start"):
        print("intervals | options | status | iterations | objective | solve [s] | linear solver [s, IPOPT's timing]")
        for n in args.intervals:
            nlp, guess = _tracking_nlp(n)
            for name, options in (("default", {}), ("FAR_START_IPOPT", FAR_START_IPOPT)):
                stats = {"print_timing_statistics": "yes", "print_level": 5, "sb": "yes"}
                captured = io.StringIO()
                t0 = time.perf_counter()
                # IPOPT writes to the C stdout: read its timing lines from a file descriptor copy
                with _c_stdout(captured), redirect_stdout(captured):
                    sol = nlp.solve(guess, kind="track", progress=None, ipopt={**options, **stats})
                seconds = time.perf_counter() - t0
                m = sol.meta
                print(f"{n} | {name} {options or ''} | {m['status']} | {m['iterations']} | {m['objective']:.12g} | {seconds:.1f} | "
                      f"{_linear_seconds(captured.getvalue()):.1f}")


class _c_stdout:
    """File descriptor 1 into a temporary file for the block; its text appended to ``sink``."""

    def __init__(self, sink: io.StringIO):
        self.sink = sink

    def __enter__(self):
        import tempfile

        sys.stdout.flush()
        self.file = tempfile.TemporaryFile(mode="w+")
        self.saved = os.dup(1)
        os.dup2(self.file.fileno(), 1)

    def __exit__(self, *exc):
        sys.stdout.flush()
        os.dup2(self.saved, 1)
        os.close(self.saved)
        self.file.seek(0)
        self.sink.write(self.file.read())
        self.file.close()


if __name__ == "__main__":
    main()
