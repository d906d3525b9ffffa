"""States, coordinates and ground reactions by name, and the one symmetry map."""

import casadi as ca
import numpy as np

from optigait.model.gait2d import GRF_NAMES
from optigait.model.ground import centre_of_pressure_path
from optigait.model.statics import standing_measures
from optigait.model.tests.states import random_state
from optigait.results.solution import GRF_COLUMNS


def test_state_index_is_the_position_in_the_state_and_in_q(model):
    for i, name in enumerate(model.state_names):
        assert model.state_index(name) == i
    x = random_state(model, np.random.default_rng(1))
    q = x[model.slices()["q"]]
    for name in model.coordinate_names:
        assert q[model.state_index(name)] == x[model.state_index(name)]
    assert model.state_index("trunk_x") == 0 and model.state_index("knee_r_dot") == model.nq + 4


def test_grf_rows_by_name_are_each_foots_element_sums(model):
    assert tuple(model.grf_names) == GRF_NAMES == GRF_COLUMNS
    x = random_state(model, np.random.default_rng(2), height=0.9)
    out = model.ground_reaction(x=x)
    grf = np.asarray(out["grf"]).ravel()
    for side in ("r", "l"):
        for axis in ("x", "y"):
            elements = np.asarray(out[f"f{axis}_{side}"]).ravel()
            assert grf[model.grf_index(f"grf_{axis}_{side}")] == np.sum(elements)
    assert grf[model.grf_index("grf_y_r")] + grf[model.grf_index("grf_y_l")] > 0  # the feet are in the ground


def test_half_cycle_later_of_states_coordinates_and_symbols_agree(model):
    x = random_state(model, np.random.default_rng(3))
    later = model.half_cycle_later(x, 0.7)
    nq = model.nq
    np.testing.assert_array_equal(model.half_cycle_later(x[:nq], 0.7), later[:nq])
    assert later[model.state_index("trunk_x")] == x[model.state_index("trunk_x")] + 0.7
    assert later[model.state_index("knee_l")] == x[model.state_index("knee_r")]
    assert later[model.state_index("a_soleus_r")] == x[model.state_index("a_soleus_l")]
    np.testing.assert_allclose(model.half_cycle_later(later, -0.7), x, rtol=0, atol=1e-15)
    xs, d = ca.SX.sym("x", model.nx), ca.SX.sym("d")
    symbolic = ca.Function("later", [xs, d], [model.half_cycle_later(xs, d)])
    np.testing.assert_array_equal(np.asarray(symbolic(x, 0.7)).ravel(), later)
    rows = np.vstack([x, 2 * x])
    np.testing.assert_array_equal(model.half_cycle_later(rows, 0.7)[1], model.half_cycle_later(2 * x, 0.7))


def test_units_name_every_column(model):
    units = model.units
    assert set(units) == set(model.state_names) | set(model.control_names) | set(GRF_NAMES)
    assert units["trunk_x"] == "m" and units["knee_r_dot"] == "rad/s" and units["grf_y_l"] == "N"
    assert units["lce_vasti_r"] == "Lceopt" and units["a_vasti_r"] == units["u_vasti_r"] == "1"


def test_standing_measures_and_centre_of_pressure_by_name(model):
    x = random_state(model, np.random.default_rng(4), height=0.9)
    sm = standing_measures(model, x)
    grf = np.asarray(model.ground_reaction(x=x)["grf"]).ravel()
    assert sm.vertical_grf_n == grf[1] + grf[3] and sm.vertical_grf_bw == sm.vertical_grf_n / model.params.body_weight
    assert sm.hip_height_m == x[1] and sm.knee_deg == np.degrees(x[4]) and sm.ankle_deg == np.degrees(x[5])
    path = centre_of_pressure_path(model, np.vstack([x, x]), "r")
    assert path.shape == (2,) and path[0] == path[1]
