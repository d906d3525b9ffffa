"""The interval-by-interval derivatives against CasADi's own of the whole NLP, on a small OCP
whose every part (free duration, stage parameters, a rate in the cost, a path constraint, a
nonlinear boundary) enters the derivatives."""

import casadi as ca
import numpy as np
import pytest

from optigait.transcription import SCHEMES, OCP


def _ocp(rates: tuple = ()) -> OCP:
    x, xd, u = ca.SX.sym("x", 2), ca.SX.sym("xd", 2), ca.SX.sym("u", 1)
    p, x0, x1, t = ca.SX.sym("p", 1), ca.SX.sym("x0", 2), ca.SX.sym("x1", 2), ca.SX.sym("T")
    return OCP(
        nx=2, nu=1,
        dynamics=ca.Function("f", [x, xd, u], [ca.vertcat(xd[0] - x[1], xd[1] - u * ca.cos(x[0]) + x[1] ** 3)]),
        stage_cost=ca.Function("L", [x, xd, u, p], [ca.vertcat(u**2 * (1 + x[0] ** 2), (x[0] - p) ** 2 + xd[1] ** 2 * x[1])]),
        cost_names=("effort", "tracking"),
        boundary=ca.Function("b", [x0, x1, t], [ca.vertcat(x1[0] - x0[0] - t**2, x0[1] * x1[1] - 0.1)]),
        boundary_lb=np.zeros(2), boundary_ub=np.zeros(2),
        x_lb=-10 * np.ones(2), x_ub=10 * np.ones(2), u_lb=-100 * np.ones(1), u_ub=100 * np.ones(1),
        duration_lb=0.5, duration_ub=2.0, x_scale=np.array([2.0, 0.5]), residual_scale=np.array([3.0, 0.25]),
        stage_parameters=lambda tau: np.sin(3 * tau)[None, :],
        path=ca.Function("h", [x], [ca.vertcat(x[0] * x[1], ca.exp(x[1]))]), path_lb=-np.ones(2), path_ub=np.ones(2),
        rates=rates,
    )


@pytest.mark.parametrize("rates", [(), ((0, 1),)], ids=["all states", "rate left out"])
@pytest.mark.parametrize("scheme", sorted(SCHEMES))
def test_interval_derivatives_equal_casadis_of_the_whole_nlp(scheme, rates):
    assert_derivatives_equal_casadis(SCHEMES[scheme](_ocp(rates), 7))


def assert_derivatives_equal_casadis(tr) -> None:
    ours = tr.derivatives()
    solver = ca.nlpsol("s", "ipopt", tr.nlp, {"print_time": False, "ipopt": {"print_level": 0, "sb": "yes", "max_iter": 0}})
    rng = np.random.default_rng(1)
    w, lam_g = rng.normal(0.0, 1.0, tr.n_variables), rng.normal(0.0, 1.0, tr.lbg.size)
    for key, name, args in (
        ("grad_f", "nlp_grad_f", (w, tr.parameters)),
        ("jac_g", "nlp_jac_g", (w, tr.parameters)),
        ("hess_lag", "nlp_hess_l", (w, tr.parameters, 0.7, lam_g)),
    ):
        mine, theirs = ours[key](*args), solver.get_function(name)(*args)
        mine, theirs = (mine if isinstance(mine, tuple) else (mine,)), (theirs if isinstance(theirs, tuple) else (theirs,))
        assert ours[key].n_out() == solver.get_function(name).n_out()
        for a, b in zip(mine, theirs):
            a, b = np.asarray(ca.densify(a)), np.asarray(ca.densify(b))
            assert a.shape == b.shape and np.max(np.abs(a)) > 0
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * np.max(np.abs(b)))
        if key == "hess_lag":
            assert mine[0].sparsity().is_triu()
