"""Benchmark: what-if predictions as a user runs them, one `optigait` command each, timed.
The unchanged model's J2 first (the baseline), then every example of studies/interventions/
and a strongly weakened Vasti from it (`predict --baseline`; one-sided ones over the full
cycle), then a three-speed sweep on two local workers. Prints times and what each predicts;
asserts nothing.

    .venv/bin/python bench/interventions.py [--out out/bench-interventions] [--cost J2] [--skip-sweep]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CHANGES = [
    ("weak-plantarflexors", ["--variant", "studies/interventions/weak-plantarflexors.toml"]),
    ("backpack", ["--variant", "studies/interventions/backpack.toml"]),
    ("vasti-x0.2", ["--set", "muscles.vasti.f_max=x0.2"]),
    ("afo-right", ["--variant", "studies/interventions/afo-right.toml"]),
    ("knee-brace-right", ["--variant", "studies/interventions/knee-brace-right.toml"]),
    ("below-knee-prosthesis", ["--variant", "studies/interventions/below-knee-prosthesis.toml"]),
]


def _run(args: list[str]) -> tuple[int, float]:
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "optigait", *args], cwd=ROOT, capture_output=True, text=True,
                       env=dict(os.environ, OMP_NUM_THREADS="1"))
    if r.returncode not in (0, 1):
        print(r.stderr.strip().splitlines()[-1] if r.stderr.strip() else f"exit {r.returncode}")
    return r.returncode, time.perf_counter() - t0


def _line(name: str, folder: Path, wall: float) -> str:
    try:
        m = json.loads((folder / "solution.json").read_text())
    except (OSError, json.JSONDecodeError):
        return f"{name:22s} no result ({wall:.0f} s)"
    g = m.get("metrics") or {}
    sides = g.get("per_side") or {}
    knee = g.get("peak_stance_knee_flexion_deg")
    step = [(sides.get(s) or {}).get("step_length_m") for s in ("r", "l")]
    asym = (g.get("asymmetry_index_pct") or {}).get("step_length_m")
    f = lambda v, fmt: "-" if v is None else format(v, fmt)  # noqa: E731
    return (f"{name:22s} {m.get('cycle', 'half'):5s} {str(m['converged']):5s} {m['iterations']:5d} {m['solve_time_s']:7.1f} {wall:7.1f} "
            f"{f(knee, '6.1f')} {f(step[0], '6.3f')} {f(step[1], '6.3f')} {f(asym, '6.1f')} {f(g.get('cost_of_transport_j_per_kg_m'), '6.2f')}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="out/bench-interventions")
    ap.add_argument("--cost", default="J2")
    ap.add_argument("--skip-sweep", action="store_true")
    args = ap.parse_args()
    out = (ROOT / args.out).resolve()
    shutil.rmtree(out, ignore_errors=True)  # a benchmark measures a run from scratch (the tracking cache stays)
    print(f"{'prediction':22s} {'cycle':5s} {'conv':5s} {'iter':>5s} {'solve s':>7s} {'wall s':>7s} {'knee°':>6s} "
          f"{'step R':>6s} {'step L':>6s} {'asym%':>6s} {'CoT':>6s}")
    base = out / "baseline"
    _, wall = _run(["predict", "--cost", args.cost, "--out", str(base), "--quiet"])
    print(_line("baseline", base, wall), flush=True)
    for name, change in CHANGES:
        folder = out / name
        _, wall = _run(["predict", "--cost", args.cost, *change, "--baseline", str(base), "--out", str(folder), "--quiet"])
        print(_line(name, folder, wall), flush=True)
    if not args.skip_sweep:
        code, wall = _run(["sweep", "--speeds", "0.9:1.3:0.2", "--cost", args.cost, "--workers", "2", "--out", str(out / "sweep")])
        print(f"\nsweep 0.9:1.3:0.2 m/s ({args.cost}, 2 workers, tracking included): exit {code}, {wall:.0f} s wall")
        csv = out / "sweep" / "speeds.csv"
        if csv.is_file():
            print(csv.read_text())
    print("step R/L: step length of each leg [m]; asym%: its asymmetry index; CoT: net metabolic cost of transport [J/(kg m)]")


if __name__ == "__main__":
    from record import recorded

    with recorded("interventions"):
        main()
