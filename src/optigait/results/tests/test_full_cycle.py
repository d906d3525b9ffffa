"""Full-cycle reconstruction by bilateral symmetry, on a synthetic half cycle."""

import numpy as np
import pytest

from optigait.results.tests.synthetic import half_cycle, left_name

N = 20
SIGNALS = {
    "hip_r": lambda ph: 0.4 * np.cos(2 * np.pi * ph),
    "knee_r_dot": lambda ph: np.sin(2 * np.pi * ph) + 0.3 * np.sin(4 * np.pi * ph),
    "a_vasti_r": lambda ph: 0.2 + 0.1 * np.cos(2 * np.pi * ph),
    "lce_rectus_r": lambda ph: 1.0 + 0.05 * np.sin(2 * np.pi * ph),
    "u_gastroc_r": lambda ph: 0.5 + 0.5 * np.sin(2 * np.pi * ph),
    "grf_y_r": lambda ph: 700.0 * np.clip(np.sin(2 * np.pi * ph / 1.2), 0.0, None) * (ph < 0.6),
}


@pytest.fixture(scope="module")
def sol(model):
    return half_cycle(model, SIGNALS, nodes=N, duration=0.5, speed=1.3)


def test_full_cycle_has_two_halves_on_one_time_grid(model, sol):
    full = sol.full_cycle(model)
    assert full.intervals == 2 * N and full.meta["full_cycle"] is True
    np.testing.assert_allclose(np.diff(full.time), sol.duration / N, rtol=1e-12)
    assert full.duration == pytest.approx(2 * sol.duration)


def test_second_half_is_the_mirror_of_the_first(model, sol):
    full = sol.full_cycle(model)
    for right in SIGNALS:
        # the right leg's second half is what the left leg did in the first half, and vice versa
        np.testing.assert_array_equal(full.column(right)[N:], sol.column(left_name(right)))
        np.testing.assert_array_equal(full.column(left_name(right))[N:], sol.column(right))
    advance = sol.column("trunk_x")[-1] - sol.column("trunk_x")[0]
    np.testing.assert_allclose(full.column("trunk_x")[N:], sol.column("trunk_x") + advance)
    np.testing.assert_array_equal(full.column("trunk_y")[N:], sol.column("trunk_y"))


@pytest.mark.parametrize("name", list(SIGNALS))
def test_full_cycle_samples_the_periodic_signal(model, sol, name):
    """Built from a signal known over the whole cycle, the reconstruction must give it back."""
    full = sol.full_cycle(model)
    phase = np.arange(2 * N + 1) / (2 * N)
    np.testing.assert_allclose(full.column(name), SIGNALS[name](np.mod(phase, 1.0)), atol=1e-12)

