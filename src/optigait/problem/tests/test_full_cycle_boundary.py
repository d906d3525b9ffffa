"""The full-cycle problem (cycle="full"): plain periodicity at the ends, twice the intervals and
duration bounds, tracking over 0-100 % of the data; on synthetic numbers, no solve."""

import numpy as np
import pytest

from optigait.analysis.metrics import boundary_violation
from optigait.pipeline import Settings, build_gait, guess_from_solution
from optigait.problem.costs import family_cost, tracking_cost
from optigait.problem.gait import GaitProblem
from optigait.problem.guess import data_guess
from optigait.problem.winter import winter_data
from optigait.results.tests.synthetic import half_cycle
from optigait.settings import SettingsError
from optigait.solve import nlp_digest

SPEED, T = 1.3, 1.1
SIGNALS = {
    "hip_r": lambda ph: 0.4 * np.cos(2 * np.pi * ph),
    "knee_r_dot": lambda ph: np.sin(2 * np.pi * ph),
    "a_vasti_r": lambda ph: 0.2 + 0.1 * np.cos(2 * np.pi * ph),
}


def _boundary(model, cycle):
    f = GaitProblem(model, [family_cost("J2")], speed=SPEED, cycle=cycle).ocp().boundary
    return lambda x0, x1: np.asarray(f(x0, x1, T)).ravel()


def test_periodicity_holds_for_the_same_state_advanced_and_nothing_else(model):
    rng = np.random.default_rng(1)
    x0 = rng.normal(size=model.nx)
    forward = np.zeros(model.nx)
    forward[model.state_index("trunk_x")] = SPEED * T
    full, half = _boundary(model, "full"), _boundary(model, "half")
    np.testing.assert_allclose(full(x0, x0 + forward), 0.0, atol=1e-15)
    np.testing.assert_allclose(full(x0, x0 + forward + 1e-3 * np.eye(model.nx)[5]), 1e-3 * np.eye(model.nx)[5], atol=1e-15)
    # the symmetric boundary wants the mirror image; a full cycle wants the state itself
    mirrored = model.half_cycle_later(x0, SPEED * T)
    assert np.max(np.abs(half(x0, mirrored))) < 1e-15 and np.max(np.abs(full(x0, mirrored))) > 0.1
    np.testing.assert_allclose(model.cycle_later(x0, SPEED * T), x0 + forward, atol=0)


def test_an_unfolded_half_cycle_meets_the_full_cycle_boundary(model):
    half = half_cycle(model, SIGNALS, nodes=10, duration=T / 2, speed=SPEED)
    full = half.full_cycle(model)
    assert half.cycle == "half" and full.cycle == "full" and full.intervals == 20
    assert boundary_violation(model, half) < 1e-15 and boundary_violation(model, full) < 1e-15
    assert np.max(np.abs(_boundary(model, "full")(full.states[0], full.states[-1]))) < 1e-15
    assert full.full_cycle(model) is full  # never unfolded twice


def test_a_full_cycle_has_twice_the_intervals_and_duration_bounds(model):
    half = build_gait(model, [family_cost("J2")], Settings(intervals=10)).transcription
    full = build_gait(model, [family_cost("J2")], Settings(intervals=10, cycle="full")).transcription
    assert (half.n, full.n) == (10, 20)
    assert (full.ocp.duration_lb, full.ocp.duration_ub) == (2 * half.ocp.duration_lb, 2 * half.ocp.duration_ub)
    assert full.ocp.x_ub[model.state_index("trunk_x")] > half.ocp.x_ub[model.state_index("trunk_x")]


def test_the_half_cycle_nlp_does_not_depend_on_the_setting(model):
    """auto and half build today's half-cycle NLP for the packaged model (results stay bit-identical)."""
    digests = {c: nlp_digest(build_gait(model, [family_cost("J2")], Settings(intervals=10, cycle=c)).transcription) for c in ("auto", "half", "full")}
    assert digests["auto"] == digests["half"] != digests["full"]


def test_tracking_over_a_full_cycle_covers_the_whole_data(model):
    w = winter_data()
    tau = np.array([0.0, 0.25, 0.5, 0.75])
    for cycle, pct in (("half", 50.0 * tau), ("full", 100.0 * tau)):
        p = GaitProblem(model, tracking_cost(), cycle=cycle).ocp().stage_parameters(tau)
        means = p[: len(w.signals)]
        np.testing.assert_allclose(means[w.signals.index("knee_r")], w.at("knee_r", pct), atol=0)
        np.testing.assert_allclose(means[w.signals.index("hip_l")], w.at("hip_l", pct), atol=0)


def test_a_full_cycle_data_guess_is_periodic(model):
    g = data_guess(model, 20, SPEED, T, cycle="full")
    q = slice(0, 2 * model.nq)  # coordinates and velocities; CE lengths follow the posture
    periodic = model.cycle_later(g.x[0], SPEED * T)
    np.testing.assert_allclose(g.x[-1, q], periodic[q], atol=1e-9)
    # the half-cycle guess is the first half of it (the same data at the same percent)
    h = data_guess(model, 10, SPEED, T / 2)
    np.testing.assert_allclose(h.x[:, q], g.x[:11, q], atol=1e-9)


def test_guesses_across_cycles(model):
    half = half_cycle(model, SIGNALS, nodes=10, duration=T / 2, speed=SPEED)
    full_settings, half_settings = Settings(intervals=10, speed=SPEED, cycle="full"), Settings(intervals=10, speed=SPEED)
    unfolded = guess_from_solution(half, full_settings, model)
    assert unfolded.x.shape[0] == 21 and unfolded.duration == pytest.approx(T)
    np.testing.assert_allclose(unfolded.x, half.full_cycle(model).states, atol=1e-12)
    first_half = guess_from_solution(half.full_cycle(model), half_settings, model)
    np.testing.assert_allclose(first_half.x, half.states, atol=1e-12)
    with pytest.raises(ValueError, match="needs the model"):
        guess_from_solution(half, full_settings)


def test_a_problem_covers_half_or_full(model):
    with pytest.raises(SettingsError, match="cycle: a problem covers half or full, got 'auto'"):
        GaitProblem(model, [family_cost("J2")], cycle="auto")
