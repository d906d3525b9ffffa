"""Implicit midpoint: residual and cost at the middle of each interval (second order)."""

import numpy as np

from .base import Transcription


class Midpoint(Transcription):
    name = "midpoint"
    order = 2

    def evaluation_state(self, x_prev, x_next):
        return 0.5 * (x_prev + x_next)

    def evaluation_times(self) -> np.ndarray:
        return (np.arange(1, self.n + 1) - 0.5) / self.n
