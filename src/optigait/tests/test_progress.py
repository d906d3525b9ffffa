"""Solve progress: a live line on a terminal, plain lines every few seconds elsewhere."""

import io

import numpy as np

from optigait import solve as solve_module
from optigait.solve import solve
from optigait.transcription import SCHEMES, Trajectory
from optigait.transcription.tests.double_integrator import double_integrator

N = 20


class Terminal(io.StringIO):
    def isatty(self):
        return True


def _solve(stream, **kw):
    tr = SCHEMES["euler"](double_integrator(), N)
    guess = Trajectory(x=np.zeros((N + 1, 2)), u=np.zeros((N, 1)), duration=1.0)
    # one IPOPT run: the re-scaled restarts (tested in transcription/tests) print their own lines
    res = solve(tr, guess, ipopt={"tol": 1e-12}, progress=stream, label="test ", objective_rtol=None, **kw)
    assert res.converged and res.iterations > 2
    return res, stream.getvalue()


def test_on_a_terminal_one_line_is_rewritten():
    res, text = _solve(Terminal())
    assert text.count("\r") == res.iterations + 1  # iteration 0 is the guess
    assert text.endswith("\n") and text.count("\n") == 1
    assert f"iteration {res.iterations:4d}" in text.splitlines()[-1].split("\r")[-1]


def test_in_a_log_every_line_is_a_line_and_the_last_iteration_is_shown():
    res, text = _solve(io.StringIO())
    assert "\r" not in text
    lines = text.splitlines()
    # the solve takes well under the interval: the first iteration and the last one
    assert len(lines) == 2, lines
    assert lines[0].startswith("test iteration    0") and lines[-1].startswith(f"test iteration {res.iterations:4d}")


def test_in_a_log_lines_come_at_the_interval(monkeypatch):
    clock = iter(np.arange(0.0, 1e4, 1.5))  # every reading of the clock is 1.5 s later
    monkeypatch.setattr(solve_module, "_now", lambda: float(next(clock)))
    res, text = _solve(io.StringIO(), plain_interval_s=3.0)
    lines = text.splitlines()
    iterations = [int(line.split()[2]) for line in lines]
    assert iterations[0] == 0 and iterations[-1] == res.iterations
    # one clock reading per iteration: a line every second iteration (3 s), plus the last one
    assert iterations[:-1] == list(range(0, res.iterations + 1, 2))[: len(iterations) - 1]
    assert len(lines) in (res.iterations // 2 + 1, res.iterations // 2 + 2)


def test_quiet_writes_nothing_and_still_solves():
    tr = SCHEMES["euler"](double_integrator(), N)
    guess = Trajectory(x=np.zeros((N + 1, 2)), u=np.zeros((N, 1)), duration=1.0)
    assert solve(tr, guess, ipopt={"tol": 1e-12}, progress=None).converged
