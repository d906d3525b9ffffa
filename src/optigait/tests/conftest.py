"""Full-size solves shared by the tests of this folder: the tracking problem and one
prediction (J2, 1.1 m/s, the paper's first) at the paper's 50 nodes. The GRF-shape and tracking checks need the
real mesh; everything else reuses these two folders."""

import pytest

from optigait.pipeline import Settings, guess_from_solution, solve_gait, track
from optigait.problem.costs import family_cost


@pytest.fixture(scope="session")
def solved(tmp_path_factory, model):
    root = tmp_path_factory.mktemp("solves")
    settings = Settings(intervals=50)
    tracking = track(model, settings, progress=None)
    tracking.save(root / "track")
    pred = solve_gait(model, [family_cost("J2")], settings, guess_from_solution(tracking, settings), progress=None)
    pred.save(root / "J2")
    return {"root": root, "track": root / "track", "J2": root / "J2"}
