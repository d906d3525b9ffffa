"""Figures. Matplotlib is used through its object API with the Agg backend only: nothing here
changes global matplotlib state at import."""
