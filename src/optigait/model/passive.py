"""Passive joint moments of gait2d 2010: soft range-of-motion limits, a linear spring, damping.

    M = -k_lin (phi - phi_lin) - k_rom [s(phi - phi_max) - s(phi_min - phi)] - B phidot,
    s(x) = (x + sqrt(x^2 + D^2)) / 2,

``s`` is a smoothed ramp: about 0 inside the range, about x beyond it, D/2 at the limit.
"""

from __future__ import annotations

import casadi as ca

from .parameters import JointPassive


def soft_ramp(x, width: float):
    return 0.5 * (x + ca.sqrt(x * x + width * width))


def passive_moment(phi, phidot, j: JointPassive):
    limits = soft_ramp(phi - j.phi_max, j.transition) - soft_ramp(j.phi_min - phi, j.transition)
    return -j.k_lin * (phi - j.phi_lin) - j.k_rom * limits - j.damping * phidot
