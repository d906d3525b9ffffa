"""Direct collocation of an implicit-dynamics optimal control problem, numbers only.

The transcription knows states, controls, a free duration, an implicit residual, stage-cost
terms, a boundary constraint and bounds. It does not know what the states mean. A scheme
(backward Euler, implicit midpoint) is a small subclass that says where the residual and the
cost are evaluated on each of the N intervals.

Decision variables: states on N + 1 nodes (both ends), controls on the N intervals, the
duration T; all scaled by nominal magnitudes so that IPOPT sees numbers of order one.
The objective is the time average of the stage cost, (1/T) * integral L dt, which on a
uniform mesh is the mean of L over the cost points: it does not depend on T explicitly.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Callable

import casadi as ca
import numpy as np


@dataclass(frozen=True)
class OCP:
    """An optimal control problem of the form

        min_{x(.), u(.), T}  sum_i  (1/T) * integral_0^T  L_i(x, xdot, u, p(t/T)) dt
        s.t.  dynamics(x, xdot, u) = 0,   boundary(x(0), x(T), T) in [b_lb, b_ub],
              x_lb <= x <= x_ub,  u_lb <= u <= u_ub,  T_lb <= T <= T_ub.

    ``stage_cost`` returns the vector of terms L_i; ``cost_names`` names them. It is a function
    of (x, u, p), or of (x, xdot, u, p) when a term needs rates that are not states (the CE
    velocity of a metabolic cost); xdot is then the scheme's difference quotient, as the
    dynamics residual sees it. Problems without such a term keep three inputs: the extra
    input, unused, would still reorder the sums in CasADi's Hessian by an ulp.
    ``stage_parameters(tau)`` gives the numeric parameters p at normalized times tau (for
    reference data in tracking costs); a problem without any returns an empty (0, n) array.
    ``x_first_lb``/``x_first_ub`` optionally tighten the bounds at the first node;
    ``path`` is an optional constraint ``path_lb <= path(x) <= path_ub`` at every evaluation point.
    """

    nx: int
    nu: int
    dynamics: ca.Function  # (x, xdot, u) -> residual (nx)
    stage_cost: ca.Function  # (x, u, p) or (x, xdot, u, p) -> terms (n_terms)
    cost_names: tuple[str, ...]
    boundary: ca.Function  # (x_first, x_last, T) -> g
    boundary_lb: np.ndarray
    boundary_ub: np.ndarray
    x_lb: np.ndarray
    x_ub: np.ndarray
    u_lb: np.ndarray
    u_ub: np.ndarray
    duration_lb: float
    duration_ub: float
    x_scale: np.ndarray
    residual_scale: np.ndarray
    stage_parameters: Callable[[np.ndarray], np.ndarray] = field(default=lambda tau: np.zeros((0, len(tau))))
    x_first_lb: np.ndarray | None = None
    x_first_ub: np.ndarray | None = None
    path: ca.Function | None = None  # x -> h, with path_lb <= h <= path_ub at every evaluation point
    path_lb: np.ndarray | None = None
    path_ub: np.ndarray | None = None


@dataclass
class Trajectory:
    """Unscaled values of the decision variables."""

    x: np.ndarray  # (N + 1, nx)
    u: np.ndarray  # (N, nu), control of interval k (between nodes k and k + 1)
    duration: float


class Transcription(ABC):
    """Builds the NLP of an OCP for N intervals. Subclasses define the evaluation points."""

    name = "abstract"
    order = 0  # expected order of accuracy

    def __init__(self, ocp: OCP, intervals: int):
        if intervals < 1:
            raise ValueError("intervals must be >= 1")
        self.ocp = ocp
        self.n = intervals
        self._build()

    # where the residual and the cost are evaluated, given the nodes either side
    @abstractmethod
    def evaluation_state(self, x_prev, x_next):
        """State at which the residual and the stage cost of an interval are evaluated."""

    @abstractmethod
    def evaluation_times(self) -> np.ndarray:
        """Normalized times (N,) of the evaluation points."""

    # ------------------------------------------------------------------ layout
    @property
    def n_variables(self) -> int:
        o = self.ocp
        return (self.n + 1) * o.nx + self.n * o.nu + 1

    def pack(self, traj: Trajectory) -> np.ndarray:
        """Unscaled trajectory -> scaled decision vector."""
        o = self.ocp
        xs = (np.asarray(traj.x, dtype=float) / o.x_scale).T  # (nx, N+1)
        us = np.asarray(traj.u, dtype=float).T
        return np.concatenate([xs.ravel(order="F"), us.ravel(order="F"), [traj.duration / self._t_scale]])

    def unpack(self, w) -> Trajectory:
        o = self.ocp
        w = np.asarray(w, dtype=float).ravel()
        nxv = (self.n + 1) * o.nx
        x = w[:nxv].reshape((o.nx, self.n + 1), order="F").T * o.x_scale
        u = w[nxv : nxv + self.n * o.nu].reshape((o.nu, self.n), order="F").T
        return Trajectory(x=x, u=u, duration=float(w[-1] * self._t_scale))

    # ------------------------------------------------------------------ NLP
    def _build(self) -> None:
        o, n = self.ocp, self.n
        self._t_scale = 0.5 * (o.duration_lb + o.duration_ub)
        w = ca.MX.sym("w", self.n_variables)
        nxv = (n + 1) * o.nx
        xs = ca.reshape(w[:nxv], o.nx, n + 1)
        us = ca.reshape(w[nxv : nxv + n * o.nu], o.nu, n)
        duration = w[-1] * self._t_scale
        x = xs * ca.repmat(ca.DM(o.x_scale), 1, n + 1)
        x_prev, x_next = x[:, :-1], x[:, 1:]
        h = duration / n
        xe = self.evaluation_state(x_prev, x_next)
        xdot = (x_next - x_prev) / h
        residual = o.dynamics.map(n)(xe, xdot, us)
        defects = residual / ca.repmat(ca.DM(o.residual_scale), 1, n)
        self._tau = self.evaluation_times()
        p = np.asarray(o.stage_parameters(self._tau), dtype=float)
        self._params = ca.MX.sym("p", p.shape[0], n)
        stage_inputs = (xe, xdot, us, self._params) if o.stage_cost.n_in() == 4 else (xe, us, self._params)
        terms = o.stage_cost.map(n)(*stage_inputs)  # (n_terms, n)
        cost_terms = ca.sum2(terms) / n
        g_boundary = o.boundary(x[:, 0], x[:, -1], duration)
        self._n_defects = n * o.nx
        g = ca.vertcat(ca.vec(defects), g_boundary)
        path_lb, path_ub = np.zeros(0), np.zeros(0)
        if o.path is not None:
            g = ca.vertcat(g, ca.vec(o.path.map(n)(xe)))
            path_lb, path_ub = np.tile(o.path_lb, n), np.tile(o.path_ub, n)
        self.nlp = {"x": w, "p": ca.vec(self._params), "f": ca.sum1(cost_terms), "g": g}
        self.cost_terms_function = ca.Function("cost_terms", [w, self.nlp["p"]], [cost_terms])
        self.defects_function = ca.Function("defects", [w], [ca.vec(defects)])
        self.parameters = p.ravel(order="F")
        self.lbg = np.concatenate([np.zeros(self._n_defects), o.boundary_lb, path_lb])
        self.ubg = np.concatenate([np.zeros(self._n_defects), o.boundary_ub, path_ub])
        lbx, ubx = self._bounds()
        self.lbx, self.ubx = lbx, ubx

    def _bounds(self) -> tuple[np.ndarray, np.ndarray]:
        o, n = self.ocp, self.n
        xl = np.tile(o.x_lb, (n + 1, 1))
        xu = np.tile(o.x_ub, (n + 1, 1))
        if o.x_first_lb is not None:
            xl[0] = o.x_first_lb
        if o.x_first_ub is not None:
            xu[0] = o.x_first_ub
        lo = self.pack(Trajectory(xl, np.tile(o.u_lb, (n, 1)), o.duration_lb))
        hi = self.pack(Trajectory(xu, np.tile(o.u_ub, (n, 1)), o.duration_ub))
        return lo, hi

    def derivatives(self, evaluate: Callable[[list[ca.Function]], list[ca.Function]] | None = None) -> dict[str, ca.Function]:
        """IPOPT's ``grad_f``, ``jac_g`` and ``hess_lag`` of ``nlp``, differentiated one interval
        at a time (see derivatives.py): the same values as CasADi's own of the whole NLP, in a
        fraction of the time. ``evaluate``: how to evaluate the interval functions (see
        ``interval_derivatives``)."""
        from .derivatives import interval_derivatives

        return interval_derivatives(self, evaluate)

    def cost_terms(self, w) -> dict[str, float]:
        vals = np.asarray(self.cost_terms_function(w, self.parameters)).ravel()
        return dict(zip(self.ocp.cost_names, (float(v) for v in vals)))

    def max_defect(self, w) -> float:
        return float(np.max(np.abs(np.asarray(self.defects_function(w)))))
