"""Rates left out of backward Euler's decision variables (OCP.rates): the same NLP in fewer
unknowns, so the same optimum; the midpoint scheme keeps them."""

import dataclasses

import casadi as ca
import numpy as np
import pytest

from optigait.solve import solve
from optigait.transcription import SCHEMES, Trajectory
from optigait.transcription import OCP
from optigait.transcription.tests.double_integrator import double_integrator
from optigait.transcription.tests.test_derivatives import assert_derivatives_equal_casadis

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


def _two_bodies(rates) -> OCP:
    """Two coupled second-order systems, states (q1, v2, q2, v1) out of order, scaled, with a
    free duration, rates in the cost and a boundary on the rates."""
    x, xd, u = ca.SX.sym("x", 4), ca.SX.sym("xd", 4), ca.SX.sym("u", 2)
    p, x0, x1, t = ca.SX.sym("p", 0), ca.SX.sym("x0", 4), ca.SX.sym("x1", 4), ca.SX.sym("T")
    dynamics = ca.vertcat(
        2.0 * (xd[0] - x[3]), xd[1] - u[1] + ca.sin(x[0] - x[2]), -(xd[2] - x[1]), xd[3] - u[0] * (1 + x[2] ** 2)
    )
    stage = ca.vertcat(u[0] ** 2 + u[1] ** 2, xd[1] * xd[3] + x[3] ** 2 * x[0])
    boundary = ca.vertcat(x1[0] - x0[0] - 1.0, x1[2] - x0[2] - t, x0[3] * x1[1] - 0.2, x1[3] - x0[1])
    return OCP(
        nx=4, nu=2, dynamics=ca.Function("f", [x, xd, u], [dynamics]), stage_cost=ca.Function("L", [x, xd, u, p], [stage]),
        cost_names=("effort", "rates"), boundary=ca.Function("b", [x0, x1, t], [boundary]), boundary_lb=np.zeros(4), boundary_ub=np.zeros(4),
        x_lb=-10 * np.ones(4), x_ub=10 * np.ones(4), u_lb=-50 * np.ones(2), u_ub=50 * np.ones(2), duration_lb=0.5, duration_ub=2.0,
        x_scale=np.array([2.0, 0.5, 3.0, 0.25]), residual_scale=np.array([3.0, 0.25, 1.5, 4.0]), rates=rates,
    )


@pytest.mark.parametrize("rates", [((0, 3), (2, 1)), ((2, 1), (0, 3))], ids=["in order", "reversed"])
def test_derivatives_with_several_rates_in_any_order_equal_casadis(rates):
    tr = SCHEMES["euler"](_two_bodies(rates), 6)
    assert tr.n_before == 2 and tr.n_variables == 2 + 7 * 2 + 6 * 2 + 1
    assert_derivatives_equal_casadis(tr)


@pytest.mark.parametrize(
    "rates, factor",
    [(((0, 1), (1, 0)), 1.0), (((0, 1), (0, 1)), 1.0), (((1, 0),), 1.0), (((0, 1),), 2.0)],
    ids=["rate also a position", "twice", "not a rate row", "another factor on the rate"],
)
def test_rates_the_residual_does_not_define_are_refused(rates, factor):
    x, xd, u = ca.SX.sym("x", 2), ca.SX.sym("xd", 2), ca.SX.sym("u", 1)
    dynamics = ca.Function("f", [x, xd, u], [ca.vertcat(xd[0] - factor * x[1], xd[1] - u)])
    with pytest.raises(ValueError, match="rates"):
        SCHEMES["euler"](dataclasses.replace(double_integrator(), dynamics=dynamics, rates=rates), N)


def test_rates_need_two_intervals():
    with pytest.raises(ValueError, match="2 or more intervals"):
        SCHEMES["euler"](dataclasses.replace(double_integrator(), rates=((0, 1),)), 1)
