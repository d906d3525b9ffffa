"""Model variants: an override changes exactly the named number, and what depends on it."""

import math

import numpy as np
import pytest

from optigait.tests.commands import in_process

from optigait.model import Model, ParameterError, load_parameters
from optigait.model.variants import Variant, command_line_variant, load_variant, parse_assignment

from .states import random_state


def _flat(d, prefix=""):
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flat(v, key + "."))
        elif isinstance(v, (list, tuple)) and v and isinstance(v[0], dict):
            for item in v:
                out.update(_flat(item, f"{key}.{item['name']}."))
        else:
            out[key] = v
    return out


def changed(a, b) -> dict:
    fa, fb = _flat(a.to_dict()), _flat(b.to_dict())
    return {k: (fa[k], fb[k]) for k in fa if fa[k] != fb[k]}


def variant(*assignments: str) -> Variant:
    return Variant("test", tuple(parse_assignment(a) for a in assignments))


BASE = load_parameters()


@pytest.mark.parametrize(
    "assignment, field, expected",
    [
        ("joints.knee.phi_max=5deg", "joints.knee.phi_max", math.radians(5)),
        ("joints.knee.phi_max=-5 deg", "joints.knee.phi_max", math.radians(-5)),
        ("muscle_model.t_act=10ms", "muscle_model.t_act", 0.01),
        ("muscle_model.g_max=1.8", "muscle_model.g_max", 1.8),
        ("contact.damping=0.85s/m", "contact.damping", 0.85),
        ("contact.toe_x=15cm", "contact.toe_x", 0.15),
        ("segments.trunk.mass=x1.1", "segments.trunk.mass", 50.85 * 1.1),
        ("environment.gravity=9.80665m/s^2", "gravity", 9.80665),
    ],
)
def test_an_override_changes_exactly_the_named_parameter(assignment, field, expected):
    new = variant(assignment).apply(BASE)
    diff = changed(BASE, new)
    assert list(diff) == [field]
    assert diff[field][1] == pytest.approx(expected, rel=1e-12)


def test_a_muscle_group_changes_both_legs_and_a_side_one_leg():
    both = changed(BASE, variant("muscles.vasti.f_max=x0.5").apply(BASE))
    assert sorted(both) == ["muscles.vasti_l.f_max", "muscles.vasti_r.f_max"]
    assert all(new == pytest.approx(old / 2) for old, new in both.values())
    one = changed(BASE, variant("muscles.soleus_r.see_slack=26cm").apply(BASE))
    assert list(one) == ["muscles.soleus_r.see_slack"] and one["muscles.soleus_r.see_slack"][1] == pytest.approx(0.26)


def test_later_overrides_win_and_the_record_keeps_what_was_written(tmp_path):
    path = tmp_path / "v.toml"
    path.write_text('name = "knee-0"\ndescription = "manual figure"\n[set]\n"joints.knee.phi_max" = "0 deg"\n"contact.n_elements" = 2\n')
    v = command_line_variant(str(path), ["joints.knee.phi_max=-5deg"])
    params = v.apply(BASE)
    assert params.joints["knee"].phi_max == pytest.approx(math.radians(-5)) and params.contact.n_elements == 2
    assert v.name == "knee-0"
    assert v.to_dict()["set"] == {"joints.knee.phi_max": "-5deg", "contact.n_elements": "2"}
    assert load_variant(path).to_dict()["set"]["joints.knee.phi_max"] == "0 deg"


def test_halving_fmax_halves_that_muscles_force_and_nothing_else():
    base, weak = Model(BASE), Model(variant("muscles.vasti.f_max=x0.5").apply(BASE))
    x = random_state(base, np.random.default_rng(3))
    is_vasti = np.array([n.startswith("vasti") for n in base.muscle_names])
    x[base.slices()["lce"]][is_vasti] = 0.6  # short CE, knee flexed: the tendon is stretched
    x[base.coordinate_names.index("knee_r")] = x[base.coordinate_names.index("knee_l")] = -1.0
    f0 = np.asarray(base.muscle_forces(x)).ravel()
    f1 = np.asarray(weak.muscle_forces(x)).ravel()
    assert np.all(f0[is_vasti] > 1.0)
    np.testing.assert_allclose(f1[is_vasti], 0.5 * f0[is_vasti], rtol=1e-12)
    np.testing.assert_array_equal(f1[~is_vasti], f0[~is_vasti])
    # the knee's muscle moment changes by the vasti's share alone
    m0 = np.asarray(base.joint_moments(x)[1]).ravel()
    m1 = np.asarray(weak.joint_moments(x)[1]).ravel()
    knee_r = base.joint_names.index("knee_r")
    vasti_r = base.muscle_names.index("vasti_r")
    d_knee = base.params.muscles[vasti_r].d_knee
    assert m0[knee_r] - m1[knee_r] == pytest.approx(d_knee * 0.5 * f0[vasti_r], rel=1e-9)


def test_contact_overrides_change_the_contact_force_as_the_law_says():
    base = Model(BASE)
    stiff = Model(variant("contact.stiffness=x2").apply(BASE))
    two = Model(variant("contact.n_elements=2").apply(BASE))
    x = random_state(base, np.random.default_rng(1), height=0.85)  # feet in the ground
    fy0 = np.asarray(base.ground_reaction(x=x)["fy_r"]).ravel()
    assert fy0.size == 10 and np.max(fy0) > 10.0
    np.testing.assert_allclose(np.asarray(stiff.ground_reaction(x=x)["fy_r"]).ravel(), 2 * fy0, rtol=1e-12)
    assert np.asarray(two.ground_reaction(x=x)["fy_r"]).size == 2
    # the heel and toe elements stay where they were
    np.testing.assert_allclose(np.asarray(two.ground_reaction(x=x)["fy_r"]).ravel(), fy0[[0, -1]], rtol=1e-12)


@pytest.mark.parametrize(
    "assignment, words",
    [
        ("joints.kne.phi_max=0deg", "unknown joint 'kne'"),
        ("joints.knee.stiffness=1", "unknown field 'stiffness'"),
        ("muscles.vasti_x.f_max=x2", "unknown muscle 'vasti_x'"),
        ("nonsense=3", "unknown parameter"),
        ("joints.knee.phi_max=0", "give a unit"),
        ("joints.knee.phi_max=0 m", "not a unit of angle"),
        ("muscle_model.t_act=fast", "cannot read"),
        ("segments.foot.mass=-1kg", "must be > 0"),
        ("contact.n_elements=2.5", "whole number"),
        ("muscles.vasti.f_max=x0", "factor must be > 0"),
        ("joints.knee.phi_max=-170deg", "phi_min"),
        ("muscle_model.t_act=0.1s", "t_act"),
        ("joints.knee.phi_max", "NAME=VALUE"),
    ],
)
def test_bad_overrides_are_refused_naming_the_entry(assignment, words):
    with pytest.raises(ParameterError) as info:
        variant(assignment).apply(BASE)
    msg = str(info.value)
    assert words in msg and assignment.split("=")[0] in msg and "\n" not in msg


def test_bad_variant_file_entries_are_named(tmp_path):
    path = tmp_path / "v.toml"
    path.write_text('name = "v"\ncolour = "red"\n')
    with pytest.raises(ParameterError, match="colour"):
        load_variant(path)
    path.write_text('name = "has space"\n')
    with pytest.raises(ParameterError, match="name"):
        load_variant(path)


def test_cli_bad_override_is_one_line_exit_2_and_writes_nothing(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    monkeypatch.setenv("OPTIGAIT_CACHE", str(tmp_path / "cache"))
    for cmd in (["predict", "--cost", "J2"], ["track"], ["model", "--no-isometric"]):
        r = in_process(capsys, *cmd, "--set", "joints.knee.phi_max=0", "--out", out)
        lines = r.stderr.strip().splitlines()
        assert r.returncode == 2 and len(lines) == 1 and "joints.knee.phi_max" in lines[0], r.stderr
        assert not out.exists() and not (tmp_path / "cache").exists()


def test_one_sided_changes_are_refused_for_half_cycle_solves_but_not_for_the_model(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("OPTIGAIT_CACHE", str(tmp_path / "cache"))
    r = in_process(capsys, "predict", "--cycle", "half", "--set", "muscles.vasti_r.f_max=x0.5", "--out", tmp_path / "p")
    assert r.returncode == 2 and "muscles.vasti_r.f_max" in r.stderr and "legs differ" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert r.stderr.startswith("optigait predict: error: --cycle: half: "), r.stderr
    assert not (tmp_path / "p").exists() and not (tmp_path / "cache").exists()
    r = in_process(capsys, "model", "--no-isometric", "--set", "muscles.vasti_r.f_max=x0.5", "--out", tmp_path / "m")
    assert r.returncode == 0 and (tmp_path / "m" / "standing.png").is_file()
