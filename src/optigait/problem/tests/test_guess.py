"""The data guess's hip height: the feet carry the data's vertical GRF (problem.guess)."""

import numpy as np
import pytest

from optigait.model import Model
from optigait.problem.guess import data_guess, vertical_grf
from optigait.problem.winter import winter_data


@pytest.fixture(scope="module")
def model():
    return Model()


def test_the_guess_feet_carry_the_data_vertical_grf(model):
    # the earlier guess (lowest element 8 mm deep) carried 0.04-0.08 body weights, and IPOPT's
    # first step overshot the cubic contact law by 15 body weights
    n, w = 10, winter_data()
    g = data_guess(model, n, w.speed, w.cycle_duration / 2.0, w)
    static = g.x.copy()
    static[:, model.nq :] = 0.0  # support_height balances the feet at rest
    grf = np.array([np.asarray(model.ground_reaction(x=x)["grf"]).ravel() for x in static]) / model.params.body_weight
    carried = grf[:, model.grf_index("grf_y_r")] + grf[:, model.grf_index("grf_y_l")]
    wanted = vertical_grf(w, 50.0 * np.linspace(0.0, 1.0, n + 1))
    assert wanted.min() > 0.5
    np.testing.assert_allclose(carried, wanted, rtol=1e-3)
