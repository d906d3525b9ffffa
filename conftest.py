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


# The suite runs on every core (`pytest -n auto --dist loadgroup`, see Makefile). The
# session-wide solves are the expensive part: each is made once per worker that needs it,
# so every test that uses one goes to the same worker.
SHARED_SOLVES = ("small", "seeds", "solved", "solves", "swept")


def pytest_collection_modifyitems(config, items):
    for item in items:
        for name in SHARED_SOLVES:
            if name in getattr(item, "fixturenames", ()):
                item.add_marker(pytest.mark.xdist_group(name))
                break
