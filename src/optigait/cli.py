"""Command line: ``optigait <command>``. Errors in user input end with one line naming the
option and what is allowed, and exit status 2; nothing is written before the input is valid."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from . import __version__


class UsageError(Exception):
    """Bad user input; the message is shown as one line."""


def _load_model(params_path: str | None):
    from .model import Model, ParameterError, load_parameters

    try:
        return Model(load_parameters(params_path))
    except ParameterError as exc:
        raise UsageError(f"--params: {exc}") from None


def cmd_model(args: argparse.Namespace) -> int:
    """Print the model summary, solve quiet standing and draw the standing model and its
    isometric joint-moment curves."""
    import numpy as np

    from .model.isometric import isometric_curves
    from .model.statics import standing_posture
    from .plots.isometric import save_isometric_figure
    from .plots.stick import save_standing_figure

    model = _load_model(args.params)
    print(model.summary())
    t0 = time.perf_counter()
    st = standing_posture(model)
    grf = model.ground_reaction(x=st.x)["grf"]
    vertical = float(grf[1] + grf[3])
    print(
        f"standing: {'converged' if st.converged else 'NOT CONVERGED'} ({st.status}) in {time.perf_counter() - t0:.2f} s; "
        f"hip height {st.x[1]:.3f} m, knee {np.degrees(st.x[4]):.1f} deg, ankle {np.degrees(st.x[5]):.1f} deg; "
        f"vertical GRF {vertical:.2f} N = {vertical / model.params.body_weight:.5f} body weights"
    )
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    files = [save_standing_figure(model, st.x, out / "standing.png", grf=vertical)]
    if not args.no_isometric:
        print("isometric joint moments: computing hip, knee, ankle curves ...", flush=True)
        curves = {j: isometric_curves(model, j) for j in ("hip", "knee", "ankle")}
        files.append(save_isometric_figure(curves, out / "isometric_joint_moments.png"))
    for f in files:
        print(f"wrote {f}")
    return 0 if st.converged else 1


def cmd_params(args: argparse.Namespace) -> int:
    """Print the packaged parameter file, to copy and edit."""
    from .model.parameters import default_parameter_text

    sys.stdout.write(default_parameter_text())
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="optigait", description="Predict human gait from an optimality principle.")
    parser.add_argument("--version", action="version", version=f"optigait {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("model", help="model summary, standing posture and isometric moment curves")
    p.add_argument("--params", help="parameter file (TOML); default: the packaged gait2d 2010 model")
    p.add_argument("--out", default="out/model", help="folder for the figures (default: out/model)")
    p.add_argument("--no-isometric", action="store_true", help="skip the isometric moment curves")
    p.set_defaults(func=cmd_model)

    p = sub.add_parser("params", help="print the packaged parameter file")
    p.set_defaults(func=cmd_params)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except UsageError as exc:
        print(f"optigait {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"optigait {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
