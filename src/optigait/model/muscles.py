"""Hill-type muscle model (McLean et al. 2003, as in gait2d 2010), elementwise on vectors.

Forces are in units of Fmax, CE length ``lce`` in units of Lceopt and CE velocity ``v`` in
Lceopt/s. The muscle-tendon length is ``l0 - d . phi`` with constant moment arms ``d``.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .parameters import Parameters


@dataclass(frozen=True)
class MuscleArrays:
    """The per-muscle numbers as arrays (one entry per muscle, model order)."""

    f_max: np.ndarray
    l_ceopt: np.ndarray
    width: np.ndarray
    pee_slack: np.ndarray
    see_slack: np.ndarray
    l0: np.ndarray
    moment_arms: np.ndarray  # (n_muscles, 6): hip_r, knee_r, ankle_r, hip_l, knee_l, ankle_l
    k_see: np.ndarray  # Fmax per m^2 of tendon stretch
    hill_a: float
    g_max: float
    v_max: float
    k_pee: float
    pee_linear: float
    see_linear: float
    ce_damping: float
    c1: float
    c2: float

    @classmethod
    def from_parameters(cls, p: Parameters) -> "MuscleArrays":
        ms = p.muscles
        arms = np.zeros((len(ms), 6))
        for i, m in enumerate(ms):
            off = 0 if m.side == "r" else 3
            arms[i, off : off + 3] = (m.d_hip, m.d_knee, m.d_ankle)
        see_slack = np.array([m.see_slack for m in ms])
        mm = p.muscle_model
        return cls(
            f_max=np.array([m.f_max for m in ms]),
            l_ceopt=np.array([m.l_ceopt for m in ms]),
            width=np.array([m.width for m in ms]),
            pee_slack=np.array([m.pee_slack for m in ms]),
            see_slack=see_slack,
            l0=np.array([m.l0 for m in ms]),
            moment_arms=arms,
            k_see=1.0 / (mm.u_max * see_slack) ** 2,
            hill_a=mm.hill_a,
            g_max=mm.g_max,
            v_max=mm.v_max,
            k_pee=mm.k_pee,
            pee_linear=mm.pee_linear,
            see_linear=mm.see_linear,
            ce_damping=mm.ce_damping,
            c1=mm.c1,
            c2=mm.c2,
        )

    @property
    def eccentric_c(self) -> float:
        """Velocity constant of the eccentric branch that makes dF_FV/dv continuous at 0."""
        return self.v_max * self.hill_a * (self.g_max - 1.0) / (self.hill_a + 1.0)


def force_length(lce, width):
    """Gaussian CE force-length curve, 1 at lce = 1."""
    x = (lce - 1.0) / width
    return ca.exp(-x * x)


def force_velocity(v, m: MuscleArrays):
    """Hill's curve for shortening (v < 0); for lengthening a hyperbola rising to g_max
    whose slope at v = 0 equals Hill's, so F_FV is C1 at zero velocity."""
    vc = ca.fmin(v, 0.0)  # each branch only ever sees its own side: no pole, no NaN
    ve = ca.fmax(v, 0.0)
    concentric = (m.v_max + vc) / (m.v_max - vc / m.hill_a)
    c = m.eccentric_c
    eccentric = (m.g_max * ve + c) / (ve + c)
    return ca.if_else(v < 0, concentric, eccentric)


def _ramp_quadratic(x, k_lin, k_quad):
    """k_lin*x everywhere plus k_quad*x^2 when stretched (x > 0)."""
    return k_lin * x + k_quad * ca.fmax(x, 0.0) ** 2


def pee_force(lce, m: MuscleArrays):
    return _ramp_quadratic(lce - m.pee_slack, m.pee_linear * m.l_ceopt, m.k_pee)


def tendon_stretch(lmt, lce, m: MuscleArrays):
    """SEE elongation [m] beyond its slack length."""
    return lmt - lce * m.l_ceopt - m.see_slack


def see_force(lmt, lce, m: MuscleArrays):
    return _ramp_quadratic(tendon_stretch(lmt, lce, m), m.see_linear, m.k_see)


def contraction_residual(a, lce, lcedot, lmt, m: MuscleArrays):
    """F_SEE - (a F_FL F_FV + F_PEE + damping), in Fmax; zero when the muscle is in balance."""
    f_ce = a * force_length(lce, m.width) * force_velocity(lcedot, m)
    return see_force(lmt, lce, m) - (f_ce + pee_force(lce, m) + m.ce_damping * lcedot)


def _positive_root(b, c_neg, a2):
    """The non-negative root of a2 v^2 + b v - c_neg = 0 with a2 > 0, c_neg >= 0, free of
    cancellation for either sign of b."""
    disc = ca.sqrt(b * b + 4.0 * a2 * c_neg)
    return ca.if_else(b >= 0, 2.0 * c_neg / (b + disc + 1e-300), (disc - b) / (2.0 * a2))


def contraction_velocity(a, lce, lmt, m: MuscleArrays):
    """Solve the contraction equation for lcedot in closed form (for forward simulation).

    With g = F_SEE - F_PEE and f = a F_FL, each branch of F_FV turns
    f F_FV(v) + beta v = g into a quadratic in v; the branch follows from sign(g - f).
    """
    g = see_force(lmt, lce, m) - pee_force(lce, m)
    f = a * force_length(lce, m.width)
    beta = m.ce_damping
    # shortening: (beta/A) v^2 + (f + beta Vmax + g/A)(-v) - Vmax (f - g) = 0 in w = -v >= 0
    w = _positive_root(f + beta * m.v_max + g / m.hill_a, m.v_max * ca.fmax(f - g, 0.0), beta / m.hill_a)
    c = m.eccentric_c
    # lengthening: beta v^2 + (f g_max + beta c - g) v - c (g - f) = 0
    v_ecc = _positive_root(f * m.g_max + beta * c - g, c * ca.fmax(g - f, 0.0), beta)
    return ca.if_else(g < f, -w, v_ecc)


def activation_rate(u, a, m: MuscleArrays):
    """da/dt = (u - a)(c1 u + c2): faster activation than deactivation."""
    return (u - a) * (m.c1 * u + m.c2)
