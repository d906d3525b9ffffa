"""optigait: predict human gait from an optimality principle (Ackermann & van den Bogert 2010)."""

__version__ = "0.10.0"
