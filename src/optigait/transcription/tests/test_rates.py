"""Rates left out of backward Euler's decision variables (OCP.rates): the same NLP in fewer
unknowns, so the same optimum; the midpoint scheme keeps them."""

import dataclasses

import numpy as np
import pytest

from optigait.solve import solve
from optigait.transcription import SCHEMES, Trajectory
from optigait.transcription.tests.double_integrator import double_integrator

N = 30


def _pair(scheme="euler"):
    full = double_integrator()
    return SCHEMES[scheme](full, N), SCHEMES[scheme](dataclasses.replace(full, rates=((0, 1),)), N)


def test_euler_leaves_the_rates_and_their_rows_out_and_midpoint_keeps_them():
    full, reduced = _pair()
    # one position before the first node instead of the velocity at nodes 0..N; N rows fewer
    assert full.n_variables - reduced.n_variables == N
    assert full.lbg.size - reduced.lbg.size == N
    kept_full, kept_reduced = _pair("midpoint")
    assert kept_full.n_variables == kept_reduced.n_variables and kept_full.lbg.size == kept_reduced.lbg.size


def test_unpacked_rates_are_the_backward_differences_of_the_positions():
    _, tr = _pair()
    rng = np.random.default_rng(3)
    w = rng.normal(size=tr.n_variables)
    traj = tr.unpack(w)
    h = traj.duration / N
    np.testing.assert_allclose(traj.x[1:, 1], np.diff(traj.x[:, 0]) / h, rtol=1e-12)
    np.testing.assert_allclose(tr.pack(traj), w, rtol=1e-12, atol=1e-12)
    # the rows left out hold by construction: backward Euler's own velocity defect is zero
    full, _ = _pair()
    defects = np.asarray(full.defects_function(full.pack(traj))).reshape(N, 2)
    assert np.max(np.abs(defects[:, 0])) < 1e-12 and np.max(np.abs(defects[:, 1])) > 1e-3


def test_the_same_optimum_with_and_without_the_rates():
    results = []
    for tr in _pair():
        guess = Trajectory(x=np.zeros((N + 1, 2)), u=np.zeros((N, 1)), duration=1.0)
        res = solve(tr, guess, ipopt={"tol": 1e-12}, progress=None)
        assert res.converged, res.status
        results.append(res)
    full, reduced = results
    assert reduced.objective == pytest.approx(full.objective, rel=1e-8)
    np.testing.assert_allclose(reduced.trajectory.x, full.trajectory.x, atol=1e-7)
    np.testing.assert_allclose(reduced.trajectory.u, full.trajectory.u, atol=1e-6)


def test_rates_that_are_also_positions_are_refused():
    ocp = dataclasses.replace(double_integrator(), rates=((0, 1), (1, 0)))
    with pytest.raises(ValueError, match="rates"):
        SCHEMES["euler"](ocp, N)
