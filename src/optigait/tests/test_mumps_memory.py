"""MUMPS's workspace margin (solve.MUMPS_MEM_PERCENT) is a memory setting, not a numerical
one: a factorisation that needs more than the margin fails with INFO(1) = -9 and IPOPT's MUMPS
interface retries it with the percentage doubled. A solve that starts with almost no margin
(1 %) must therefore reach the optimum the default margin reaches."""

import numpy as np

from optigait.pipeline import Settings, build_gait
from optigait.problem.costs import family_cost
from optigait.problem.guess import data_guess
from optigait.solve import DEFAULT_IPOPT, MUMPS_MEM_PERCENT


def test_the_default_asks_for_the_declared_margin():
    assert DEFAULT_IPOPT["mumps_mem_percent"] == MUMPS_MEM_PERCENT


def test_a_workspace_too_small_is_grown_and_the_solve_reaches_the_same_optimum(model, tmp_path):
    settings = Settings(nodes=10)
    nlp = build_gait(model, [family_cost("J2")], settings)
    guess = data_guess(model, 10, settings.speed, 0.55)
    log = tmp_path / "ipopt.txt"
    tight = nlp.result(guess, progress=None, ipopt={"mumps_mem_percent": 1, "output_file": str(log), "file_print_level": 4, "file_append": "yes"})
    default = nlp.result(guess, progress=None)
    assert "requires more memory" in log.read_text()  # the retry path was taken
    assert tight.converged and default.converged
    assert np.isclose(tight.objective, default.objective, rtol=1e-6, atol=0.0)
