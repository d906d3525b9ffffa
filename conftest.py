"""Test-session set-up. MUMPS's BLAS runs single-threaded, as the command line runs it:
with two threads the floating-point sums inside the factorisation change, IPOPT takes another
path, and on this non-convex problem can end in another local optimum. This must happen
before CasADi loads its IPOPT plugin, hence here."""

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MPLBACKEND", "Agg")

import pytest


@pytest.fixture(scope="session")
def model():
    """The packaged gait2d model, built once for every test that needs it."""
    from optigait.model import Model  # after the environment above is set

    return Model()
