"""Static equilibria of the model: standing, and isometric muscle states.

Both are solved on the model's own implicit residual with xdot = 0, so they test the same
equations that collocation will use.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .gait2d import Model


@dataclass(frozen=True)
class Standing:
    x: np.ndarray  # state, velocities zero
    converged: bool
    status: str
    residual_norm: float  # max |implicit residual| at x, xdot = 0, u = a


@dataclass(frozen=True)
class StandingMeasures:
    """What a standing state shows: hip height, right knee and ankle angle, and the vertical
    ground reaction of both feet together, which balances body weight when standing is solved."""

    hip_height_m: float
    knee_deg: float  # right knee, + hyperextension
    ankle_deg: float  # right ankle, + dorsiflexion
    vertical_grf_n: float
    vertical_grf_bw: float


def standing_measures(model: Model, x: np.ndarray) -> StandingMeasures:
    grf = np.asarray(model.ground_reaction(x=x)["grf"]).ravel()
    vertical = float(grf[model.grf_index("grf_y_r")] + grf[model.grf_index("grf_y_l")])
    return StandingMeasures(
        hip_height_m=float(x[model.state_index("trunk_y")]),
        knee_deg=float(np.degrees(x[model.state_index("knee_r")])),
        ankle_deg=float(np.degrees(x[model.state_index("ankle_r")])),
        vertical_grf_n=vertical,
        vertical_grf_bw=vertical / model.params.body_weight,
    )


def standing_posture(model: Model, height_guess: float = 0.93) -> Standing:
    """A quiet-standing state: both feet on the ground, all velocities zero.

    Unknowns: q (trunk_x fixed at 0 because the ground has no preferred horizontal position),
    lce and a, with u = a. Constraint: the implicit residual vanishes at xdot = 0 (the
    horizontal force row is left out: with zero velocity friction is zero and the row is
    identically zero; so are the kinematic and activation rows at zero velocity and u = a,
    which leaves 8 force and 16 contraction equations). Objective: least squared activation plus a small pull of the joint
    angles towards upright, which picks one of the many static postures.
    """
    sl = model.slices()
    nq, nm = model.nq, model.n_muscles
    z = ca.MX.sym("z", nq - 1 + 2 * nm)
    q = ca.vertcat(0.0, z[: nq - 1])
    lce = z[nq - 1 : nq - 1 + nm]
    a = z[nq - 1 + nm :]
    x = ca.vertcat(q, ca.MX.zeros(nq), lce, a)
    res = model.implicit(x, ca.MX.zeros(model.nx), a)
    rows = sl["qdot"].start + 1, sl["lce"].stop
    keep = list(range(*rows))
    g = res[keep]
    objective = ca.sumsqr(a) + 1e-2 * ca.sumsqr(q[2:])

    lb = np.concatenate([[0.5, -0.5], -0.6 * np.ones(6), 0.3 * np.ones(nm), np.zeros(nm)])
    ub = np.concatenate([[1.2, 0.5], 0.6 * np.ones(6), 1.8 * np.ones(nm), model.excitable])
    q0 = np.concatenate([[height_guess, 0.0], np.zeros(6)])
    lmt = np.asarray(model.muscle_tendon_lengths(np.concatenate([[0.0], q0]))).ravel()
    m = model.muscle
    lce0 = np.clip((lmt - m.see_slack) / m.l_ceopt, 0.4, 1.7)
    z0 = np.concatenate([q0, lce0, 0.02 * model.excitable])
    solver = ca.nlpsol(
        "standing",
        "ipopt",
        {"x": z, "f": objective, "g": g},
        {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False, "ipopt.tol": 1e-10, "ipopt.constr_viol_tol": 1e-9},
    )
    sol = solver(x0=z0, lbx=lb, ubx=ub, lbg=0.0, ubg=0.0)
    stats = solver.stats()
    zs = np.asarray(sol["x"]).ravel()
    xs = np.concatenate([[0.0], zs[: nq - 1], np.zeros(nq), zs[nq - 1 :]])
    r = np.asarray(model.implicit(xs, np.zeros(model.nx), xs[sl["a"]])).ravel()
    return Standing(x=xs, converged=bool(stats["success"]), status=str(stats["return_status"]), residual_norm=float(np.max(np.abs(r))))


class IsometricSolver:
    """CE lengths at which every muscle is in isometric balance, for given q and a: the
    contraction rows of the implicit residual at xdot = 0, solved by bisection.

    Bisection rather than Newton because with a slack tendon the residual is nearly flat
    (only the small linear springs act), where Newton steps far out of range; the residual
    of each muscle depends on its own lce only, so all 16 are bisected at once.

    A muscle-tendon unit shorter than its tendon slack length plus the shortest CE in the
    bracket cannot be pulled taut: the residual is negative over the whole bracket (the
    active CE would keep shortening). Such a muscle is returned at the lower bracket end,
    where its tendon is slack and its force is the tiny linear-spring value; ``slack`` tells
    which muscles that was.
    """

    LCE_BRACKET = (0.05, 3.0)

    def __init__(self, model: Model):
        self.model = model
        nq, nm = model.nq, model.n_muscles
        lce = ca.SX.sym("lce", nm)
        par = ca.SX.sym("p", nq + nm)  # q, a
        x = ca.vertcat(par[:nq], ca.SX.zeros(nq), lce, par[nq:])
        res = model.implicit(x, ca.SX.zeros(model.nx), ca.SX.zeros(nm))[model.slices()["lce"]]
        self._residual = ca.Function("isometric_balance", [lce, par], [res])

    def lce(self, q, a, iterations: int = 64) -> np.ndarray:
        """Balanced CE lengths (n_muscles,) at one pose ``q`` and activation ``a``; ``slack``
        (n_muscles,) then tells which were slack."""
        lce = self.lce_many(np.asarray(q, dtype=float)[None, :], a, iterations)[0]
        self.slack = self.slack[0]
        return lce

    def lce_many(self, q, a, iterations: int = 64) -> np.ndarray:
        """Balanced CE lengths (N, n_muscles) at N poses (rows of ``q``) and activations (a
        scalar, one row, or N rows); ``slack`` (N, n_muscles) then tells which were slack.
        All poses are bisected together: one call of the residual per bisection step."""
        nm = self.model.n_muscles
        q = np.atleast_2d(np.asarray(q, dtype=float))
        a = np.broadcast_to(np.asarray(a, dtype=float), (q.shape[0], nm))
        par = np.hstack([q, a]).T
        lo = np.full((nm, q.shape[0]), self.LCE_BRACKET[0])
        hi = np.full((nm, q.shape[0]), self.LCE_BRACKET[1])
        residual = self._residual.map(q.shape[0])
        r_lo = np.asarray(residual(lo, par))
        r_hi = np.asarray(residual(hi, par))
        if np.any(r_hi > 0):
            bad = [n for n, r in zip(self.model.muscle_names, r_hi.max(axis=1)) if r > 0]
            raise RuntimeError(f"no isometric balance up to lce {self.LCE_BRACKET[1]} for {', '.join(bad)}")
        slack = r_lo <= 0
        hi = np.where(slack, lo, hi)
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            r_mid = np.asarray(residual(mid, par))
            same = np.sign(r_mid) == np.sign(r_lo)
            lo = np.where(same, mid, lo)
            r_lo = np.where(same, r_mid, r_lo)
            hi = np.where(same, hi, mid)
        self.slack = slack.T
        return (0.5 * (lo + hi)).T

    def state(self, q, a) -> np.ndarray:
        """The full state: q, zero velocities, balanced lce, activation a; ``slack`` as ``lce``."""
        x = self.states(np.asarray(q, dtype=float)[None, :], a)[0]
        self.slack = self.slack[0]
        return x

    def states(self, q, a) -> np.ndarray:
        """Full states (N, nx) at N poses: zero velocities, balanced lce, activations ``a``
        (a scalar, one row or N rows)."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        a = np.broadcast_to(np.asarray(a, dtype=float), (q.shape[0], self.model.n_muscles))
        return np.hstack([q, np.zeros_like(q), self.lce_many(q, a), a])
