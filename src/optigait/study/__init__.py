"""The paper's study: every cost from two guesses, on Dask, with summary, figures and report."""
