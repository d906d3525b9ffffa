"""Solutions as self-describing files: trajectory.csv (named columns) + solution.json."""

from .solution import Solution, SolutionError, load_solution

__all__ = ["Solution", "SolutionError", "load_solution"]
