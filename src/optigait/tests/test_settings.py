"""The solve settings are declared once (optigait.settings): every front end takes its
defaults from the declaration and words a bad value in its own spelling of the field."""

import dataclasses

import pytest

from optigait import cli
from optigait.settings import FIELD, FIELDS, Settings, SettingsError, default
from optigait.study.config import StudyConfigError, config_from_dict

# one bad value per setting that a front end can give: on the command line, in a study file
BAD = {
    "speed": ("6", 6.0),
    "intervals": ("4", 4),
    "refine_from": ("4", 4),
    "scheme": ("rk4", "rk4"),
    "tolerance": ("2", 2.0),
    "max_iterations": ("0", 0),
    "tracking_effort_weight": ("-1", -1.0),
    "cycle": ("quarter", "quarter"),
}


def test_every_settable_field_has_a_bad_value_here():
    assert set(BAD) == {f.name for f in FIELDS if f.flag or f.key}


@pytest.mark.parametrize("name", sorted(BAD))
def test_the_error_carries_the_field_and_each_front_end_spells_it(name):
    field = FIELD[name]
    with pytest.raises(SettingsError) as raised:
        Settings(**{name: BAD[name][1]})
    assert raised.value.setting is field and raised.value.field == name and str(raised.value).startswith(f"{name}: ")

    args = cli.build_parser().parse_args(["predict", field.flag, BAD[name][0], "--out", "x"])
    with pytest.raises(cli.UsageError) as cli_error:
        cli._settings(args)
    assert str(cli_error.value) == f"{field.flag}: {raised.value.problem}"

    with pytest.raises(StudyConfigError) as study_error:
        config_from_dict({field.key: BAD[name][1]})
    assert str(study_error.value) == f"{field.key}: {raised.value.problem}"


def test_an_old_spelling_is_named_as_typed():
    args = cli.build_parser().parse_args(["predict", "--nodes", "4", "--out", "x"])
    with pytest.raises(cli.UsageError, match=r"^--nodes: must be a whole number of intervals in \[5, 2000\], got 4$"):
        cli._settings(args)
    with pytest.raises(StudyConfigError, match=r"^intervals: must be a whole number of intervals in \[5, 2000\]"):
        config_from_dict({"intervals": 4})
    assert config_from_dict({"intervals": 12}).settings().intervals == 12 == config_from_dict({"nodes": 12}).settings().intervals
    with pytest.raises(StudyConfigError, match="intervals: the same setting as nodes"):
        config_from_dict({"nodes": 12, "intervals": 12})


def test_defaults_come_from_the_declaration():
    from optigait.pipeline import Settings as PipelineSettings
    from optigait.pipeline import SettingsError as PipelineSettingsError
    from optigait.problem.gait import GaitProblem
    from optigait.solve import DEFAULT_IPOPT

    assert PipelineSettings is Settings and PipelineSettingsError is SettingsError
    s = Settings()
    assert dataclasses.asdict(s) == {f.name: f.default for f in FIELDS}
    assert config_from_dict({}).settings() == s
    assert DEFAULT_IPOPT["tol"] == s.tolerance and DEFAULT_IPOPT["max_iter"] == s.max_iterations
    fields = {f.name: f.default for f in dataclasses.fields(GaitProblem)}
    assert fields["speed"] == default("speed") and fields["duration"] == default("duration_bounds")


def test_a_study_file_holds_the_same_keys_as_before():
    """The keys of study.json's record and of the digest are the study-file keys (the mesh's
    was "nodes" before v0.10.0: still read)."""
    d = config_from_dict({"speed": 1, "nodes": 25}).to_dict()
    assert list(d)[:6] == ["speed", "intervals", "scheme", "tolerance", "max_iterations", "tracking_effort_weight"]
    assert d["speed"] == 1.0 and isinstance(d["speed"], float) and d["intervals"] == 25
    # the cycle came later: at its default it is left out, so older study folders keep their digest
    assert "cycle" not in d and config_from_dict({"cycle": "full"}).to_dict()["cycle"] == "full"
    assert "cycle" not in Settings().recorded() and Settings(cycle="half").recorded()["cycle"] == "half"


def test_whole_numbers_and_booleans():
    assert Settings(speed=1).speed == 1.0 and isinstance(Settings(speed=1).speed, float)
    for bad in ({"speed": True}, {"intervals": 5.0}, {"max_iterations": True}, {"duration_bounds": (0.9, 0.3)}):
        with pytest.raises(SettingsError):
            Settings(**bad)
