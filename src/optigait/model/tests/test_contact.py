"""The contact law that never pulls (contact.tension = "none") against eq. (2) as printed."""

import casadi as ca
import numpy as np
import pytest

from optigait.model import load_parameters
from optigait.model.contact import damping_factor, element_force, ramp
from optigait.model.variants import apply_override, parse_assignment


@pytest.fixture(scope="module")
def laws():
    none = load_parameters().contact
    paper = apply_override(load_parameters(), parse_assignment("contact.tension=paper")).contact
    y, xd, yd = ca.SX.sym("y"), ca.SX.sym("xd"), ca.SX.sym("yd")
    out = {}
    for name, c in (("none", none), ("paper", paper)):
        fx, fy = element_force(y, xd, yd, c)
        v = ca.vertcat(y, xd, yd)
        out[name] = ca.Function(name, [v], [ca.vertcat(fx, fy), ca.jacobian(ca.vertcat(fx, fy), v), ca.hessian(fy, v)[0]])
    return none, out


def _grid():
    # penetration 0..5 cm (element height y = -depth), vertical velocity -10..+10 m/s
    depth = np.linspace(0.0, 0.05, 41)
    ydot = np.concatenate([np.linspace(-10.0, 10.0, 201), [0.9, 0.95, 1.0, 1.05, 1.1]])
    return [(-d, 0.3, v) for d in depth for v in ydot]


def test_the_default_is_the_law_that_never_pulls():
    assert load_parameters().contact.tension == "none"


def test_the_ramp_is_never_negative_on_a_dense_grid(laws):
    c, f = laws
    fy = np.array([float(f["none"](p)[0][1]) for p in _grid()])
    assert np.all(fy >= 0.0)
    # eq. (2) itself does pull on the same grid: the grid reaches the case
    assert min(float(f["paper"](p)[0][1]) for p in _grid()) < -100.0
    z = ca.SX.sym("z")
    r = ca.Function("r", [z], [ramp(z, c.tension_smoothing)])
    assert float(np.min(np.asarray(r(np.linspace(-20.0, 20.0, 40001))))) >= 0.0


def test_it_equals_eq_2_where_the_damping_factor_is_at_least_0_1(laws):
    c, f = laws
    checked = 0
    for p in _grid():
        # deltadot = -ydot deep in the ground (the smooth penetration's slope there is ~1)
        none, paper = (np.asarray(f[k](p)[0]).ravel() for k in ("none", "paper"))
        deltadot = 0.5 * (p[0] / np.hypot(p[0], c.penetration_smoothing) - 1.0) * p[2]
        if 1.0 + c.damping * deltadot >= 0.1 and paper[1] > 0:
            np.testing.assert_allclose(none, paper, rtol=1e-6, atol=0.0)
            checked += 1
    assert checked > 1000


def test_friction_follows_the_vertical_force_so_it_cannot_pull_either(laws):
    _, f = laws
    for p in _grid():
        fx, fy = np.asarray(f["none"](p)[0]).ravel()
        assert abs(fx) <= fy * 1.0 + 1e-12  # |f_x| <= mu f_y, mu = 1


@pytest.mark.parametrize("point", [(-0.02, 0.3, 1.0), (-0.02, -0.1, 0.99), (-0.015, 0.05, -0.5), (-0.03, 0.2, 5.0)])
def test_its_derivatives_agree_with_finite_differences(laws, point):
    _, f = laws
    p = np.array(point)
    value, jac, hess = (np.asarray(a) for a in f["none"](p))
    steps = np.array([1e-7, 1e-7, 1e-6])
    for i, h in enumerate(steps):
        e = np.zeros(3)
        e[i] = h
        fd = (np.asarray(f["none"](p + e)[0]) - np.asarray(f["none"](p - e)[0])).ravel() / (2 * h)
        np.testing.assert_allclose(jac[:, i], fd, rtol=1e-5, atol=1e-6 * max(1.0, abs(value).max()))
        fd2 = (np.asarray(f["none"](p + e)[1])[1] - np.asarray(f["none"](p - e)[1])[1]).ravel() / (2 * h)
        np.testing.assert_allclose(hess[:, i], fd2, rtol=1e-4, atol=1e-4 * max(1.0, abs(hess).max()))


def test_the_damping_factor_is_eq_2s_where_the_ramp_is_off():
    c = apply_override(load_parameters(), parse_assignment("contact.tension=paper")).contact
    d = ca.SX.sym("d")
    f = ca.Function("f", [d], [damping_factor(d, c)])
    assert float(f(-3.0)) == pytest.approx(1.0 - 3.0 * c.damping)
