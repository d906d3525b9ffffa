"""AD Jacobians of the implicit residual against central finite differences."""

import numpy as np
import pytest

from .states import elements_in_ground, random_state


def _central(fun, z, j, h):
    e = np.zeros_like(z)
    e[j] = h
    return (fun(z + e) - fun(z - e)) / (2 * h)


def _fd_jacobian(fun, z, h):
    """Central differences with one Richardson step (error O(h^4)): the residual mixes
    contact forces of 1e3 N with inertias of 1e-2 kg m^2, so plain central differences small
    enough for the stiff contact columns drown the inertia columns in round-off."""
    cols = []
    for j in range(z.size):
        d1 = _central(fun, z, j, h[j])
        d2 = _central(fun, z, j, h[j] / 2)
        cols.append((4 * d2 - d1) / 3)
    return np.column_stack(cols)


@pytest.mark.parametrize("seed", range(4))
def test_residual_jacobian_matches_finite_differences(model, seed):
    rng = np.random.default_rng(seed)
    x = random_state(model, rng)
    assert elements_in_ground(model, x) > 0, "the check must include active contact elements"
    xdot = rng.uniform(-1.0, 1.0, model.nx)
    u = rng.uniform(0.0, 1.0, model.nu)
    z = np.concatenate([x, xdot, u])
    nx = model.nx

    def residual(zz):
        return np.asarray(model.implicit(zz[:nx], zz[nx : 2 * nx], zz[2 * nx :])).ravel()

    jac_fun = model.implicit.jacobian()
    blocks = jac_fun(x, xdot, u, np.zeros(nx))
    ad = np.hstack([np.asarray(b) for b in blocks])
    fd = _fd_jacobian(residual, z, 1e-4 * np.maximum(1.0, np.abs(z)))
    # relative error per column, the way derivative checkers report it
    scale = np.maximum(np.linalg.norm(ad, axis=0), 1e-8)
    rel = np.linalg.norm(ad - fd, axis=0) / scale
    worst = int(np.argmax(rel))
    assert rel[worst] < 1e-5, f"column {worst}: relative error {rel[worst]:.2e}"
