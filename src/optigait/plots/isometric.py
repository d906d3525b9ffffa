"""The isometric joint-moment figure in the layout of the gait2d manual (3 x 3 panels)."""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from ..model.isometric import MomentCurves


def isometric_figure(curves: dict[str, MomentCurves]) -> Figure:
    fig = Figure(figsize=(13, 11), layout="constrained")
    axes = fig.subplots(3, 3)
    for row, joint in enumerate(("hip", "knee", "ankle")):
        c = curves[joint]
        panels = (
            ("total moment", c.total_positive, c.total_negative),
            ("passive moment", c.passive, None),
            ("active = total - passive", c.active_positive, c.active_negative),
        )
        for col, (title, pos, neg) in enumerate(panels):
            ax = axes[row, col]
            for i, other in enumerate(c.other_angles_deg):
                line = ax.plot(c.angles_deg, pos[i], label=f"{c.other_joint.capitalize()} {other:g}")[0]
                if neg is not None:
                    ax.plot(c.angles_deg, neg[i], color=line.get_color())
            ax.axhline(0.0, color="k", lw=0.6, ls="--")
            ax.axvline(0.0, color="k", lw=0.6, ls="--")
            ax.set_title(f"{joint.capitalize()}: {title}")
            ax.set_xlabel("angle (deg)")
            ax.set_ylabel("moment (N m)")
            ax.grid(alpha=0.3)
        axes[row, 2].legend(fontsize=8, loc="best")
    fig.suptitle("optigait gait2d: isometric joint moments, right leg, full activation")
    return fig


def save_isometric_figure(curves: dict[str, MomentCurves], path: str | Path) -> Path:
    path = Path(path)
    isometric_figure(curves).savefig(path, dpi=90)
    return path
