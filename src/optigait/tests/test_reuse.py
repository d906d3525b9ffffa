"""A build is reused only for the same NLP, and a reused build gives the answer a fresh one does."""

import dataclasses

import casadi as ca
import numpy as np
import pytest

from optigait import solve as solve_module
from optigait.model import Model
from optigait.model.variants import apply_override, parse_override
from optigait.pipeline import Settings, build_gait
from optigait.problem.costs import family_cost, tracking_cost
from optigait.solve import nlp_digest, solve
from optigait.transcription import SCHEMES, Trajectory
from optigait.transcription.tests.double_integrator import double_integrator


def _digest(model, costs, settings=Settings(intervals=10), **kw):
    return nlp_digest(build_gait(model, costs, settings, **kw).transcription)


def test_costs_of_one_weighting_are_one_nlp_and_everything_else_is_another(model):
    unit = {_digest(model, [family_cost(c)]) for c in ("J1", "J2", "J3", "J4")}
    volume = {_digest(model, [family_cost(c)]) for c in ("J5", "J6", "J7", "J8")}
    assert len(unit) == 1 and len(volume) == 1 and unit != volume
    j2 = unit.pop()
    others = [
        _digest(model, tracking_cost()),
        _digest(model, [family_cost("J2")], Settings(intervals=11)),
        _digest(model, [family_cost("J2")], Settings(intervals=10, speed=1.2)),
        _digest(model, [family_cost("J2")], Settings(intervals=10, scheme="midpoint")),
        _digest(model, [family_cost("J2")], max_vertical_grf_bw=1.3),
        _digest(Model(apply_override(model.params, parse_override("muscles.vasti.f_max", "x0.5"))), [family_cost("J2")]),
    ]
    assert j2 not in others and len(set(others)) == len(others)


def test_the_exponent_is_a_parameter_and_the_cost_keeps_its_value(model):
    nlp = build_gait(model, [family_cost("J4")], Settings(intervals=10)).transcription
    a = np.linspace(0.05, 0.6, model.n_muscles)
    x = np.zeros(model.nx)
    x[model.slices()["a"]] = a
    w = nlp.pack(Trajectory(x=np.tile(x, (nlp.n + 1, 1)), u=np.zeros((nlp.n, model.nu)), duration=0.6))
    assert nlp.cost_terms(w)["J4"] == pytest.approx(np.mean(a**10), rel=1e-12)


def _parametrised_integrator():
    """Minimum mean u^p (p even) with p a stage parameter: one NLP for every p."""
    ocp = double_integrator()
    x, u, p = ca.SX.sym("x", 2), ca.SX.sym("u", 1), ca.SX.sym("p", 1)
    return dataclasses.replace(
        ocp, stage_cost=ca.Function("L", [x, u, p], [u**p]), stage_parameters=lambda tau: np.full((1, len(tau)), 0.0)
    )


def test_a_reused_build_solves_another_parameter_as_a_fresh_build_does(monkeypatch):
    monkeypatch.setattr(solve_module, "_built", type(solve_module._built)())
    ocp = _parametrised_integrator()
    guess = Trajectory(x=np.zeros((21, 2)), u=np.zeros((20, 1)), duration=1.0)

    def run(exponent, reuse):
        ocp_p = dataclasses.replace(ocp, stage_parameters=lambda tau: np.full((1, len(tau)), exponent))
        return solve(SCHEMES["euler"](ocp_p, 20), guess, progress=None, reuse=reuse)

    first = run(2.0, True)
    reused = run(4.0, True)
    fresh = run(4.0, False)
    assert len(solve_module._built) == 1  # the second solve found the first's functions
    assert first.converged and reused.converged and fresh.converged
    assert reused.objective == pytest.approx(fresh.objective, rel=1e-9)
    assert np.allclose(reused.trajectory.u, fresh.trajectory.u, atol=1e-7)
    assert reused.objective != pytest.approx(first.objective, rel=1e-3)
