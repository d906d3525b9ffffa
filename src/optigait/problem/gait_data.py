"""A tracked gait data set: one gait cycle from right heel strike, mean and SD per signal at
percent-of-cycle samples, with its cycle duration and speed. Winter's data (winter.py) is one;
``read_gait_data`` makes one from a user's files.

Signals, in our units and signs: ``hip_r, knee_r, ankle_r, hip_l, knee_l, ankle_l`` [rad]
(required), ``grf_x_r, grf_y_r, grf_x_l, grf_y_l`` [body weights] and ``trunk_angle`` [rad,
+ backward lean, the model's own coordinate] (optional).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError

ANGLE_SIGNALS = ("hip", "knee", "ankle")
GRF_SIGNALS = ("grf_x", "grf_y")
SIDES = ("r", "l")
REQUIRED = tuple(f"{s}_{side}" for side in SIDES for s in ANGLE_SIGNALS)
TRUNK = "trunk_angle"
GRFS = tuple(f"{s}_{side}" for side in SIDES for s in GRF_SIGNALS)
OPTIONAL = GRFS + (TRUNK,)
ANGLES = REQUIRED + (TRUNK,)  # the signals in rad (the others in body weights)
# the order of the tracked signals (and of costs.simulated_signals)
TRACKED = tuple(f"{s}_{side}" for side in SIDES for s in ANGLE_SIGNALS + GRF_SIGNALS) + (TRUNK,)


# A cycle read with more samples than this is resampled to this many, evenly (0.1 % of the
# cycle apart): finer than the meshes solved (the paper's 50 intervals are 100 nodes a cycle, 200
# intervals 400; a gait curve is smooth between samples 0.1 % apart), where a 1e6-row recording
# made a 434 MB solution.json, copied into every prediction started from it
CYCLE_SAMPLES_KEPT = 1000
# A prediction keeps the data behind its guess for its figures only, at the figures' resolution
# (plots.gait draws the band at 1 % steps; Winter's own data are at 2 %)
BAND_SAMPLES = 100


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
    columns: dict[str, str] = field(default_factory=dict)  # signal -> the file's column(s) it came from, as mapped
    samples_read: int | None = None  # the samples of the cycle as read, where these are resampled (None: as read)

    def record(self) -> dict:
        """The data as solution.json keeps them (plain lists), so that a result folder shows and
        scores what it tracked without the files."""
        return {
            "source": self.source, "cycle_duration_s": self.cycle_duration, "speed_m_s": self.speed, "columns": dict(self.columns),
            "percent": self.percent.tolist(), "mean": {k: v.tolist() for k, v in self.mean.items()},
            "sd": {k: v.tolist() for k, v in self.sd.items()}, "units": {k: "rad" if k in ANGLES else "BW" for k in self.mean},
            **({"samples_read": self.samples_read} if self.samples_read is not None else {}),
        }

    @classmethod
    def from_record(cls, record: dict) -> "GaitData":
        return cls(
            np.asarray(record["percent"], dtype=float), {k: np.asarray(v, dtype=float) for k, v in record["mean"].items()},
            {k: np.asarray(v, dtype=float) for k, v in record["sd"].items()}, float(record["cycle_duration_s"]),
            float(record["speed_m_s"]), record.get("source", ""), dict(record.get("columns", {})), record.get("samples_read"),
        )

    def resampled(self, samples: int) -> "GaitData":
        """The same cycle at ``samples`` evenly spaced percents (periodic linear interpolation),
        recording how many samples were read (``samples_read``)."""
        percent = 100.0 * np.arange(samples) / samples
        return GaitData(
            percent, {k: self.at(k, percent) for k in self.mean}, {k: self.at(k, percent, sd=True) for k in self.sd},
            self.cycle_duration, self.speed, self.source, dict(self.columns), self.samples_read or self.percent.size,
        )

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


# Data the model cannot be: more than RANGE_SHARE of the samples of an angle more than
# RANGE_MARGIN beyond the model's passive range. The margin is the largest deviation a normal
# recording shows at a limit (a knee measured 2-5 deg hyperextended at heel strike, marker and
# soft-tissue error of a few degrees); a sign flip puts most of the cycle tens of degrees out.
RANGE_MARGIN = np.radians(10.0)
RANGE_SHARE = 0.1


def out_of_range(data: GaitData, joint_range) -> str | None:
    """The first angle signal the model cannot follow, in words, else None. ``joint_range``:
    signal (hip_r, ...) -> (phi_min, phi_max) [rad] of the model in use."""
    for signal in REQUIRED:
        lo, hi = joint_range(signal)
        values = data.mean[signal]
        above, below = values > hi + RANGE_MARGIN, values < lo - RANGE_MARGIN
        for beyond, limit, word, worst in ((above, hi, "extension" if signal.startswith("knee") else "upper", values.max()),
                                           (below, lo, "flexion" if signal.startswith("knee") else "lower", values.min())):
            if np.count_nonzero(beyond) > RANGE_SHARE * values.size:
                column = data.columns.get(signal, signal)
                hint = "a sign flip in the [map]?" if np.count_nonzero(beyond) > 0.5 * values.size else "data of another joint convention?"
                return (f"{column}: {np.count_nonzero(beyond)} of {values.size} samples beyond the model's {np.degrees(limit):.0f}° "
                        f"{word} limit of {signal} by more than {np.degrees(RANGE_MARGIN):.0f}°, up to {np.degrees(worst):.0f}°: {hint}")
    return None
