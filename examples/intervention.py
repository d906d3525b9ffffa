"""An intervention against its baseline: weak plantarflexors (soleus and gastrocnemius at half
their maximal force, both legs), predicted from the unchanged model's J2 optimum and compared.

    python examples/intervention.py [--intervals 50] [--out out/examples/intervention]
"""

import argparse
from pathlib import Path

import optigait


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--intervals", type=int, default=50)
    ap.add_argument("--out", default="out/examples/intervention")
    args = ap.parse_args()
    out = Path(args.out)

    baseline = optigait.predict("J2", intervals=args.intervals)
    baseline.save(out / "baseline")
    weak = optigait.predict(
        "J2", intervals=args.intervals, baseline=out / "baseline",
        set={"muscles.soleus.f_max": "x0.5", "muscles.gastroc.f_max": "x0.5"},
    )
    weak.save(out / "weak-plantarflexors")  # with comparison.csv, comparison.png/.pdf
    print(f"weak plantarflexors: converged {weak.converged}, plausible {weak.plausible}")
    print("\n".join(weak.comparison_lines()))


if __name__ == "__main__":
    main()
