"""A small variant study on Dask: the knee extension limit of the three sources (0 deg, the
packaged model; -5 deg, the gait2d manual's text; +5 deg, its spreadsheet), J2 from the
tracking solution, compared in one report.

    python examples/variant_study.py [--intervals 50] [--workers 2] [--out out/examples/variant-study]
"""

import argparse

import optigait


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--intervals", type=int, default=50)
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--out", default="out/examples/variant-study")
    args = ap.parse_args()

    config = {
        "intervals": args.intervals,
        "costs": ["J2"],
        "guesses": ["tracking"],
        "variants": [
            {"name": "knee-limit-minus5", "set": {"joints.knee.phi_max": "-5 deg"}},
            {"name": "knee-limit-plus5", "set": {"joints.knee.phi_max": "5 deg"}},
        ],
    }
    result = optigait.study(config, out=args.out, workers=args.workers)
    print(f"finished in {result.wall_time_s:.0f} s; {result.summary}; report {result.report}")
    if not result.complete:
        print(f"no converged and plausible solution for: {', '.join(result.unsolved)}")


if __name__ == "__main__":  # needed: Dask starts its workers as new Python processes that import this file
    main()
