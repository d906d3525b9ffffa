"""Writing a figure to files."""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from ..atomic import atomic_file


def save_figure(fig: Figure, stem: Path, formats: tuple[str, ...], dpi: int = 90) -> dict[str, Path]:
    """``fig`` as ``stem``.<format> for each format, each file written atomically; returns the
    paths by format. The constrained layout of the first file is kept for the others: laying
    out is most of the time of a save, and the files then show the same figure."""
    paths = {}
    for ext in formats:
        paths[ext] = Path(stem).with_suffix(f".{ext}")
        with atomic_file(paths[ext], suffix=f".{ext}") as tmp:
            fig.savefig(tmp, dpi=dpi)
        fig.set_layout_engine("none")
    return paths
