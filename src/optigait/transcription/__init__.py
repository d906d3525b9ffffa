"""Transcriptions of an optimal control problem into an NLP; they know only numbers."""

from .base import OCP, Trajectory, Transcription
from .euler import BackwardEuler, BackwardEulerWithRates
from .midpoint import Midpoint

SCHEMES = {"euler": BackwardEuler, "euler-velocities": BackwardEulerWithRates, "midpoint": Midpoint}

__all__ = ["OCP", "SCHEMES", "BackwardEuler", "BackwardEulerWithRates", "Midpoint", "Trajectory", "Transcription"]
