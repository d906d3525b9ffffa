"""Backward Euler: residual and cost at the end node of each interval (first order)."""

import numpy as np

from .base import Transcription


class BackwardEuler(Transcription):
    name = "euler"
    order = 1
    eliminates_rates = True  # (q_k+1 - q_k) / h = v_k+1 defines the node's rate

    def evaluation_state(self, x_prev, x_next):
        return x_next

    def evaluation_times(self) -> np.ndarray:
        return np.arange(1, self.n + 1) / self.n


class BackwardEulerWithRates(BackwardEuler):
    """The same scheme with the rates kept as unknowns and their rows as constraints (the NLP
    before v0.7.0): a larger KKT system, but one whose inertia needs correcting in fewer
    iterations on fine meshes (README, Performance)."""

    name = "euler-velocities"
    eliminates_rates = False
