"""Winter's normative walking data (package copy of the reference data set), as used for the
tracking problem and as the backdrop of every gait figure.

One gait cycle from right heel strike, 50 samples at 0, 2, ..., 98 % of the cycle. Angles
[rad] in gait2d convention, ground reaction forces in body weights. Mean and SD per sample.
"""

from __future__ import annotations

import csv
import io
from functools import lru_cache
from importlib import resources

import numpy as np

from .gait_data import GaitData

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


@lru_cache(maxsize=1)
def winter_data() -> GaitData:
    text = resources.files("optigait.problem").joinpath("data", "winter1991_normal_walking.csv").read_text()
    rows = list(csv.DictReader(io.StringIO("\n".join(l for l in text.splitlines() if not l.startswith("#")))))
    percent = np.array([float(r["percent_gait_cycle"]) for r in rows])
    mean, sd = {}, {}
    for ours, stem in SIGNALS.items():
        for side in ("r", "l"):
            mean[f"{ours}_{side}"] = np.array([float(r[f"{stem}_{side}_mean"]) for r in rows])
            sd[f"{ours}_{side}"] = np.array([float(r[f"{stem}_{side}_sd"]) for r in rows])
    return GaitData(percent, mean, sd, WINTER_CYCLE_DURATION_S, WINTER_SPEED_M_S, source="Winter")
