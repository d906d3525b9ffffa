"""Solves shared by the study and report tests, made once per session (and per worker of the
suite that needs it): one small study (20 intervals, J2 and J4, tracking guess and J2 guess).
One study run serves them all: the tests that start a study with its first two solves done
get a copy of them (``seeds``)."""

import pytest

from optigait.study.tests.commands import SHARED, SMALL, seed, study


@pytest.fixture(scope="session")
def small(tmp_path_factory):
    root = tmp_path_factory.mktemp("study")
    cfg = root / "small.toml"
    cfg.write_text(SMALL)
    out = root / "run"
    r = study("--config", str(cfg), "--out", str(out), "--workers", "2")
    return {"cfg": cfg, "out": out, "result": r, "root": root}


@pytest.fixture(scope="session")
def seeds(small, tmp_path_factory):
    """A study folder of the small study's settings holding its tracking and J2 solves, copied
    from the small study: what a study leaves after finishing those tasks (the same files and
    digests), for the tests that start a study with them done."""
    folder = tmp_path_factory.mktemp("seeds") / "run"
    seed(folder, SMALL, small["out"], SHARED)
    return folder
