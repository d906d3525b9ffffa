"""Isometric joint moments at full activation against the gait2d reference manual.

Reference: the manual's figure of simulated isometric joint moments (gait2d reference manual,
Orchard Kinetics, Feb 2010, p.18; copy in the reference data set as
gait2d_2010_isometric_joint_moments.png). Values read off the figure's active panels:
knee extension peak ~350 N m at 70-80 deg flexion, ankle plantarflexion peak ~370 N m at
25-30 deg dorsiflexion, hip flexion ~110-120 N m (flat over the range), hip extension
~400 N m, knee flexion ~160 N m, ankle dorsiflexion ~90 N m.
"""

import numpy as np
import pytest

from optigait.model.isometric import isometric_curves


@pytest.fixture(scope="module")
def curves(model):
    return {j: isometric_curves(model, j, n_angles=31) for j in ("hip", "knee", "ankle")}


def _peak(curves, joint, positive):
    c = curves[joint]
    arr = c.active_positive if positive else c.active_negative
    i, k = np.unravel_index(np.argmax(np.abs(arr)), arr.shape)
    return abs(arr[i, k]), c.angles_deg[k]


@pytest.mark.parametrize(
    "joint, positive, reference, angle_range",
    [
        ("knee", True, 350.0, (-85.0, -65.0)),  # extension, at 70-80 deg flexion (knee flexion < 0)
        ("ankle", False, 370.0, (20.0, 35.0)),  # plantarflexion, at 25-30 deg dorsiflexion
        ("hip", True, 115.0, None),  # flexion
        ("hip", False, 400.0, (60.0, 90.0)),  # extension
        ("knee", False, 160.0, None),  # flexion
        ("ankle", True, 90.0, (-60.0, -30.0)),  # dorsiflexion
    ],
)
def test_isometric_peaks_match_the_gait2d_manual(curves, joint, positive, reference, angle_range):
    value, angle = _peak(curves, joint, positive)
    assert abs(value - reference) / reference <= 0.15, f"{joint}: {value:.1f} N m vs {reference}"
    if angle_range is not None:
        assert angle_range[0] <= angle <= angle_range[1], f"{joint}: peak at {angle} deg"


def test_moments_have_the_right_sign_everywhere(curves):
    for c in curves.values():
        assert np.all(c.active_positive > 0) and np.all(c.active_negative < 0)


def test_passive_moments_resist_the_range_limits(curves):
    hip, ankle = curves["hip"], curves["ankle"]
    assert np.all(hip.passive[:, 0] > 50.0)  # at -30 deg hip extension limit
    assert np.all(ankle.passive[:, -1] < -50.0)  # at +60 deg dorsiflexion limit
    assert np.all(ankle.passive[:, 0] > 50.0)  # at -60 deg plantarflexion limit
