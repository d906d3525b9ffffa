"""Solve a transcribed problem with IPOPT (bundled MUMPS, exact Hessian by AD).

A result always says whether IPOPT converged; callers must look at ``converged`` before
using the trajectory as an answer (``SolveResult.require_converged`` raises otherwise).
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from typing import TextIO

import casadi as ca
import numpy as np

from .transcription import Trajectory, Transcription

SUCCESS = {"Solve_Succeeded", "Solved_To_Acceptable_Level"}

DEFAULT_IPOPT = {
    "tol": 1e-6,
    "constr_viol_tol": 1e-8,
    "max_iter": 3000,
    "linear_solver": "mumps",
    "hessian_approximation": "exact",
    "mu_strategy": "adaptive",
    "print_level": 0,
    "sb": "yes",
}


class NotConvergedError(RuntimeError):
    """A non-converged solution was used where a converged one is required."""


@dataclass
class SolveResult:
    trajectory: Trajectory
    status: str
    converged: bool
    iterations: int
    objective: float
    cost_terms: dict[str, float]
    solve_time_s: float
    build_time_s: float
    max_defect: float
    ipopt_options: dict = field(default_factory=dict)

    def require_converged(self) -> "SolveResult":
        if not self.converged:
            raise NotConvergedError(f"IPOPT did not converge: {self.status}")
        return self


class _Progress(ca.Callback):
    """IPOPT iteration callback printing one live line: iteration, objective, infeasibility."""

    def __init__(self, n_x: int, n_g: int, lbg, ubg, stream: TextIO, label: str):
        ca.Callback.__init__(self)
        self.n_x, self.n_g = n_x, n_g
        self.lbg, self.ubg = np.asarray(lbg), np.asarray(ubg)
        self.stream, self.label = stream, label
        self.iteration = 0
        self.t0 = time.perf_counter()
        self.construct("progress", {"enable_fd": False})

    def get_n_in(self):
        return ca.nlpsol_n_out()

    def get_n_out(self):
        return 1

    def get_name_in(self, i):
        return ca.nlpsol_out(i)

    def get_name_out(self, i):
        return "ret"

    def get_sparsity_in(self, i):
        name = ca.nlpsol_out(i)
        if name in ("f",):
            return ca.Sparsity.scalar()
        if name in ("x", "lam_x"):
            return ca.Sparsity.dense(self.n_x)
        if name in ("g", "lam_g"):
            return ca.Sparsity.dense(self.n_g)
        return ca.Sparsity(0, 0)

    def eval(self, args):
        g = np.asarray(args[ca.nlpsol_out().index("g")]).ravel()
        f = float(args[ca.nlpsol_out().index("f")])
        viol = float(np.max(np.concatenate([[0.0], self.lbg - g, g - self.ubg]))) if g.size else 0.0
        self.stream.write(
            f"\r{self.label}iteration {self.iteration:4d}  objective {f: .6e}  infeasibility {viol:.2e}  "
            f"{time.perf_counter() - self.t0:6.1f} s "
        )
        self.stream.flush()
        self.iteration += 1
        return [0]


def solve(
    transcription: Transcription,
    guess: Trajectory,
    ipopt: dict | None = None,
    progress: TextIO | None = sys.stderr,
    label: str = "",
) -> SolveResult:
    """Solve from ``guess``. ``progress=None`` keeps quiet."""
    opts = dict(DEFAULT_IPOPT)
    opts.update(ipopt or {})
    t0 = time.perf_counter()
    solver_opts = {"ipopt": opts, "expand": True, "print_time": False, "error_on_fail": False}
    callback = None
    if progress is not None:
        callback = _Progress(transcription.n_variables, transcription.lbg.size, transcription.lbg, transcription.ubg, progress, label)
        solver_opts["iteration_callback"] = callback
    solver = ca.nlpsol("gait", "ipopt", transcription.nlp, solver_opts)
    build = time.perf_counter() - t0
    w0 = np.clip(transcription.pack(guess), transcription.lbx, transcription.ubx)
    t1 = time.perf_counter()
    sol = solver(x0=w0, p=transcription.parameters, lbx=transcription.lbx, ubx=transcription.ubx, lbg=transcription.lbg, ubg=transcription.ubg)
    solve_time = time.perf_counter() - t1
    if progress is not None:
        progress.write("\n")
        progress.flush()
    stats = solver.stats()
    status = str(stats.get("return_status", "unknown"))
    if status == "User_Requested_Stop":  # Ctrl-C inside IPOPT: nothing is to be written
        raise KeyboardInterrupt
    w = np.asarray(sol["x"]).ravel()
    return SolveResult(
        trajectory=transcription.unpack(w),
        status=status,
        converged=bool(stats.get("success", False)) and status in SUCCESS,
        iterations=int(stats.get("iter_count", -1)),
        objective=float(sol["f"]),
        cost_terms=transcription.cost_terms(w),
        solve_time_s=solve_time,
        build_time_s=build,
        max_defect=transcription.max_defect(w),
        ipopt_options=opts,
    )
