"""Benchmark: how long IPOPT's set-up takes for the first and later solves of the same NLP
in one process (the J1..J4 family is one NLP, the exponent a parameter). Prints figures;
asserts nothing.

    .venv/bin/python bench/build.py [--costs J2,J3,J4,J5,J6]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import casadi as ca  # noqa: E402
import numpy as np  # noqa: E402

from optigait import solve as S  # noqa: E402
from optigait.model import Model  # noqa: E402
from optigait.pipeline import Settings, build_gait, cached_tracking, guess_from_solution  # noqa: E402
from optigait.problem.costs import family_cost  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--costs", default="J2,J3,J4,J5,J6")
    args = ap.parse_args()
    model, settings = Model(), Settings()
    tracking, _ = cached_tracking(model, settings, progress=None)
    print(f"{'cost':5s} {'transcribe s':>12s} {'digest s':>9s} {'nlpsol s':>9s} {'reused':>7s}")
    for cost in args.costs.split(","):
        t0 = time.perf_counter()
        tr = build_gait(model, [family_cost(cost)], settings).transcription
        t1 = time.perf_counter()
        digest = S.nlp_digest(tr)
        t2 = time.perf_counter()
        functions = S._built.get(digest)
        opts = {"ipopt": {**S.DEFAULT_IPOPT, "max_iter": 0}, "expand": True, "print_time": False, "error_on_fail": False, "calc_lam_p": False}
        if functions is None:
            solver = ca.nlpsol("gait", "ipopt", tr.nlp, opts)
            S._remember(digest, S.NLPFunctions(solver.oracle(), {k: solver.get_function(n) for k, n in S.DERIVATIVES.items()}))
        else:
            solver = ca.nlpsol("gait", "ipopt", functions.oracle, {**opts, **functions.derivatives})
        t3 = time.perf_counter()
        w0 = np.clip(tr.pack(guess_from_solution(tracking, settings)), tr.lbx, tr.ubx)
        solver(x0=w0, p=tr.parameters, lbx=tr.lbx, ubx=tr.ubx, lbg=tr.lbg, ubg=tr.ubg)  # a first call completes IPOPT's set-up
        print(f"{cost:5s} {t1 - t0:12.2f} {t2 - t1:9.2f} {t3 - t2:9.2f} {str(functions is not None):>7s}")


if __name__ == "__main__":
    main()
