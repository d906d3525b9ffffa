"""Direct collocation of an implicit-dynamics optimal control problem, numbers only.

The transcription knows states, controls, a free duration, an implicit residual, stage-cost
terms, a boundary constraint and bounds. It does not know what the states mean. A scheme
(backward Euler, implicit midpoint) is a small subclass that says where the residual and the
cost are evaluated on each of the N intervals.

Decision variables: states on N + 1 nodes (both ends), controls on the N intervals, the
duration T; all scaled by nominal magnitudes so that IPOPT sees numbers of order one.
A scheme whose difference quotient defines a rate exactly (backward Euler: v_k+1 =
(q_k+1 - q_k) / h) leaves out the states that the OCP declares rates of others (``rates``):
they follow from the positions, and their residual rows vanish identically. The positions
one step before the first node stand in for the first node's rates. That removes 2 * 9 of
the 116 rows per interval of the gait KKT system that IPOPT factors one or more times per
iteration; the bounds of the rates go with them.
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
    ``rates``: pairs (i, j) where state j is the time derivative of state i and residual row i
    is xdot[i] - x[j] (times a constant; checked); a scheme that can (``eliminates_rates``)
    leaves the states j out of the decision variables, their bounds (``x_lb``, ``x_ub`` and
    ``x_first_*``) with them.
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
    rates: tuple[tuple[int, int], ...] = ()


def _check_rate_rows(ocp: OCP, rates: tuple[tuple[int, int], ...]) -> None:
    """Residual row i must be c * (xdot[i] - x[j]) with a constant c != 0 for each rate (i, j):
    only then does it vanish identically once x[j] is the difference quotient of x[i]."""
    if not rates:
        return
    x, xd, u = ca.SX.sym("x", ocp.nx), ca.SX.sym("xd", ocp.nx), ca.SX.sym("u", ocp.nu)
    dyn = ocp.dynamics if ocp.dynamics.is_a("SXFunction") else ocp.dynamics.expand()
    residual, everything = dyn(x, xd, u), ca.vertcat(x, xd, u)
    for i, j in rates:
        row = residual[i]
        d_rate, d_xd = ca.jacobian(row, x[j]), ca.jacobian(row, xd[i])
        rest = ca.substitute(row, ca.vertcat(x[j], xd[i]), ca.SX.zeros(2))
        linear = not ca.depends_on(ca.vertcat(d_rate, d_xd), everything) and not ca.depends_on(rest, everything)
        if not (linear and float(ca.evalf(d_xd)) != 0.0 and float(ca.evalf(d_rate + d_xd)) == 0.0 and float(ca.evalf(rest)) == 0.0):
            raise ValueError(f"rates: residual row {i} is not a constant times xdot[{i}] - x[{j}]")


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
    eliminates_rates = False  # whether x_k+1 - x_k = h xdot holds for the rates at the nodes

    def __init__(self, ocp: OCP, intervals: int):
        if intervals < 1:
            raise ValueError("intervals must be >= 1")
        self.ocp = ocp
        self.n = intervals
        self._layout()
        self._build()

    def _layout(self) -> None:
        """Which states are decision variables at the nodes (``kept``), which follow from
        positions as rates, and which residual rows are constraints."""
        nx = self.ocp.nx
        # in the order of the positions: an interval's columns must increase (upper triangle)
        rates = tuple(sorted(self.ocp.rates)) if self.eliminates_rates else ()
        self.positions = np.array([i for i, _ in rates], dtype=int)
        self.rate_states = np.array([j for _, j in rates], dtype=int)
        if len(set(self.rate_states)) < len(rates) or len(set(self.positions)) < len(rates) or set(self.positions) & set(self.rate_states):
            raise ValueError(f"rates: each position and each rate once, and no rate also a position: {rates}")
        _check_rate_rows(self.ocp, rates)
        self.kept = np.array([i for i in range(nx) if i not in set(self.rate_states)], dtype=int)
        self.residual_rows = np.array([i for i in range(nx) if i not in set(self.positions)], dtype=int)
        if rates and self.n < 2:
            raise ValueError("rates are left out on 2 or more intervals (the boundary needs node N-1 apart from node 0)")
        self.n_before = len(rates)  # the positions one step before the first node
        self.ny = len(self.kept)
        self._position_rows = [int(np.flatnonzero(self.kept == i)[0]) for i in self.positions]  # in kept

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
        return self.n_before + (self.n + 1) * self.ny + self.n * self.ocp.nu + 1

    @property
    def n_node_variables(self) -> int:
        """Where the controls begin: the positions before the first node and the nodes' states."""
        return self.n_before + (self.n + 1) * self.ny

    def _assemble(self, before, x, u, duration) -> np.ndarray:
        """Scaled decision vector of unscaled parts: positions before the first node, node
        states (N + 1, nx; the rates left out), controls (N, nu), duration."""
        o = self.ocp
        ys = (np.asarray(x, dtype=float)[:, self.kept] / o.x_scale[self.kept]).T
        pre = np.asarray(before, dtype=float) / o.x_scale[self.positions]
        return np.concatenate([pre, ys.ravel(order="F"), np.asarray(u, dtype=float).T.ravel(order="F"), [duration / self._t_scale]])

    def pack(self, traj: Trajectory) -> np.ndarray:
        """Unscaled trajectory -> scaled decision vector (the rates the scheme leaves out are
        the guess's first-node rates, carried by the positions one step before)."""
        x = np.asarray(traj.x, dtype=float)
        before = x[0, self.positions] - traj.duration / self.n * x[0, self.rate_states]
        return self._assemble(before, x, traj.u, traj.duration)

    def unpack(self, w) -> Trajectory:
        o = self.ocp
        w = np.asarray(w, dtype=float).ravel()
        nyv, duration = self.n_node_variables, float(w[-1] * self._t_scale)
        y = w[self.n_before : nyv].reshape((self.ny, self.n + 1), order="F").T * o.x_scale[self.kept]
        x = np.zeros((self.n + 1, o.nx))
        x[:, self.kept] = y
        if self.n_before:
            q = np.vstack([w[: self.n_before] * o.x_scale[self.positions], x[:, self.positions]])
            x[:, self.rate_states] = np.diff(q, axis=0) / (duration / self.n)
        u = w[nyv : nyv + self.n * o.nu].reshape((o.nu, self.n), order="F").T
        return Trajectory(x=x, u=u, duration=duration)

    @property
    def _n_path(self) -> int:
        """Path-constraint rows per interval."""
        return len(self.ocp.path_lb) if self.ocp.path is not None else 0

    def resample_multipliers(self, coarse: "Transcription", lam_x, lam_g) -> tuple[np.ndarray, np.ndarray]:
        """Multipliers of ``coarse`` (the same OCP and scheme on another mesh) on this mesh: a
        start for a solve from ``coarse``'s solution resampled. The objective is a mean over
        the intervals, so an interval's constraint multipliers and a node's bound multipliers
        scale with the step (n_coarse / n): interpolated linearly in normalized time at the
        intervals' evaluation points and the nodes, then scaled. The boundary rows' and the
        duration's multipliers do not depend on the mesh; the free positions before the first
        node have none."""
        o, c, ratio = self.ocp, coarse, coarse.n / self.n
        shape = lambda t: (t.ocp.nx, t.ocp.nu, t.name, len(t.ocp.boundary_lb), t._n_path)  # noqa: E731
        if shape(c) != shape(self):
            raise ValueError("resample_multipliers: the coarse transcription is of another problem or scheme")
        lam_x, lam_g = np.asarray(lam_x, dtype=float).ravel(), np.asarray(lam_g, dtype=float).ravel()

        def columns(values, rows, t_old, t_new):  # (rows, len(t_old)) column-major -> (rows, len(t_new))
            v = values.reshape((rows, len(t_old)), order="F")
            return np.vstack([np.interp(t_new, t_old, v[i]) for i in range(rows)]) if rows else np.zeros((0, len(t_new)))

        nodes_c, nodes_f = np.linspace(0.0, 1.0, c.n + 1), np.linspace(0.0, 1.0, self.n + 1)
        mid_c, mid_f = c.evaluation_times(), self.evaluation_times()
        nyv_c = c.n_node_variables
        y = columns(lam_x[c.n_before : nyv_c], c.ny, nodes_c, nodes_f) * ratio
        u = columns(lam_x[nyv_c : nyv_c + c.n * o.nu], o.nu, (np.arange(c.n) + 0.5) / c.n, (np.arange(self.n) + 0.5) / self.n) * ratio
        new_x = np.concatenate([np.zeros(self.n_before), y.ravel(order="F"), u.ravel(order="F"), lam_x[-1:]])
        nd, nrow = len(c.residual_rows), len(o.boundary_lb)
        defects = columns(lam_g[: c.n * nd], nd, mid_c, mid_f) * ratio
        boundary = lam_g[c.n * nd : c.n * nd + nrow]
        path = columns(lam_g[c.n * nd + nrow :], self._n_path, mid_c, mid_f) * ratio
        return new_x, np.concatenate([defects.ravel(order="F"), boundary, path.ravel(order="F")])

    def states(self, before, y, h):
        """Full states (nx, m) of kept states ``y`` (ny, m) on consecutive nodes and the
        positions ``before`` (n_before) one step ``h`` before the first: the rates are the
        backward differences of the positions. Symbolic (SX or MX), unscaled."""
        if not self.n_before:
            return y
        q = ca.horzcat(before, y[self._position_rows, :])
        rate = (q[:, 1:] - q[:, :-1]) / h
        kept = {int(s): r for r, s in enumerate(self.kept)}
        rates = {int(s): r for r, s in enumerate(self.rate_states)}
        return ca.vertcat(*[y[kept[s], :] if s in kept else rate[rates[s], :] for s in range(self.ocp.nx)])

    # ------------------------------------------------------------------ NLP
    def _build(self) -> None:
        o, n = self.ocp, self.n
        self._t_scale = 0.5 * (o.duration_lb + o.duration_ub)
        w = ca.MX.sym("w", self.n_variables)
        nb, nyv = self.n_before, self.n_node_variables
        ys = ca.reshape(w[nb:nyv], self.ny, n + 1)
        us = ca.reshape(w[nyv : nyv + n * o.nu], o.nu, n)
        duration = w[-1] * self._t_scale
        h = duration / n
        before = w[:nb] * ca.DM(o.x_scale[self.positions]) if nb else None
        x = self.states(before, ys * ca.repmat(ca.DM(o.x_scale[self.kept]), 1, n + 1), h)
        x_prev, x_next = x[:, :-1], x[:, 1:]
        xe = self.evaluation_state(x_prev, x_next)
        xdot = (x_next - x_prev) / h
        residual = o.dynamics.map(n)(xe, xdot, us)
        defects = residual / ca.repmat(ca.DM(o.residual_scale), 1, n)
        if nb:  # the rows that define the rates vanish identically
            defects = defects[self.residual_rows.tolist(), :]
        self._tau = self.evaluation_times()
        p = np.asarray(o.stage_parameters(self._tau), dtype=float)
        self._params = ca.MX.sym("p", p.shape[0], n)
        stage_inputs = (xe, xdot, us, self._params) if o.stage_cost.n_in() == 4 else (xe, us, self._params)
        terms = o.stage_cost.map(n)(*stage_inputs)  # (n_terms, n)
        cost_terms = ca.sum2(terms) / n
        g_boundary = o.boundary(x[:, 0], x[:, -1], duration)
        self._n_defects = n * len(self.residual_rows)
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
        # the positions before the first node are free: they carry the first node's rates
        free = np.full(self.n_before, np.inf)
        lo = self._assemble(-free, xl, np.tile(o.u_lb, (n, 1)), o.duration_lb)
        hi = self._assemble(free, xu, np.tile(o.u_ub, (n, 1)), o.duration_ub)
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
