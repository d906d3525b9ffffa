"""Winter's normative walking data (package copy of the reference data set), as used for the
tracking problem and as the backdrop of every gait figure.

One gait cycle from right heel strike, 50 samples at 0, 2, ..., 98 % of the cycle. Angles
[rad] in gait2d convention, ground reaction forces in body weights. Mean and SD per sample.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import numpy as np

# scalars stored in the same source file (see the CSV header)
WINTER_CYCLE_DURATION_S = 1.1396
WINTER_SPEED_M_S = 1.325

# our names -> CSV column stems
SIGNALS = {
    "hip": "hip_flexion",
    "knee": "knee_angle",
    "ankle": "ankle_angle",
    "grf_x": "GRF_x",
    "grf_y": "GRF_y",
}
ANGLE_SIGNALS = ("hip", "knee", "ankle")
GRF_SIGNALS = ("grf_x", "grf_y")


@dataclass(frozen=True)
class WinterData:
    percent: np.ndarray  # (50,) percent of the gait cycle
    mean: dict[str, np.ndarray]  # "hip_r", ..., "grf_y_l" -> (50,)
    sd: dict[str, np.ndarray]
    cycle_duration: float = WINTER_CYCLE_DURATION_S
    speed: float = WINTER_SPEED_M_S

    def at(self, name: str, percent, sd: bool = False) -> np.ndarray:
        """Periodic linear interpolation at percent of the gait cycle (any real numbers)."""
        table = self.sd if sd else self.mean
        xp = np.concatenate([self.percent, [100.0]])
        fp = np.concatenate([table[name], table[name][:1]])
        return np.interp(np.mod(np.asarray(percent, dtype=float), 100.0), xp, fp)


@lru_cache(maxsize=1)
def winter_data() -> WinterData:
    text = resources.files("optigait.problem").joinpath("data", "winter1991_normal_walking.csv").read_text()
    rows = list(csv.DictReader(io.StringIO("\n".join(l for l in text.splitlines() if not l.startswith("#")))))
    percent = np.array([float(r["percent_gait_cycle"]) for r in rows])
    mean, sd = {}, {}
    for ours, stem in SIGNALS.items():
        for side in ("r", "l"):
            mean[f"{ours}_{side}"] = np.array([float(r[f"{stem}_{side}_mean"]) for r in rows])
            sd[f"{ours}_{side}"] = np.array([float(r[f"{stem}_{side}_sd"]) for r in rows])
    return WinterData(percent=percent, mean=mean, sd=sd)
