"""No message quotes what a user's file holds (issue 31 case 12): a value is shown by its kind
(errors.shown), a key only where it looks like a parameter path (errors.shown_key); a file
named by mistake (a line of /etc/passwd as a key or a value) is never printed."""

import pytest

from optigait.model import Model, ParameterError
from optigait.model.parameters import Parameters, default_parameter_text, load_parameters, parameters_from_record
from optigait.problem.cost_file import cost_from_table
from optigait.problem.costs import CostError
from optigait.study.config import StudyConfigError, config_from_dict
from optigait.tests.commands import in_process
from optigait.tests.test_bad_input import no_work, refused  # noqa: F401 (fixtures)

SECRET = "daemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin"


@pytest.mark.parametrize("old, new, field", [
    ('tension = "none"', f'tension = "{SECRET}"', "field 'contact.tension': unknown law (allowed: none, paper)"),
    ("thigh = { mass = 7.5", f'"{SECRET}" = {{ mass = 1.0 }}\nthigh = {{ mass = 7.5', "field 'segments.<key not shown>': unknown segment (allowed"),
    ('units = { mass = "kg"', f'units = {{ mass = "{SECRET}"', "field 'segments.units.mass': the unit is not a unit of mass (allowed"),
])
def test_a_parameter_files_bad_values_and_keys_are_named_not_quoted(tmp_path, capsys, no_work, old, new, field):
    params = tmp_path / "p.toml"
    params.write_text(default_parameter_text().replace(old, new, 1))
    line = refused(capsys, "model", "--params", str(params), "--out", str(tmp_path / "out"))
    assert line.startswith(f"optigait model: error: --params: {field}"), line
    assert "daemon" not in line and sorted(p.name for p in tmp_path.iterdir()) == ["p.toml"]


def test_a_result_records_unknown_key_is_not_quoted():
    record = load_parameters().to_dict()
    record["segments"]["trunk"][SECRET] = 1.0
    with pytest.raises(ParameterError) as caught:
        parameters_from_record(record, "solution.json")
    assert str(caught.value) == "solution.json: not a complete parameter record (TypeError)"
    assert isinstance(load_parameters(), Parameters)


def test_a_study_files_unknown_keys_are_not_quoted(tmp_path, capsys):
    study = tmp_path / "s.toml"
    study.write_text(f'"{SECRET}" = 1\n')
    r = in_process(capsys, "study", "--config", study, "--out", tmp_path / "out")
    line = r.stderr.strip()
    assert r.returncode == 2 and len(line.splitlines()) == 1 and "<key not shown>: unknown key (allowed" in line, line
    assert "daemon" not in line and not (tmp_path / "out").exists()
    for doc, field in [({"costs": [{"name": "c", SECRET: 1}]}, "costs[0].<key not shown>: unknown key"),
                       ({"custom": [{"name": "c", "p": 2, SECRET: 1}]}, "custom[0].<key not shown>: unknown key"),
                       ({"variants": [{"name": "v", "set": {SECRET: "1 deg"}}]}, "variants[0]: <key not shown>: not a parameter path")]:
        with pytest.raises(StudyConfigError) as caught:
            config_from_dict(doc)
        assert str(caught.value).startswith(field) and "daemon" not in str(caught.value), caught.value


@pytest.mark.parametrize("term, field", [
    ({"type": "effort", "weight": 1.0, "p": 2, SECRET: 1}, "terms[0].<key not shown>: unknown key of effort terms"),
    ({"type": "effort", "weight": 1.0, "p": 2, "weighting": SECRET}, "terms[0].weighting: must be one of"),
    ({"type": "accelerations", "weight": 1.0, "coordinates": [SECRET]}, "terms[0].coordinates[0]: unknown (allowed"),
    ({"type": "accelerations", "weight": 1.0, "scales": {SECRET: 1.0}}, "terms[0].scales.<key not shown>: not one of the coordinates"),
    ({"type": "device_work", "weight": 1.0, "part": SECRET}, "terms[0].part: must be one of positive, negative, absolute"),
])
def test_a_cost_files_bad_keys_and_words_are_named_not_quoted(term, field):
    with pytest.raises(CostError) as caught:
        cost_from_table({"name": "c", "terms": [term]}, Model())
    assert str(caught.value).startswith(field) and "daemon" not in str(caught.value), caught.value
