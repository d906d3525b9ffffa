"""Stick figures of the model from its own forward kinematics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..model import Model

LEG_COLOURS = {"r": "tab:red", "l": "tab:blue"}


def draw_pose(ax: Axes, model: Model, q, alpha: float = 1.0, offset: float = 0.0) -> None:
    kin = model.kinematics(q=np.asarray(q, dtype=float))
    pt = {k: np.asarray(v).ravel() if v.shape[1] == 1 else np.asarray(v) for k, v in kin.items()}
    shift = np.array([offset, 0.0])
    trunk = np.vstack([pt["hip"], pt["shoulder"]]) + shift
    ax.plot(trunk[:, 0], trunk[:, 1], color="k", lw=3, alpha=alpha, solid_capstyle="round")
    for side, colour in LEG_COLOURS.items():
        chain = np.vstack([pt["hip"], pt[f"knee_{side}"], pt[f"ankle_{side}"], pt[f"heel_{side}"], pt[f"toe_{side}"], pt[f"ankle_{side}"]]) + shift
        ax.plot(chain[:, 0], chain[:, 1], color=colour, lw=2, alpha=alpha, marker="o", ms=3)


def standing_figure(model: Model, x, grf=None) -> Figure:
    fig = Figure(figsize=(4.5, 7), layout="constrained")
    ax = fig.subplots()
    q = np.asarray(x, dtype=float)[: model.nq]
    draw_pose(ax, model, q)
    ax.axhline(0.0, color="0.4", lw=1)
    com = np.asarray(model.kinematics(q=q)["com"]).ravel()
    ax.plot(com[0], com[1], "k+", ms=12, mew=2, label="centre of mass")
    if grf is not None:
        ax.set_title(f"standing: vertical GRF {grf:.1f} N = {grf / model.params.body_weight:.4f} BW", fontsize=10)
    ax.set_aspect("equal")
    ax.set_xlim(-0.6, 0.6)
    ax.set_ylim(-0.05, 1.55)
    ax.legend(loc="upper right", fontsize=8)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return fig


def save_standing_figure(model: Model, x, path: str | Path, grf=None) -> Path:
    path = Path(path)
    standing_figure(model, x, grf).savefig(path, dpi=100)
    return path
