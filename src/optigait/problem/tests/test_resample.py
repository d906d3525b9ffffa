"""Resampling a half cycle onto another mesh (guesses from earlier solutions)."""

import numpy as np
import pytest

from optigait.problem.guess import resample
from optigait.transcription import Trajectory


def _linear(nodes, duration=0.6):
    """States linear in normalised time (exactly representable on any mesh); controls constant
    over each interval, at the value of a linear signal at its midpoint."""
    tau = np.linspace(0.0, 1.0, nodes + 1)
    mid = (np.arange(nodes) + 0.5) / nodes
    x = np.column_stack([2.0 * tau, 1.0 - tau, np.full_like(tau, 0.3)])
    u = np.column_stack([0.2 + 0.6 * mid, 1.0 - mid])
    return Trajectory(x=x, u=u, duration=duration)


@pytest.mark.parametrize("old, new", [(50, 20), (50, 25), (20, 80), (13, 7)])
def test_linear_states_are_reproduced_and_controls_averaged(old, new):
    r = resample(_linear(old), new)
    assert r.x.shape == (new + 1, 3) and r.u.shape == (new, 2) and r.duration == 0.6
    np.testing.assert_allclose(r.x, _linear(new).x, atol=1e-12)
    # each new interval's control is the old piecewise-constant control's mean over its span
    fine = 1000 * old * new
    t = (np.arange(fine) + 0.5) / fine
    signal = _linear(old).u[np.floor(t * old).astype(int)]
    means = signal.reshape(new, -1, 2).mean(axis=1)
    np.testing.assert_allclose(r.u, means, atol=1e-9)


@pytest.mark.parametrize("old, factor", [(50, 4), (25, 2), (20, 3), (13, 7)])
def test_refining_by_a_factor_and_back_is_exact(old, factor):
    """What pipeline.refine relies on: the coarse solve of a finer-mesh prediction starts from
    the very guess a solve on the coarse mesh would (iteration paths differ on an ulp)."""
    rng = np.random.default_rng(old)
    t = Trajectory(x=rng.normal(size=(old + 1, 4)), u=rng.normal(size=(old, 2)), duration=0.5)
    fine = resample(t, old * factor)
    assert np.array_equal(fine.x[::factor], t.x)
    assert np.array_equal(fine.u, np.repeat(t.u, factor, axis=0))
    back = resample(fine, old)
    assert np.array_equal(back.x, t.x) and np.array_equal(back.u, t.u)


def test_refining_twice_and_back_returns_the_original():
    rng = np.random.default_rng(3)
    t = Trajectory(x=rng.normal(size=(21, 4)), u=rng.normal(size=(20, 2)), duration=0.5)
    back = resample(resample(t, 40), 20)
    np.testing.assert_allclose(back.x, t.x, atol=1e-12)  # every old node is a node of the fine mesh


def test_same_mesh_is_unchanged():
    t = _linear(10)
    assert resample(t, 10) is t


def test_refined_positions_imply_the_accelerations_of_the_signal():
    """Second differences on the finer mesh (the accelerations that backward Euler derives from
    positions) follow the signal's second derivative; linear interpolation would make them
    zero between the old nodes and four times too large at them."""
    old, new, duration = 50, 200, 0.6
    tau = np.linspace(0.0, 1.0, old + 1)
    x = np.column_stack([np.sin(2 * np.pi * tau), 0.5 * (1 - np.cos(2 * np.pi * tau))])
    r = resample(Trajectory(x=x, u=np.zeros((old, 1)), duration=duration), new)
    h = duration / new
    accel = np.diff(r.x[:, 0], 2) / h**2
    exact = -((2 * np.pi / duration) ** 2) * np.sin(2 * np.pi * np.linspace(0, 1, new + 1)[1:-1])
    peak = np.max(np.abs(exact))
    assert np.max(np.abs(accel - exact)) < 0.15 * peak
