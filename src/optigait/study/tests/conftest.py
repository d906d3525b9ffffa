"""One small study (25 nodes, J2 and J4, tracking guess and J2 guess) shared by the study
and report tests: it is the slowest set-up of the suite, so it runs once per session."""

import pytest

from optigait.study.tests.commands import SMALL, study


@pytest.fixture(scope="session")
def small(tmp_path_factory):
    root = tmp_path_factory.mktemp("study")
    cfg = root / "small.toml"
    cfg.write_text(SMALL)
    out = root / "run"
    r = study("--config", str(cfg), "--out", str(out), "--workers", "2")
    return {"cfg": cfg, "out": out, "result": r, "root": root}
