"""Parameter files: the packaged numbers, unit handling, and clear errors on bad input."""

import re

import pytest

from optigait.model import Model, ParameterError, load_parameters
from optigait.model.parameters import MUSCLE_GROUPS, default_parameter_text


def _write(tmp_path, text):
    path = tmp_path / "params.toml"
    path.write_text(text)
    return path


def test_packaged_parameters_are_the_paper_model():
    p = load_parameters()
    assert p.body_mass == pytest.approx(75.0, abs=1e-9)
    assert len(p.muscles) == 16
    assert p.muscle_names[:8] == [f"{g}_r" for g in MUSCLE_GROUPS]
    assert p.muscle_names[8:] == [f"{g}_l" for g in MUSCLE_GROUPS]
    assert p.contact.n_elements == 10 and len(p.contact.points) == 10
    assert p.contact.points[0][0] == pytest.approx(-0.06) and p.contact.points[-1][0] == pytest.approx(0.1636)
    assert p.muscle_model.c1 == pytest.approx(1 / 0.05 - 1 / 0.06)
    assert p.joints["knee"].phi_max == 0.0  # the isometric figure of the manual, see the parameter file


def test_other_units_give_the_same_numbers(tmp_path):
    text = default_parameter_text()
    text = text.replace('length = "m" }', 'length = "cm" }', 1)
    text = re.sub(r"trunk = \{ mass = 50.85, inertia = 3.17771821302, com_x = 0.0, com_y = 0.315504, length = 0.504 \}",
                  "trunk = { mass = 50.85, inertia = 3.17771821302, com_x = 0.0, com_y = 0.315504, length = 50.4 }", text)
    for seg, length in (("thigh", "0.441"), ("shank", "0.4428"), ("foot", "0.2736")):
        text = re.sub(rf"({seg} = .*length = ){length}", lambda m, L=length: m.group(1) + str(float(L) * 100), text)
    p = load_parameters(_write(tmp_path, text))
    ref = load_parameters()
    for name in ref.segments:
        assert p.segments[name].length == pytest.approx(ref.segments[name].length, rel=1e-12)


def test_modified_parameter_file_builds_a_different_model(tmp_path):
    text = default_parameter_text().replace("vasti = { f_max = 7000.0", "vasti = { f_max = 3500.0")
    p = load_parameters(_write(tmp_path, text))
    assert [m.f_max for m in p.muscles if m.group == "vasti"] == [3500.0, 3500.0]
    assert p.digest() != load_parameters().digest()
    Model(p)  # builds


def test_programmatic_changes_return_new_parameters():
    p = load_parameters()
    weak = p.with_muscle("vasti_r", f_max=3500.0)
    assert weak.muscles[4].f_max == 3500.0 and weak.muscles[12].f_max == 7000.0
    assert p.muscles[4].f_max == 7000.0
    heavy = p.scaled_body_mass(1.2)
    assert heavy.body_mass == pytest.approx(90.0)
    with pytest.raises(ParameterError, match="unknown muscle 'quads_r'"):
        p.with_muscle("quads_r", f_max=1.0)
    with pytest.raises(ParameterError, match="f_max.*must be > 0"):
        p.with_muscle("vasti_r", f_max=-1.0)


@pytest.mark.parametrize(
    "old, new, message",
    [
        # a missing field
        ("vasti = { f_max = 7000.0, ", "vasti = { ", r"field 'muscles\.vasti\.f_max': missing"),
        ("stiffness = 5.0e7\n", "", r"field 'contact\.stiffness': missing"),
        # a wrong unit
        ('d_ankle = "m" }', 'd_ankle = "deg" }', r"field 'muscles\.units\.d_ankle'.*not a unit of length"),
        ('t_act = "s"', 't_act = "m"', r"field 'muscle_model\.units\.t_act'.*not a unit of time"),
        # a negative mass
        ("foot = { mass = 1.0875", "foot = { mass = -1.0875", r"field 'segments\.foot\.mass': must be > 0"),
        # an unknown muscle name
        ("soleus = {", "solius = {", r"field 'muscles\.solius': unknown muscle \(allowed: iliopsoas"),
        # an unknown field, a non-number
        ("l0 = 0.271, d_hip = 0.0, d_knee = 0.042", "l0 = 0.271, d_hip = 0.0, d_knee = \"x\"", r"field 'muscles\.vasti\.d_knee': expected a number"),
        ("n_elements = 10", "n_elements = 0", r"field 'contact\.n_elements': must be a whole number >= 1"),
    ],
)
def test_bad_parameter_files_name_the_field(tmp_path, old, new, message):
    text = default_parameter_text()
    assert old in text
    with pytest.raises(ParameterError, match=message):
        load_parameters(_write(tmp_path, text.replace(old, new, 1)))


def test_missing_and_broken_files(tmp_path):
    with pytest.raises(ParameterError, match="not found"):
        load_parameters(tmp_path / "nope.toml")
    with pytest.raises(ParameterError, match="not valid TOML"):
        load_parameters(_write(tmp_path, "[model\n"))
