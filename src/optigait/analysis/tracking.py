"""How closely a solution follows Winter's data: SD-normalised deviations of the tracked signals."""

from __future__ import annotations

import numpy as np

from ..model import Model
from ..problem.costs import Tracking, simulated_signals
from ..problem.gait_data import TRACKED
from ..results import Solution


def tracking_z_scores(model: Model, sol: Solution) -> dict[str, np.ndarray]:
    """(simulated - Winter mean) / Winter SD at every node, per tracked signal."""
    term = Tracking()
    ref = term.parameters(sol.half_cycles * (sol.time - sol.time[0]) / sol.duration)  # time in half cycles, as the problem
    n = len(term.signals)
    index = [TRACKED.index(s) for s in term.signals]
    sim = np.array([np.asarray(simulated_signals(model, x)).ravel()[index] for x in sol.states])
    z = (sim - ref[:n].T) / ref[n:].T
    return {name: z[:, i] for i, name in enumerate(term.signals)}


def tracking_summary(model: Model, sol: Solution) -> dict[str, float]:
    """RMS z over all signals, the worst signal's RMS z, and the share of samples inside 1 SD."""
    z = tracking_z_scores(model, sol)
    per_signal = {k: float(np.sqrt(np.mean(v**2))) for k, v in z.items()}
    every = np.concatenate(list(z.values()))
    worst = max(per_signal, key=per_signal.get)
    return {
        "rms_z": float(np.sqrt(np.mean(every**2))),
        "worst_signal": worst,
        "worst_signal_rms_z": per_signal[worst],
        "share_within_1sd": float(np.mean(np.abs(every) < 1.0)),
    }
