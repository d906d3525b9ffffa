"""Transcriptions on a problem with a known optimum: minimum-effort double integrator.

    min (1/T) int_0^T u^2 dt,  x'' = u,  x(0) = 0, v(0) = 0, x(T) = 1, v(T) = 0,  T = 1
    optimum: u = 6 - 12 t, x = 3 t^2 - 2 t^3, cost = 12.
"""

import dataclasses

import casadi as ca
import numpy as np
import pytest

from optigait.solve import solve
from optigait.transcription import SCHEMES, Trajectory
from optigait.transcription.tests.double_integrator import double_integrator as _ocp


def _solve(scheme, n):
    tr = SCHEMES[scheme](_ocp(), n)
    guess = Trajectory(x=np.zeros((n + 1, 2)), u=np.zeros((n, 1)), duration=1.0)
    res = solve(tr, guess, ipopt={"tol": 1e-12}, progress=None)
    assert res.converged, res.status
    t = np.linspace(0.0, 1.0, n + 1)
    x_err = np.max(np.abs(res.trajectory.x[:, 0] - (3 * t**2 - 2 * t**3)))
    return res, x_err


@pytest.mark.parametrize("scheme", ["euler", "midpoint"])
def test_converges_to_the_analytic_optimum(scheme):
    res, x_err = _solve(scheme, 80)
    assert res.objective == pytest.approx(12.0, rel=0.05)
    assert x_err < 0.02
    tau = SCHEMES[scheme](_ocp(), 80).evaluation_times()
    np.testing.assert_allclose(res.trajectory.u[:, 0], 6 - 12 * tau, atol=0.3)


@pytest.mark.parametrize("scheme, order", [("euler", 1), ("midpoint", 2)])
def test_order_of_accuracy(scheme, order):
    errors = [_solve(scheme, n)[1] for n in (10, 20, 40, 80)]
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(rates - order) < 0.25), rates
    assert SCHEMES[scheme].order == order


def test_free_duration_and_cost_split():
    """With T free, the time-averaged effort 12/T^4 falls with T, so the optimum sits at the
    upper duration bound; a constant second term checks the cost split by name."""
    ocp = _ocp()
    x = ca.SX.sym("x", 2)
    u = ca.SX.sym("u", 1)
    p = ca.SX.sym("p", 0)
    # (1/T) int (u^2 + 1) dt with the cost split in two named terms; the second term is 1
    stage = ca.Function("L", [x, u, p], [ca.vertcat(u**2, 1.0)])
    ocp = dataclasses.replace(ocp, stage_cost=stage, cost_names=("effort", "one"), duration_lb=0.5, duration_ub=2.0)
    tr = SCHEMES["midpoint"](ocp, 40)
    guess = Trajectory(x=np.zeros((41, 2)), u=np.zeros((40, 1)), duration=1.0)
    res = solve(tr, guess, ipopt={"tol": 1e-10}, progress=None)
    assert res.converged
    assert res.trajectory.duration == pytest.approx(2.0, rel=1e-6)
    assert res.cost_terms["effort"] == pytest.approx(12.0 / 2.0**4, rel=0.01)
    assert res.cost_terms["one"] == pytest.approx(1.0, rel=1e-12)
    assert res.objective == pytest.approx(sum(res.cost_terms.values()), rel=1e-12)


def _quartic(n=40):
    """min (1/T) int u^4: from u = 100 the objective falls by 1e-6, where an absolute
    tolerance is a loose relative one."""
    x = ca.SX.sym("x", 2)
    u = ca.SX.sym("u", 1)
    p = ca.SX.sym("p", 0)
    ocp = dataclasses.replace(_ocp(), stage_cost=ca.Function("L", [x, u, p], [u**4]))
    return SCHEMES["euler"](ocp, n), Trajectory(x=np.zeros((n + 1, 2)), u=np.full((n, 1), 100.0), duration=1.0)


def test_a_converged_solve_is_restarted_rescaled_until_the_objective_settles():
    tr, guess = _quartic()
    res = solve(tr, guess, ipopt={"tol": 1e-6}, progress=None)
    passes = res.convergence["passes"]
    assert res.converged and res.convergence["objective_converged"] and len(passes) >= 2
    for before, after in zip(passes, passes[1:]):  # each restart scales the objective to 1 where the last pass ended
        assert after["obj_scaling_factor"] == pytest.approx(1.0 / before["objective"], rel=1e-12)
    assert abs(passes[-1]["objective"] - passes[-2]["objective"]) < 1e-3 * passes[-2]["objective"]
    assert res.iterations == sum(p["iterations"] for p in passes)
    first = solve(tr, guess, ipopt={"tol": 1e-6}, progress=None, objective_rtol=None, rescale=False)
    assert len(first.convergence["passes"]) == 1 and first.converged
    assert passes[-1]["objective"] <= first.objective * (1 + 1e-3)  # confirmed, never worse than IPOPT's first verdict


def test_a_pass_whose_objective_falls_far_is_continued_rescaled_to_the_same_optimum():
    tr, guess = _quartic()
    res = solve(tr, guess, ipopt={"tol": 1e-6}, progress=None)
    passes = res.convergence["passes"]
    stops = [p for p in passes if p["status"] == "stopped to re-scale the objective"]
    assert stops and passes[0] is stops[0] and res.converged  # from u = 100 the objective falls 1e6-fold
    for before, after in zip(passes, passes[1:]):
        assert after["obj_scaling_factor"] == pytest.approx(1.0 / before["objective"], rel=1e-12)
        if before in stops:
            assert after["objective"] < before["objective"]
    plain = solve(tr, guess, ipopt={"tol": 1e-6}, progress=None, rescale=False)
    assert all(p["status"] != "stopped to re-scale the objective" for p in plain.convergence["passes"])
    assert res.objective == pytest.approx(plain.objective, rel=1e-3)


def test_an_objective_that_never_settles_is_not_converged():
    tr, guess = _quartic()
    res = solve(tr, guess, ipopt={"tol": 1e-6}, progress=None, objective_rtol=0.0, rescale=False)  # no change is < 0
    assert not res.converged and not res.convergence["objective_converged"]
    assert "objective not converged" in res.status and len(res.convergence["passes"]) == 5
