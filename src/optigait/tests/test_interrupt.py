"""Ctrl-C before IPOPT starts (building the guess and the NLP, mostly inside CasADi's C++)
stops as cleanly as during IPOPT: a KeyboardInterrupt from Python, no IPOPT iteration."""

import io
import os
import signal
import threading
import time

import casadi as ca
import pytest

from optigait.pipeline import Settings, track
from optigait.solve import check_interrupt, deferred_interrupt

DELAY_S = 0.3


def test_ctrl_c_while_the_nlp_is_built_stops_before_ipopt(model, monkeypatch):
    real = ca.nlpsol
    built = {}

    def nlpsol_interrupted_midway(*args, **kw):
        # the signal arrives while CasADi's C++ sets up the solver; one set-up takes ~0.03 s
        # now, so it is repeated to span the signal (nearly all of the time inside C++)
        threading.Timer(DELAY_S, os.kill, (os.getpid(), signal.SIGINT)).start()
        t0 = time.perf_counter()
        while (built.setdefault("seconds", 0.0)) <= 2 * DELAY_S:
            solver = real(*args, **kw)
            built["seconds"] = time.perf_counter() - t0
        return solver

    monkeypatch.setattr(ca, "nlpsol", nlpsol_interrupted_midway)
    before = signal.getsignal(signal.SIGINT)  # SIG_IGN when the suite runs as a background job
    progress = io.StringIO()
    with pytest.raises(KeyboardInterrupt):
        track(model, Settings(intervals=25), progress=progress)
    assert built["seconds"] > DELAY_S, "the NLP was built before the signal came: the test proves nothing"
    assert "iteration" not in progress.getvalue()
    assert signal.getsignal(signal.SIGINT) is before


def test_ctrl_c_while_the_guess_is_built_is_raised_when_it_is_done():
    steps = []
    with pytest.raises(KeyboardInterrupt):
        with deferred_interrupt():
            os.kill(os.getpid(), signal.SIGINT)
            steps.append("still running")  # the signal did not cut the step short
            check_interrupt()
            steps.append("not reached")
    assert steps == ["still running"]
    with deferred_interrupt():  # a new block starts without the old request
        check_interrupt()
