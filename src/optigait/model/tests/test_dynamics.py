"""Whole-model physics: standing, energy conservation, explicit vs implicit, symmetry."""

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from optigait.model import Model, ModelOptions, load_parameters
from optigait.model.statics import standing_posture

from .states import elements_in_ground, random_state


def test_static_standing_forces_sum_to_body_weight(model):
    st = standing_posture(model)
    assert st.converged, st.status
    assert st.residual_norm < 1e-6
    x = st.x
    assert np.all(x[model.slices()["qdot"]] == 0.0)
    grf = model.ground_reaction(x=x)
    total = float(grf["grf"][1] + grf["grf"][3])
    weight = 75.0 * 9.81
    assert abs(total - weight) / weight < 0.005
    # both feet on the ground, each carrying a real share of the weight
    assert float(grf["grf"][1]) > 0.25 * weight and float(grf["grf"][3]) > 0.25 * weight
    assert elements_in_ground(model, x) >= 10
    # upright: hip above the feet, trunk within a few degrees of vertical
    assert 0.85 < x[1] < 1.0 and abs(x[2]) < 0.1


def test_free_fall_conserves_energy():
    model = Model(options=ModelOptions(muscles=False, contact=False, passive_joints=False))
    nq = model.nq
    fixed = np.concatenate([np.ones(model.n_muscles), np.zeros(model.n_muscles)])
    u = np.zeros(model.nu)

    def rhs(_t, y):
        return np.asarray(model.explicit(np.concatenate([y, fixed]), u)).ravel()[: 2 * nq]

    rng = np.random.default_rng(3)
    q0 = np.concatenate([[0.0, 1.5, 0.3], rng.uniform(-1.0, 1.0, 6)])
    qd0 = np.concatenate([[1.0, 2.0, 3.0], rng.uniform(-5.0, 5.0, 6)])  # tumbling
    sol = solve_ivp(rhs, (0.0, 0.5), np.concatenate([q0, qd0]), method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
    assert sol.success
    t = np.linspace(0.0, 0.5, 101)
    y = sol.sol(t)
    e = np.array([float(model.energy(y[:nq, k], y[nq:, k])) for k in range(t.size)])
    drift = np.max(np.abs(e - e[0])) / abs(e[0])
    assert drift < 1e-6
    # it really moved: joints swung and the body fell
    assert np.max(np.ptp(y[3:nq], axis=1)) > 0.2 and y[1, -1] < y[1, 0]


def test_joint_damping_dissipates_energy():
    """Sharpness of the energy check: with joint damping (and no joint springs), energy falls."""
    params = load_parameters()
    joints = {k: dataclasses.replace(j, k_rom=0.0, k_lin=0.0, damping=0.5) for k, j in params.joints.items()}
    params = dataclasses.replace(params, joints=joints)
    model = Model(params, options=ModelOptions(muscles=False, contact=False, passive_joints=True))
    nq = model.nq
    fixed = np.concatenate([np.ones(model.n_muscles), np.zeros(model.n_muscles)])

    def rhs(_t, y):
        return np.asarray(model.explicit(np.concatenate([y, fixed]), np.zeros(model.nu))).ravel()[: 2 * nq]

    y0 = np.concatenate([[0.0, 1.5, 0.0, 0.2, -0.3, 0.1, -0.2, -0.4, 0.0], [0, 0, 0, 6.0, -6.0, 4.0, -6.0, 6.0, -4.0]])
    sol = solve_ivp(rhs, (0.0, 0.2), y0, method="DOP853", rtol=1e-10, atol=1e-10)
    e = [float(model.energy(sol.y[:nq, k], sol.y[nq:, k])) for k in range(sol.t.size)]
    assert e[-1] < e[0] - 1e-3
    assert np.all(np.diff(e) < 1e-8)


@pytest.mark.parametrize("seed", range(5))
def test_explicit_dynamics_zeroes_the_implicit_residual(model, seed):
    rng = np.random.default_rng(100 + seed)
    x = random_state(model, rng)
    u = rng.uniform(0.0, 1.0, model.nu)
    xdot = np.asarray(model.explicit(x, u)).ravel()
    r = np.asarray(model.implicit(x, xdot, u)).ravel()
    sl = model.slices()
    # force rows in N, contraction rows in Fmax: compare each with its own scale
    assert np.max(np.abs(r[sl["qdot"]])) < 1e-7 * max(1.0, np.max(np.abs(xdot[sl["qdot"]])))
    assert np.max(np.abs(r[sl["lce"]])) < 1e-10
    assert np.max(np.abs(r[sl["q"]])) == 0.0 and np.max(np.abs(r[sl["a"]])) < 1e-12
    # both force-velocity branches were exercised over the seeds
    assert xdot[sl["lce"]].min() < 0 < xdot[sl["lce"]].max()


@pytest.mark.parametrize("seed", range(3))
def test_mirrored_states_give_mirrored_residuals(model, seed):
    rng = np.random.default_rng(200 + seed)
    x = random_state(model, rng)
    xdot = rng.uniform(-1.0, 1.0, model.nx)
    u = rng.uniform(0.0, 1.0, model.nu)
    r = np.asarray(model.implicit(x, xdot, u)).ravel()
    r_mirror = np.asarray(model.implicit(model.mirror_state(x), model.mirror_state(xdot), model.mirror_control(u))).ravel()
    np.testing.assert_allclose(r_mirror, model.mirror_state(r), rtol=1e-12, atol=1e-9)
    grf = np.asarray(model.ground_reaction(x)[0]).ravel()
    grf_m = np.asarray(model.ground_reaction(model.mirror_state(x))[0]).ravel()
    np.testing.assert_allclose(grf_m, grf[[2, 3, 0, 1]], rtol=1e-12, atol=1e-9)
    assert not np.allclose(model.mirror_state(x), x)  # the swap is not the identity
