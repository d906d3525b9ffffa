"""Resampling a half cycle onto another mesh (guesses from earlier solutions)."""

import numpy as np
import pytest

from optigait.problem.guess import resample
from optigait.transcription import Trajectory


def _linear(nodes, duration=0.6):
    """States linear in normalised time (exactly representable on any mesh); controls
    sampled at the interval midpoints, where they act."""
    tau = np.linspace(0.0, 1.0, nodes + 1)
    mid = (np.arange(nodes) + 0.5) / nodes
    x = np.column_stack([2.0 * tau, 1.0 - tau, np.full_like(tau, 0.3)])
    u = np.column_stack([0.2 + 0.6 * mid, 1.0 - mid])
    return Trajectory(x=x, u=u, duration=duration)


@pytest.mark.parametrize("old, new", [(50, 20), (50, 25), (20, 80), (13, 7)])
def test_linear_signals_are_reproduced(old, new):
    r = resample(_linear(old), new)
    ref = _linear(new)
    assert r.x.shape == (new + 1, 3) and r.u.shape == (new, 2) and r.duration == 0.6
    np.testing.assert_allclose(r.x, ref.x, atol=1e-12)
    # inside the old midpoints interpolation is exact; outside, the end values are held
    mid_old = (np.arange(old) + 0.5) / old
    mid_new = (np.arange(new) + 0.5) / new
    inside = (mid_new >= mid_old[0]) & (mid_new <= mid_old[-1])
    np.testing.assert_allclose(r.u[inside], ref.u[inside], atol=1e-12)
    np.testing.assert_allclose(r.u[~inside], _linear(old).u[[0 if m < 0.5 else -1 for m in mid_new[~inside]]], atol=0)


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

