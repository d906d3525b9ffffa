"""solve.start_point: a guess is clipped to the bounds; a warm start is kept IPOPT's warm-start
push inside them, because IPOPT relaxes the bounds before it pushes and would leave a value on
a bound there (an activation at exactly 0 makes the Hessian of a^1 NaN)."""

from types import SimpleNamespace

import numpy as np

from optigait.solve import WARM_START, start_point

INF = np.inf


def _transcription(values):
    lo = np.array([0.0, 0.0, -2.0, -INF, 1.0, 0.0, 0.0])
    hi = np.array([1.0, 1.0, 2.0, INF, 1.0, 1e-10, 1.0])
    return SimpleNamespace(pack=lambda guess: np.array(values, dtype=float), lbx=lo, ubx=hi)


VALUES = [-3e-9, 1.2, -5.0, -7.0, 3.0, 0.0, 0.5]


def test_a_cold_start_is_clipped_to_the_bounds():
    w = start_point(_transcription(VALUES), None, {})
    assert np.array_equal(w, [0.0, 1.0, -2.0, -7.0, 1.0, 0.0, 0.5])


def test_a_warm_start_is_pushed_inside_the_bounds():
    push, frac = WARM_START["warm_start_bound_push"], WARM_START["warm_start_bound_frac"]
    w = start_point(_transcription(VALUES), None, dict(WARM_START))
    assert w[0] == push and w[1] == 1.0 - push  # below and above [0, 1]
    assert w[2] == -2.0 + 2.0 * push  # the push scales with a bound larger than 1
    assert w[3] == -7.0  # no finite bound: as it was
    assert w[4] == 1.0  # a fixed variable stays where its bounds put it
    assert w[5] == frac * 1e-10  # a narrow range: its fraction, not the absolute push
    assert w[6] == 0.5  # inside: as it was
    assert np.all(w[[0, 1, 2, 5]] > _transcription(VALUES).lbx[[0, 1, 2, 5]])


def test_ipopt_defaults_when_only_the_warm_start_is_asked_for():
    w = start_point(_transcription(VALUES), None, {"warm_start_init_point": "yes"})
    assert w[0] == 1e-3 and w[1] == 1.0 - 1e-3


def test_a_warm_start_with_activations_on_their_bound_is_a_number(model):
    """J1's solutions leave activations on their bound 0, and a resampled one is clipped there
    where the spline passed below it; a^1's Hessian at 0 is 0 * 0^-1. Started warm from such a
    point, IPOPT stopped at once with Invalid_Number_Detected before start_point pushed it in."""
    import dataclasses

    from optigait.pipeline import Settings, build_gait
    from optigait.problem.costs import family_cost
    from optigait.problem.guess import data_guess

    settings = Settings(intervals=10)
    nlp = build_gait(model, [family_cost("J1")], settings)
    guess = data_guess(model, 10, settings.speed, 0.55)
    x = guess.x.copy()
    x[:, [i for i, name in enumerate(model.state_names) if name.startswith("a_")]] = 0.0
    result = nlp.result(dataclasses.replace(guess, x=x), progress=None, ipopt={**WARM_START, "max_iter": 2})
    assert result.iterations == 2 and "Invalid_Number" not in result.status
