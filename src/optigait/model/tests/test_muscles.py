"""Hill-type muscle model: the curve properties of McLean (2003) / gait2d 2010."""

import casadi as ca
import numpy as np
import pytest

from optigait.model import muscles as mus
from optigait.model.statics import IsometricSolver


def _fun(expr_of):
    v = ca.SX.sym("v")
    expr = expr_of(v)
    return ca.Function("f", [v], [expr, ca.jacobian(expr, v)])


def test_force_length_is_one_at_optimum(model):
    width = model.muscle.width
    assert np.allclose(np.asarray(ca.evalf(mus.force_length(ca.DM.ones(16), width))), 1.0)
    # and below one elsewhere, symmetric about the optimum
    lo = np.asarray(ca.evalf(mus.force_length(ca.DM.ones(16) * 0.8, width))).ravel()
    hi = np.asarray(ca.evalf(mus.force_length(ca.DM.ones(16) * 1.2, width))).ravel()
    assert np.all(lo < 1.0) and np.allclose(lo, hi)


def test_force_velocity_shape(model):
    m = model.muscle
    f = _fun(lambda v: mus.force_velocity(v, m))
    assert float(f(0.0)[0]) == pytest.approx(1.0, abs=1e-15)
    assert float(f(-m.v_max)[0]) == pytest.approx(0.0, abs=1e-12)  # no force at Vmax shortening
    # slope continuous at zero velocity: the two branches' one-sided derivatives agree
    left = float(f(-1e-12)[1])
    right = float(f(1e-12)[1])
    assert left == pytest.approx((1 + 1 / m.hill_a) / m.v_max, rel=1e-9)
    assert right == pytest.approx(left, rel=1e-9)
    # eccentric branch rises monotonically towards g_max
    vals = [float(f(v)[0]) for v in (0.1, 1.0, 10.0, 1e3, 1e6)]
    assert np.all(np.diff(vals) > 0) and vals[-1] < m.g_max
    assert vals[-1] == pytest.approx(m.g_max, rel=1e-5)
    # shortening branch is monotone and below one
    conc = [float(f(v)[0]) for v in (-8.0, -4.0, -1.0, -0.1)]
    assert np.all(np.diff(conc) > 0) and conc[-1] < 1.0


def test_isometric_steady_state_force(model):
    """At isometric steady state (xdot = 0) the implicit residual balances the tendon force
    against a*F_FL + F_PEE; the force follows from the formulas written out here."""
    m = model.muscle
    q = np.zeros(model.nq)
    q[1] = 2.0
    q[[3, 4, 5]] = (0.4, -1.2, 0.3)  # hip flexed, knee bent, ankle dorsiflexed
    a = np.linspace(0.05, 1.0, model.n_muscles)
    solver = IsometricSolver(model)
    x = solver.state(q, a)
    assert not solver.slack.any()
    lce = x[model.slices()["lce"]]
    residual = np.asarray(model.implicit(x, np.zeros(model.nx), a)).ravel()
    assert np.max(np.abs(residual[model.slices()["lce"]])) < 1e-12
    fl = np.exp(-(((lce - 1.0) / m.width) ** 2))
    stretch = lce - m.pee_slack
    fpee = m.pee_linear * m.l_ceopt * stretch + m.k_pee * np.maximum(stretch, 0.0) ** 2
    expected = m.f_max * (a * fl + fpee)
    force = np.asarray(model.muscle_forces(x)).ravel()
    np.testing.assert_allclose(force, expected, rtol=1e-10)
    # the tendon is taut and within its physiological strain range
    lmt = np.asarray(model.muscle_tendon_lengths(q)).ravel()
    strain = (lmt - lce * m.l_ceopt - m.see_slack) / m.see_slack
    assert np.all(strain > 0) and np.all(strain < 1.5 * 0.04)


def test_activation_dynamics(model):
    m = model.muscle
    assert float(mus.activation_rate(1.0, 0.0, m)) == pytest.approx(1 / 0.05)  # 1/t_act
    assert float(mus.activation_rate(0.0, 1.0, m)) == pytest.approx(-1 / 0.06)  # -1/t_deact


@pytest.mark.parametrize("a", [0.0, 0.3, 1.0])
def test_closed_form_contraction_velocity_solves_the_implicit_equation(model, a):
    m = model.muscle
    rng = np.random.default_rng(11)
    lce = rng.uniform(0.5, 1.5, 16)
    lmt = m.see_slack + lce * m.l_ceopt + rng.uniform(-0.01, 0.02, 16)
    v = np.asarray(ca.evalf(mus.contraction_velocity(a, lce, lmt, m))).ravel()
    r = np.asarray(ca.evalf(mus.contraction_residual(a, lce, v, lmt, m))).ravel()
    assert np.max(np.abs(r)) < 1e-10
