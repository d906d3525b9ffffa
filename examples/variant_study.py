"""A small variant study on Dask: the knee extension limit of the three sources (0 deg, the
packaged model; -5 deg, the gait2d manual's text; +5 deg, its spreadsheet), J2 from the
tracking solution, compared in one report.

    python examples/variant_study.py [--intervals 50] [--workers 2] [--knee-limits -5,5] [--out out/examples/variant-study]
"""

import argparse

import optigait


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--intervals", type=int, default=50)
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--out", default="out/examples/variant-study")
    ap.add_argument("--knee-limits", default="-5,5", help="knee extension limits [deg] of the variants (default -5,5)")
    args = ap.parse_args()
    limits = [float(v) for v in args.knee_limits.split(",")]

    config = {
        "intervals": args.intervals,
        "costs": ["J2"],
        "guesses": ["tracking"],
        "variants": [{"name": f"knee-limit-{'minus' if v < 0 else 'plus'}{abs(v):g}", "set": {"joints.knee.phi_max": f"{v:g} deg"}} for v in limits],
    }
    result = optigait.study(config, out=args.out, workers=args.workers)
    print(f"finished in {result.wall_time_s:.0f} s; {result.summary}; report {result.report}")
    if not result.complete:
        print(f"no converged and plausible solution for: {', '.join(result.unsolved)}")


if __name__ == "__main__":  # needed: Dask starts its workers as new Python processes that import this file
    main()
