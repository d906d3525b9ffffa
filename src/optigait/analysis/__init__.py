"""Analyses of solutions: gait metrics, constraint checks, forward-simulation verification."""
