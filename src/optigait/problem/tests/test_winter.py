"""Gait data: periodic interpolation, and the packaged table of Winter's data."""

import numpy as np
import pytest

from optigait.problem.gait_data import ANGLE_SIGNALS, GRF_SIGNALS, GaitData
from optigait.problem.winter import winter_data


@pytest.fixture
def table():
    """Four samples of one signal at 0, 25, 50, 75 % of the cycle."""
    percent = np.array([0.0, 25.0, 50.0, 75.0])
    mean, sd = {"s": np.array([0.0, 1.0, 3.0, 2.0])}, {"s": np.array([0.1, 0.2, 0.3, 0.4])}
    return GaitData(percent=percent, mean=mean, sd=sd, cycle_duration=1.0, speed=1.0)


def test_interpolation_hits_the_samples_and_lies_between_them(table):
    np.testing.assert_array_equal(table.at("s", [0.0, 25.0, 50.0, 75.0]), [0.0, 1.0, 3.0, 2.0])
    np.testing.assert_allclose(table.at("s", [12.5, 37.5, 60.0]), [0.5, 2.0, 3.0 - 0.4])
    np.testing.assert_allclose(table.at("s", 30.0, sd=True), 0.2 + 0.1 * 5 / 25)


def test_interpolation_is_periodic(table):
    # between the last sample and 100 % the curve returns to the first sample
    assert table.at("s", 87.5) == pytest.approx(1.0)
    assert table.at("s", 100.0) == pytest.approx(0.0)
    p = np.array([-30.0, 3.0, 99.0, 142.0])
    np.testing.assert_allclose(table.at("s", p), table.at("s", p + 100.0))
    np.testing.assert_allclose(table.at("s", p), table.at("s", p - 300.0))


def test_packaged_table():
    w = winter_data()
    np.testing.assert_array_equal(w.percent, np.arange(0.0, 100.0, 2.0))
    for signal in ANGLE_SIGNALS + GRF_SIGNALS:
        for side in ("r", "l"):
            assert w.mean[f"{signal}_{side}"].shape == (50,)
            assert np.all(w.sd[f"{signal}_{side}"] > 0)
    # right heel strike at 0 %: vertical GRF of the right foot high in stance, zero in swing
    assert w.at("grf_y_r", 20.0) > 0.8 and w.at("grf_y_r", 80.0) < 0.05
    # left heel strike half a cycle later
    assert w.at("grf_y_l", 70.0) > 0.8 and w.at("grf_y_l", 30.0) < 0.05
    assert 1.0 < w.cycle_duration < 1.3 and 1.0 < w.speed < 1.6
