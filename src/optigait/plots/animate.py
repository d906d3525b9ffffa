"""GIF of the stick figure walking one gait cycle (Pillow writer, bundled with matplotlib)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.figure import Figure

from ..atomic import atomic_file
from ..model import Model
from ..results import Solution
from .stick import draw_pose


def animate(model: Model, sol: Solution, path: str | Path, cycles: int = 2, fps: int = 25) -> Path:
    path = Path(path)
    full = sol.full_cycle(model)
    period = full.duration
    stride = full.advance
    start = full.column("trunk_x")[0]
    frames = int(round(cycles * period * fps))
    fig = Figure(figsize=(8, 4), layout="constrained")
    ax = fig.subplots()
    x_hi = start + cycles * stride + 0.6

    def frame(i):
        ax.clear()
        t = (i / fps) % period
        c = int((i / fps) // period)
        q = np.array([np.interp(t, full.time - full.time[0], full.states[:, j]) for j in range(model.nq)])
        q[model.state_index("trunk_x")] += c * stride
        draw_pose(ax, model, q)
        ax.axhline(0.0, color="0.4", lw=1)
        ax.set_xlim(start - 0.6, x_hi)
        ax.set_ylim(-0.05, 1.55)
        ax.set_aspect("equal")
        ax.set_title(f"t = {i / fps:.2f} s")

    anim = FuncAnimation(fig, frame, frames=frames)
    with atomic_file(path, suffix=".gif") as tmp:
        anim.save(tmp, writer=PillowWriter(fps=fps))
    return path
