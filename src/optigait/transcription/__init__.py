"""Transcriptions of an optimal control problem into an NLP; they know only numbers."""

from .base import OCP, Trajectory, Transcription
from .euler import BackwardEuler
from .midpoint import Midpoint

SCHEMES = {"euler": BackwardEuler, "midpoint": Midpoint}

__all__ = ["OCP", "SCHEMES", "BackwardEuler", "Midpoint", "Trajectory", "Transcription"]
