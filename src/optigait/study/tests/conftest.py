"""Solves shared by the study and report tests, each made once per session (and per worker of
the suite that needs it): one small study (25 intervals, J2 and J4, tracking guess and J2
guess), and its first two solves made apart for the tests that start a study with them done.

The two are separate so that the suite's two workers can each take one half of these tests:
together they are the longest chain of the suite."""

import tomllib

import pytest

from optigait.study.config import config_from_dict
from optigait.study.runner import prepare_folder
from optigait.study.tasks import plan, run_task
from optigait.study.tests.commands import SHARED, SMALL, study


@pytest.fixture(scope="session")
def small(tmp_path_factory):
    root = tmp_path_factory.mktemp("study")
    cfg = root / "small.toml"
    cfg.write_text(SMALL)
    out = root / "run"
    r = study("--config", str(cfg), "--out", str(out), "--workers", "2")
    return {"cfg": cfg, "out": out, "result": r, "root": root}


@pytest.fixture(scope="session")
def seeds(tmp_path_factory):
    """A study folder of the small study's settings holding its tracking and J2 solves, made
    in this process by the function the study's workers run (the same files, digests and
    numbers as the study's own)."""
    folder = tmp_path_factory.mktemp("seeds") / "run"
    config = config_from_dict(tomllib.loads(SMALL))
    prepare_folder(folder, config)
    tasks = {t.id: t for t in plan(config)}
    for task in SHARED:
        meta = run_task(tasks[task], str(folder), config.to_dict())
        assert meta["converged"], meta["status"]
    return folder
