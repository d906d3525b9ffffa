"""Benchmark: the full paper study (tracking + J2 + 7 costs x 2 guesses at 50 nodes) on a local
Dask cluster. Prints the wall time, the per-solve figures and the report's verdicts.

    .venv/bin/python bench/study.py [--out out/bench-study] [--workers N] [--cold]
"""

from __future__ import annotations

import argparse
import csv
import os
import shutil
import statistics
import time


from optigait.cache import use_empty_cache  # noqa: E402
from optigait.study.config import StudyConfig  # noqa: E402
from optigait.study.report import build_report, comparison  # noqa: E402
from optigait.study.runner import run_study  # noqa: E402
from optigait.solve import OBJECTIVE_RTOL  # noqa: E402
from optigait.study.summary import KNEE_FLEXION_THRESHOLD_DEG, kept, read_rows  # noqa: E402

REFERENCE = os.path.join(os.path.dirname(__file__), "reference", "paper_study.csv")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="out/bench-study")
    ap.add_argument("--workers", type=int)
    ap.add_argument("--cold", action="store_true", help="start from an empty cache folder: no compiled libraries (a new machine or model)")
    args = ap.parse_args()
    if args.cold:  # the workers inherit it
        use_empty_cache()
    shutil.rmtree(args.out, ignore_errors=True)  # a benchmark measures a run from scratch
    config = StudyConfig()
    t0 = time.perf_counter()
    run_study(config, args.out, workers=args.workers)
    wall = time.perf_counter() - t0
    build_report(args.out, config, wall_time_s=wall)
    rows = read_rows(args.out, config)
    times = [r["solve_time_s"] for r in rows if r["solve_time_s"] is not None]
    print(f"\nstudy wall time {wall:.1f} s for {len(rows)} solves on {args.workers or os.cpu_count()} workers; "
          f"median solve {statistics.median(times):.1f} s, sum of solve times {sum(times):.1f} s")
    print(f"{'task':22s} {'conv':5s} {'objective':>12s} {'iter':>5s} {'solve s':>8s} {'kept':5s} {'knee deg':>8s} {'vasti':>6s} {'impact BW':>9s} {'stance':>6s}")
    for r in rows:
        f = lambda v, s: "-" if v is None else format(v, s)  # noqa: E731
        print(f"{r['task']:22s} {str(r['converged']):5s} {f(r['objective'], '12.5g')} {f(r['iterations'], '5d')} "
              f"{f(r['solve_time_s'], '8.1f')} {str(r['kept']):5s} {f(r['peak_stance_knee_flexion_deg'], '8.1f')} "
              f"{f(r['peak_vasti_activation'], '6.3f')} {f(r['impact_peak_grf_bw'], '9.2f')} {f(r['stance_fraction'], '6.2f')}")
    print("\nCompared with the paper:")
    for line in comparison(rows):
        print(f"  - {line}")
    _same_optima(rows)


def _same_optima(rows: list[dict]) -> None:
    """Each cost's kept solution against the one the earlier solver path kept
    (bench/reference/paper_study.csv): the same optimum means the objective within the
    convergence rule's tolerance, or lower, and the same knee-flexion class."""
    with open(REFERENCE) as f:
        reference = {r["cost"]: r for r in csv.DictReader(line for line in f if not line.startswith("#"))}
    print(f"\nKept solutions against {REFERENCE} (commit 33ce604):")
    print(f"{'cost':5s} {'objective ref':>14s} {'objective now':>14s} {'change':>9s} {'knee ref':>8s} {'knee now':>8s} verdict")
    same = 0
    for r in kept(rows).values():
        ref = reference.get(r["cost"])
        if ref is None or r["objective"] is None:
            continue
        f_ref, f_now = float(ref["objective"]), r["objective"]
        change = (f_now - f_ref) / abs(f_ref)
        k_ref, k_now = float(ref["peak_stance_knee_flexion_deg"]), r["peak_stance_knee_flexion_deg"]
        same_class = (k_ref >= KNEE_FLEXION_THRESHOLD_DEG) == (k_now >= KNEE_FLEXION_THRESHOLD_DEG)
        verdict = "same" if abs(change) < OBJECTIVE_RTOL and same_class else "lower objective" if change < 0 and same_class else "DIFFERENT"
        same += verdict != "DIFFERENT"
        print(f"{r['cost']:5s} {f_ref:14.6e} {f_now:14.6e} {change:+9.1e} {k_ref:8.1f} {k_now:8.1f} {verdict}")
    print(f"{same} of {len(reference)} costs: the same optimum or a lower one in the same knee class")


if __name__ == "__main__":
    from record import recorded

    with recorded("study"):
        main()
