"""A full-cycle solve of the unchanged model reproduces the half-cycle solution (the symmetry
emerges), and a full-cycle result folder is used as it is by the loader, metrics and export.

Runtime: about 20 s on one core (J2 at 10 intervals per half cycle: the half cycle from
Winter's kinematics and the full cycle of 20 intervals from it, 17 s together; the CLI predict
of a one-sided variant, one iteration, and its export, 3 s)."""

import dataclasses
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from optigait.analysis.metrics import boundary_violation, gait_metrics
from optigait.pipeline import Settings, guess_from_solution, solve_gait
from optigait.problem.bounds import state_scale
from optigait.problem.costs import family_cost
from optigait.problem.guess import data_guess
from optigait.results import load_solution
from optigait.transcription import Trajectory

N = 10  # intervals per half cycle


@pytest.fixture(scope="module")
def solves(model, tmp_path_factory):
    settings = Settings(nodes=N, tolerance=1e-6)
    half = solve_gait(model, [family_cost("J2")], settings, data_guess(model, N, settings.speed, 0.55), progress=None)
    full_settings = dataclasses.replace(settings, cycle="full")
    g = guess_from_solution(half, full_settings, model)
    # made one-sided on purpose, so that the solve has to find the symmetry, not keep it
    right = [i for i, n in enumerate(model.control_names) if n.endswith("_r")]
    u = g.u.copy()
    u[:, right] = np.clip(u[:, right] + 0.05, 0.0, 1.0)
    x = g.x.copy()
    x[:, model.state_index("knee_l")] -= 0.05
    full = solve_gait(model, [family_cost("J2")], full_settings, Trajectory(x, u, g.duration), progress=None)
    root = tmp_path_factory.mktemp("cycles")
    half.save(root / "half")
    full.save(root / "full")
    return {"half": half, "full": full, "root": root}


def test_a_full_cycle_of_the_unchanged_model_is_the_half_cycle_solution(model, solves):
    half, full = solves["half"], solves["full"]
    assert half.converged and full.converged
    assert full.meta["cycle"] == "full" and half.meta["cycle"] == "half" and full.intervals == 2 * N
    assert full.meta["objective"] == pytest.approx(half.meta["objective"], rel=1e-4)
    scale = state_scale(model)
    # left and right agree: the second half is the first mirrored, half a stride on
    mirrored = model.half_cycle_later(full.states[: N + 1], full.advance / 2)
    assert np.max(np.abs(full.states[N:] - mirrored) / scale) < 1e-4
    assert np.max(np.abs(full.states - half.full_cycle(model).states) / scale) < 1e-4
    assert boundary_violation(model, full) < 1e-6
    assert full.meta["half_cycle_duration_s"] == pytest.approx(half.meta["half_cycle_duration_s"], rel=1e-4)


def test_a_full_cycle_folder_loads_as_it_was_saved_and_is_not_unfolded_again(model, solves):
    meta = json.loads((solves["root"] / "full" / "solution.json").read_text())
    assert meta["cycle"] == "full" and meta["nodes"] == N
    loaded = load_solution(solves["root"] / "full", model)
    assert loaded.cycle == "full" and loaded.intervals == 2 * N and loaded.full_cycle(model) is loaded
    assert load_solution(solves["root"] / "half", model).cycle == "half"
    on_full, on_half = gait_metrics(model, loaded), gait_metrics(model, solves["half"])
    assert on_full.stride_length_m == pytest.approx(on_half.stride_length_m, rel=1e-4)
    assert on_full.stance_fraction == on_half.stance_fraction
    assert set(on_half.asymmetry_index_pct.values()) == {0.0}  # symmetric by construction
    assert max(on_full.asymmetry_index_pct.values()) < 0.1  # symmetric within the solve tolerance
    r, l = on_full.per_side["r"], on_full.per_side["l"]
    assert r["step_time_s"] + l["step_time_s"] == pytest.approx(loaded.duration, rel=1e-12)
    assert r["step_length_m"] + l["step_length_m"] == pytest.approx(loaded.advance, rel=1e-12)


def test_a_one_sided_variant_is_predicted_over_the_full_cycle_from_a_half_cycle_guess(solves, tmp_path):
    out = tmp_path / "weak-vasti-r"
    env = dict(os.environ, OPTIGAIT_CACHE=str(tmp_path / "cache"))
    cmd = [sys.executable, "-m", "optigait", "predict", "--cost", "J2", "--set", "muscles.vasti_r.f_max=x0.5", "--guess",
           str(solves["root"] / "half"), "--intervals", str(N), "--max-iter", "1", "--no-figures", "--quiet", "--out", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    assert r.returncode == 1, r.stderr  # one iteration: saved, not converged
    meta = json.loads((out / "solution.json").read_text())
    assert meta["cycle"] == "full" and meta["problem"]["cycle"] == "full" and "unfolded to the full cycle" in meta["guess"]
    assert len((out / "trajectory.csv").read_text().splitlines()) == 2 * N + 2  # header, both ends
    assert "full cycle" in r.stdout
    r = subprocess.run([sys.executable, "-m", "optigait", "export", str(out), "--mot", "--set", "muscles.vasti_r.f_max=x0.5"],
                       capture_output=True, text=True, env=env)
    lines = (out / "kinematics.mot").read_text().splitlines()
    assert r.returncode == 0 and len(lines) - lines.index("endheader") - 2 == 2 * N + 1  # the full cycle, once
