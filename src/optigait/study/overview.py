"""The figure a study report opens with: one cell per variant and cost, its kept solution's
stance knee flexion and impact peak, coloured by agreement with the paper's knee class."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure

AGREES, DIFFERS, NO_ANSWER = 2, 1, 0
COLOURS = ListedColormap(["#d9d9d9", "#f4a582", "#92c5de"])  # no kept solve, differs, agrees


def overview_figure(cells: dict[tuple[str, str], dict | None], variants: list[str], costs: list[str]) -> Figure:
    """``cells``: (variant, cost) -> the kept row (stance knee flexion, impact peak,
    agrees_with_paper) or None where no solve of that cost is converged and plausible."""
    grid = np.zeros((len(variants), len(costs)))
    fig = Figure(figsize=(1.2 + 1.05 * len(costs), 0.9 + 0.55 * len(variants)), layout="constrained")
    ax = fig.subplots()
    for i, v in enumerate(variants):
        for j, c in enumerate(costs):
            row = cells.get((v, c))
            if row is None or row.get("peak_stance_knee_flexion_deg") is None:
                ax.text(j, i, "none", ha="center", va="center", fontsize=8)
                continue
            agrees = row.get("agrees_with_paper")
            grid[i, j] = NO_ANSWER if agrees is None else AGREES if agrees else DIFFERS
            impact = row.get("impact_peak_grf_bw")
            text = f"{row['peak_stance_knee_flexion_deg']:.0f}°\n{impact:.2f} BW" if impact is not None else f"{row['peak_stance_knee_flexion_deg']:.0f}°"
            ax.text(j, i, text, ha="center", va="center", fontsize=8)
    ax.imshow(grid, cmap=COLOURS, vmin=0, vmax=2, aspect="auto")
    ax.set_xticks(range(len(costs)), costs)
    ax.set_yticks(range(len(variants)), variants, fontsize=8)
    ax.set_xticks(np.arange(-0.5, len(costs)), minor=True)
    ax.set_yticks(np.arange(-0.5, len(variants)), minor=True)
    ax.grid(which="minor", color="white", lw=2)
    ax.tick_params(which="minor", length=0)
    ax.xaxis.tick_top()
    ax.set_title("stance knee flexion, impact peak: blue agrees with the paper's knee class, red differs, grey: no plausible solve", fontsize=9)
    return fig
