"""The gait optimal control problem: costs, symmetry, speed, bounds, guesses, Winter data."""
