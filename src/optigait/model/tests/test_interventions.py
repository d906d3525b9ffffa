"""Interventions at the model level (issue 10's checks): a weaker muscle, an orthosis, a
prosthesis, paralysis, one leg's segment or joint, body scaling, and bad input."""

import math
from pathlib import Path

import numpy as np
import pytest

from optigait.tests.commands import in_process

from optigait.model import Model, ParameterError, load_parameters
from optigait.model.gait2d import ModelOptions
from optigait.model.interventions import scale_body
from optigait.model.statics import IsometricSolver, standing_measures, standing_posture
from optigait.model.variants import Variant, load_variant, one_sided_entries, parse_assignment, variant_from_dict
from optigait.problem.bounds import control_bounds, state_bounds
from optigait.problem.gait import choose_cycle
from optigait.settings import SettingsError

from .states import random_state

BASE = load_parameters()
EXAMPLES = Path(__file__).resolve().parents[4] / "studies" / "interventions"


def variant(*assignments: str) -> Variant:
    return Variant("test", tuple(parse_assignment(a) for a in assignments))


def model_of(*assignments: str, options: ModelOptions | None = None) -> Model:
    return Model(variant(*assignments).apply(BASE), options)


def moments(model: Model, x, output: str) -> np.ndarray:
    return np.asarray(model.joint_moments(x=x)[output]).ravel()


def test_the_packaged_model_has_no_interventions_and_keeps_its_digest():
    # 7d082dd01f98694f until v0.10.0, which added contact.tension and the metabolic numbers
    assert BASE.digest() == "86261b8dc6a8dd71"
    assert not {"devices", "paralysed", "removed", "sided_segments", "sided_joints"} & set(BASE.to_dict())
    assert Model().excitable.tolist() == [1.0] * 16


def test_halving_fmax_halves_that_muscles_isometric_moment():
    base, weak = Model(BASE), model_of("muscles.soleus.f_max=x0.5")
    q = np.zeros(base.nq)
    q[base.state_index("trunk_y")] = 2.0
    q[base.state_index("ankle_r")] = math.radians(10)  # dorsiflexed: the soleus tendon is taut
    a = np.array([1.0 if n == "soleus_r" else 0.0 for n in base.muscle_names])
    ankle = base.joint_names.index("ankle_r")
    soleus = base.muscle_names.index("soleus_r")
    m = {}
    for name, model in (("base", base), ("weak", weak)):
        x_active, x_passive = IsometricSolver(model).state(q, a), IsometricSolver(model).state(q, 0.0)
        m[name] = moments(model, x_active, "muscle")[ankle] - moments(model, x_passive, "muscle")[ankle]
        m[name + "_soleus"] = BASE.muscles[soleus].d_ankle * np.asarray(model.muscle_forces(x_active)).ravel()[soleus]
    assert m["base"] < -100.0  # plantarflexion
    assert m["weak"] == pytest.approx(0.5 * m["base"], rel=1e-6)
    assert m["weak_soleus"] == pytest.approx(0.5 * m["base_soleus"], rel=1e-9)


def test_an_orthosis_adds_k_times_neutral_minus_angle_minus_c_omega_at_its_joint():
    k, c, neutral = 200.0, 3.0, math.radians(5)
    device = ("devices.afo_r.stiffness=200N*m/rad", "devices.afo_r.damping=3N*m*s/rad", "devices.afo_r.neutral=5deg")
    # everything else zero: no muscles, no contact, the ankles' own passive springs off
    quiet = ("joints.ankle.k_rom=0N*m/rad", "joints.ankle.damping=0N*m*s/rad")
    off = ModelOptions(muscles=False, contact=False)
    with_afo, without = model_of(*quiet, *device, options=off), model_of(*quiet, options=off)
    rng = np.random.default_rng(7)
    ankle = with_afo.joint_names.index("ankle_r")
    for _ in range(5):
        x = random_state(with_afo, rng)
        phi, omega = x[with_afo.state_index("ankle_r")], x[with_afo.state_index("ankle_r_dot")]
        expected = k * (neutral - phi) - c * omega
        passive = moments(with_afo, x, "passive")
        assert passive[ankle] == pytest.approx(expected, rel=1e-12)
        assert passive[with_afo.joint_names.index("ankle_l")] == 0.0
        np.testing.assert_array_equal(np.delete(passive, ankle), np.delete(moments(without, x, "passive"), ankle))
        # the implicit residual: M qdd + c - Q, so the device moment appears with a minus sign
        xdot, u = rng.normal(size=with_afo.nx), rng.uniform(size=with_afo.nu)
        diff = np.asarray(with_afo.implicit(x, xdot, u)).ravel() - np.asarray(without.implicit(x, xdot, u)).ravel()
        row = with_afo.state_index("ankle_r_dot")
        assert diff[row] == pytest.approx(-expected, rel=1e-9)
        assert np.max(np.abs(np.delete(diff, row))) < 1e-9 * (1 + abs(expected))


def test_a_below_knee_prosthesis_leaves_no_muscle_force_at_that_ankle():
    base = Model(BASE)
    pros = Model(load_variant(EXAMPLES / "below-knee-prosthesis.toml").apply(BASE))
    removed = ["tibialis_ant_r", "soleus_r", "gastroc_r"]
    assert list(pros.params.removed) == sorted(removed, key=pros.muscle_names.index)
    x = random_state(pros, np.random.default_rng(2))  # activations anywhere in [0, 1]
    j = {n: pros.joint_names.index(n) for n in pros.joint_names}
    m_pros, m_base = moments(pros, x, "muscle"), moments(base, x, "muscle")
    assert m_pros[j["ankle_r"]] == 0.0
    for name in ("hip_l", "knee_l", "ankle_l", "hip_r"):
        assert m_pros[j[name]] == m_base[j[name]]
    # the gastrocnemius crosses the knee too: the right knee loses its share
    g = base.muscle_names.index("gastroc_r")
    f_base = np.asarray(base.muscle_forces(x)).ravel()
    assert m_base[j["knee_r"]] - m_pros[j["knee_r"]] == pytest.approx(BASE.muscles[g].d_knee * f_base[g], rel=1e-9)
    # their excitation and activation are held at 0, they cost no energy, the foot is lighter
    index = [pros.muscle_names.index(n) for n in removed]
    assert np.all(control_bounds(pros)[1][index] == 0.0) and np.sum(control_bounds(pros)[1]) == 13
    a_hi = state_bounds(pros, 1.3, 1.0)[1][[pros.state_index(f"a_{n}") for n in removed]]
    assert np.all(a_hi == 0.0)
    rate = np.asarray(pros.metabolic_rate_exact(x, np.zeros(pros.nx), x[pros.slices()["a"]])[1]).ravel()
    assert np.all(rate[index] == 0.0) and np.all(rate[[i for i in range(16) if i not in index]] > 0.0)
    assert pros.params.segment("foot", "r").mass == 0.8 and pros.params.segment("foot", "l").mass == 1.0875
    assert pros.params.devices_at("ankle_r")[0].stiffness == 400.0


def test_a_paralysed_muscle_keeps_its_passive_force_and_cannot_be_excited():
    par, rem = model_of("muscles.soleus.paralysed=true"), model_of("muscles.soleus.removed=true")
    soleus = [par.muscle_names.index(n) for n in ("soleus_r", "soleus_l")]
    assert control_bounds(par)[1][soleus].tolist() == [0.0, 0.0]
    x = random_state(par, np.random.default_rng(4))
    x[par.slices()["lce"]] = 0.5  # short CE: the tendon is stretched by the posture alone
    x[par.slices()["a"]] = 0.0
    assert np.all(np.asarray(par.muscle_forces(x)).ravel()[soleus] > 10.0)
    assert np.all(np.asarray(rem.muscle_forces(x)).ravel()[soleus] == 0.0)
    assert choose_cycle(par.params, "half") == choose_cycle(par.params) == "half"  # both legs: a half cycle is fine
    assert variant("muscles.soleus.paralysed=true", "muscles.soleus.paralysed=false").apply(BASE).digest() == BASE.digest()


def test_one_legs_segment_and_joint_and_later_shared_changes():
    p = variant("segments.foot_r.mass=0.8kg", "segments.foot.mass=x2", "joints.knee_r.phi_min=-40deg").apply(BASE)
    assert p.segment("foot", "r").mass == pytest.approx(1.6) and p.segment("foot", "l").mass == pytest.approx(2.175)
    assert p.body_mass == pytest.approx(75.0 - 0.2875 + 1.6 - 0.8 + 1.0875)
    model = Model(p)
    lo, hi = state_bounds(model, 1.3, 1.0)
    assert lo[model.state_index("knee_r")] == pytest.approx(math.radians(-40))
    assert lo[model.state_index("knee_l")] == pytest.approx(math.radians(-160))


@pytest.mark.parametrize("assignments", [
    ("devices.afo_r.stiffness=200Nm/rad",),
    ("muscles.soleus_r.paralysed=true",),
    ("segments.foot_l.mass=0.8kg",),
    ("joints.knee_r.phi_min=-40deg",),
])
def test_one_sided_interventions_get_a_full_cycle_and_refuse_a_half_one(assignments):
    v = variant(*assignments)
    assert choose_cycle(v.apply(BASE)) == choose_cycle(v.apply(BASE), "full") == "full"
    with pytest.raises(SettingsError, match="legs differ") as info:
        choose_cycle(v.apply(BASE), "half", one_sided_entries(v))
    assert assignments[0].split("=")[0] in str(info.value) and info.value.worded("cli").startswith("--cycle: half: ")
    both = variant(*assignments, *(a.replace("_r.", "_l.") if "_r." in a else a.replace("_l.", "_r.") for a in assignments))
    assert choose_cycle(both.apply(BASE), "half") == choose_cycle(both.apply(BASE)) == "half"
    assert choose_cycle(both.apply(BASE), "full") == "full"  # any model may be solved over the full cycle


def test_body_scaling_scales_masses_lengths_inertias_and_fmax():
    p = scale_body(BASE, mass=1.2, height=1.1)
    s0, s1 = BASE.segments["shank"], p.segments["shank"]
    assert s1.mass == pytest.approx(1.2 * s0.mass) and s1.length == pytest.approx(1.1 * s0.length)
    assert s1.inertia == pytest.approx(1.2 * 1.1**2 * s0.inertia) and s1.com_y == pytest.approx(1.1 * s0.com_y)
    m0, m1 = BASE.muscles[0], p.muscles[0]
    assert m1.f_max == pytest.approx(1.2 * m0.f_max) and m1.l_ceopt == pytest.approx(1.1 * m0.l_ceopt)
    assert m1.d_hip == pytest.approx(1.1 * m0.d_hip) and p.contact.toe_x == pytest.approx(1.1 * BASE.contact.toe_x)
    assert variant("body.mass_scale=1.2", "body.height_scale=1.1").apply(BASE) == p


@pytest.mark.parametrize("assignments, factor", [
    (("body.mass_scale=1.2",), 1.2),
    (("segments.trunk.mass=x1.2",), (50.85 * 1.2 + 24.15) / 75.0),
    (("segments.foot_r.mass=2kg",), (75.0 + 2.0 - 1.0875) / 75.0),
])
def test_mass_changes_move_the_standing_grf_to_the_new_body_weight(assignments, factor):
    model = model_of(*assignments)
    st = standing_posture(model)
    assert st.converged
    grf = standing_measures(model, st.x).vertical_grf_n
    assert model.params.body_weight == pytest.approx(factor * BASE.body_weight, rel=1e-12)
    assert grf == pytest.approx(model.params.body_weight, rel=1e-6)


def test_a_variant_file_with_devices_round_trips_through_its_record():
    v = load_variant(EXAMPLES / "afo-right.toml")
    again = variant_from_dict(v.to_dict(), "record")
    assert again.apply(BASE) == v.apply(BASE)
    assert v.apply(BASE).devices["afo_r"].stiffness == pytest.approx(3 * 180 / math.pi)


@pytest.mark.parametrize("example", sorted(p.name for p in EXAMPLES.glob("*.toml")))
def test_the_shipped_examples_load(example):
    v = load_variant(EXAMPLES / example)
    assert v.name == example.removesuffix(".toml") and v.description
    assert v.apply(BASE).digest() != BASE.digest()


@pytest.mark.parametrize("entry, words", [
    ("muscles.solues_r.paralysed=true", "unknown muscle 'solues_r'"),
    ("segments.foot_x.mass=1kg", "unknown side 'x'"),
    ("devices.afo_r.joint=ankel_r", "unknown joint 'ankel_r'"),
    ("devices.afo_r.stiffness=-200Nm/rad", "must be >= 0"),
    ("segments.foot_r.mass=0kg", "must be > 0"),
    ("devices.brace.damping=1Nms/rad", "devices.brace.joint"),
])
def test_cli_bad_interventions_are_one_line_exit_2_and_write_nothing(tmp_path, entry, words, capsys, monkeypatch):
    out = tmp_path / "out"
    monkeypatch.setenv("OPTIGAIT_CACHE", str(tmp_path / "cache"))
    r = in_process(capsys, "model", "--no-isometric", "--set", entry, "--out", out)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1, r.stderr
    assert entry.split("=")[0] in lines[0] and words in lines[0], lines[0]
    assert not out.exists() and not (tmp_path / "cache").exists()


@pytest.mark.parametrize("command", ["predict", "track"])
def test_cli_refuses_a_one_sided_device_for_a_half_cycle_solve(tmp_path, command, capsys, monkeypatch):
    out = tmp_path / "p"
    monkeypatch.setenv("OPTIGAIT_CACHE", str(tmp_path / "cache"))
    r = in_process(capsys, command, "--cycle", "half", "--variant", EXAMPLES / "afo-right.toml", "--out", out)
    assert r.returncode == 2 and "--cycle: half" in r.stderr and "devices.afo_r" in r.stderr and "legs differ" in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and not out.exists() and not (tmp_path / "cache").exists()


def test_bad_device_tables_in_a_variant_file_are_named(tmp_path):
    path = tmp_path / "v.toml"
    path.write_text('name = "v"\n[devices.afo_r]\nstiffness = "-1 N*m/rad"\n')
    with pytest.raises(ParameterError, match=r"devices\.afo_r\.stiffness.*must be >= 0"):
        load_variant(path).apply(BASE)
    path.write_text('name = "v"\n[devices.afo_r]\nstiffness = 200\n')
    with pytest.raises(ParameterError, match=r"devices\.afo_r\.stiffness: give a unit"):
        load_variant(path)
    path.write_text('name = "v"\ndevices = 3\n')
    with pytest.raises(ParameterError, match=r"\.devices: must hold one table per device"):
        load_variant(path)
