"""A solve whose objective keeps falling 100-fold uses at most MAX_RESCALES re-scalings and then
runs to IPOPT's own verdict: it never ends on the stop that asks for a re-scaling."""

import numpy as np

from optigait import solve as solve_module
from optigait.solve import MAX_RESCALES, solve
from optigait.transcription import SCHEMES, Trajectory
from optigait.transcription.tests.double_integrator import double_integrator


def test_the_pass_after_the_last_rescaling_is_not_stopped(monkeypatch):
    tr = SCHEMES["euler"](double_integrator(), 5)
    calls = []

    def fake_pass(transcription, w0, opts, progress, label, plain_interval_s, warm=None, functions=None, rescale_below=None, compile=True):
        calls.append(rescale_below)
        stop = rescale_below is not None  # an objective that always falls far enough
        return solve_module._Pass(
            w=np.asarray(w0, dtype=float), lam_x=np.zeros(tr.n_variables), lam_g=np.zeros(tr.lbg.size), f=10.0 ** -len(calls),
            status="User_Requested_Stop" if stop else "Solve_Succeeded", success=not stop, iterations=1, solve_time_s=0.0,
            build_time_s=0.0, obj_scaling_factor=1.0, rescaled=stop,
        ), None

    monkeypatch.setattr(solve_module, "_ipopt_pass", fake_pass)
    res = solve(tr, Trajectory(np.zeros((6, 2)), np.zeros((5, 1)), 1.0), progress=None, reuse=False, objective_rtol=None)
    assert calls[:MAX_RESCALES] == [solve_module.RESCALE_FALL] * MAX_RESCALES and calls[MAX_RESCALES] is None
    assert len(calls) == MAX_RESCALES + 1 and res.status == "Solve_Succeeded" and res.converged
