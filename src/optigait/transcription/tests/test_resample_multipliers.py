"""Multipliers moved to a finer mesh (Transcription.resample_multipliers) are close to the
finer mesh's own at its optimum: the interval rows' scale with the step, the boundary's do not.
The double integrator, 20 and 40 intervals, each scheme, with the velocity left out or kept."""

import dataclasses

import numpy as np
import pytest

from optigait.problem.guess import resample
from optigait.solve import solve
from optigait.transcription import SCHEMES, Trajectory
from optigait.transcription.tests.double_integrator import double_integrator


def _solved(scheme, ocp, n):
    tr = SCHEMES[scheme](ocp, n)
    res = solve(tr, Trajectory(x=np.zeros((n + 1, 2)), u=np.zeros((n, 1)), duration=1.0), ipopt={"tol": 1e-12}, progress=None)
    assert res.converged, res.status
    return tr, res


@pytest.mark.parametrize("scheme", ["euler", "euler-velocities", "midpoint"])
def test_moved_multipliers_are_the_finer_meshs_own(scheme):
    ocp = dataclasses.replace(double_integrator(), rates=((0, 1),))
    coarse, coarse_res = _solved(scheme, ocp, 20)
    fine, fine_res = _solved(scheme, ocp, 40)
    lam_x, lam_g = fine.resample_multipliers(coarse, *coarse_res.multipliers)
    true_x, true_g = fine_res.multipliers
    assert lam_x.shape == true_x.shape and lam_g.shape == true_g.shape
    nd = fine.n * len(fine.residual_rows)
    defects, boundary = slice(0, nd), slice(nd, nd + 4)
    # the defects' multipliers are the adjoint times the step, so of size 1/n
    assert np.max(np.abs(true_g[defects])) > 0.01
    np.testing.assert_allclose(lam_g[defects], true_g[defects], atol=0.15 * np.max(np.abs(true_g[defects])))
    np.testing.assert_allclose(lam_g[boundary], true_g[boundary], rtol=0.15)
    # the start is closer to the fine optimum's multipliers than none at all, by far
    assert np.linalg.norm(lam_g - true_g) < 0.2 * np.linalg.norm(true_g)
    # and a warm solve from them and the resampled point ends at the fine optimum
    start = resample(coarse_res.trajectory, 40)
    warm = {"tol": 1e-12, "warm_start_init_point": "yes", "mu_init": 1e-8}
    with_them = solve(fine, start, ipopt=warm, progress=None, multipliers=(lam_x, lam_g), objective_rtol=None)
    assert with_them.converged and with_them.objective == pytest.approx(fine_res.objective, rel=1e-8)


def test_another_problem_is_refused():
    coarse, res = _solved("euler", double_integrator(), 20)
    fine = SCHEMES["midpoint"](double_integrator(), 40)
    with pytest.raises(ValueError, match="another problem or scheme"):
        fine.resample_multipliers(coarse, *res.multipliers)
