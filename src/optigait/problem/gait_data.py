"""A tracked gait data set: one gait cycle from right heel strike, mean and SD per signal at
percent-of-cycle samples, with its cycle duration and speed. Winter's data (winter.py) is one;
``read_gait_data`` makes one from a user's files.

Signals, in our units and signs: ``hip_r, knee_r, ankle_r, hip_l, knee_l, ankle_l`` [rad]
(required), ``grf_x_r, grf_y_r, grf_x_l, grf_y_l`` [body weights] (optional).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError

ANGLE_SIGNALS = ("hip", "knee", "ankle")
GRF_SIGNALS = ("grf_x", "grf_y")
SIDES = ("r", "l")
REQUIRED = tuple(f"{s}_{side}" for side in SIDES for s in ANGLE_SIGNALS)
OPTIONAL = tuple(f"{s}_{side}" for side in SIDES for s in GRF_SIGNALS)
# the order of the tracked signals (and of costs.simulated_signals)
TRACKED = tuple(f"{s}_{side}" for side in SIDES for s in ANGLE_SIGNALS + GRF_SIGNALS)


class GaitDataError(InputError):
    """Unusable gait data; the message names the file, column or field."""


@dataclass(frozen=True)
class GaitData:
    percent: np.ndarray  # (n,) ascending in [0, 100): percent of the gait cycle
    mean: dict[str, np.ndarray]  # signal -> (n,)
    sd: dict[str, np.ndarray]
    cycle_duration: float  # s, full gait cycle
    speed: float  # m/s
    source: str = ""

    @property
    def signals(self) -> tuple[str, ...]:
        """The tracked signals this data set has, in TRACKED order."""
        return tuple(s for s in TRACKED if s in self.mean)

    def at(self, name: str, percent, sd: bool = False) -> np.ndarray:
        """Periodic linear interpolation at percent of the gait cycle (any real numbers)."""
        table = self.sd if sd else self.mean
        xp = np.concatenate([self.percent, [100.0]])
        fp = np.concatenate([table[name], table[name][:1]])
        return np.interp(np.mod(np.asarray(percent, dtype=float), 100.0), xp, fp)
