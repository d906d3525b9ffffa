"""Foot-ground contact: the paper's eqs (2)-(3) with a smooth penetration.

For a contact element at height y (ground at y = 0) moving with (xdot, ydot):

    delta  = (sqrt(y^2 + eps^2) - y) / 2        smooth penetration
    f_y    = k delta^3 (1 + b deltadot)          eq. (2), deltadot = d(delta)/dt
    f_x    = -tanh(xdot / (2 v_c)) mu f_y        eq. (3): (1-e^-s)/(1+e^-s) = tanh(s/2)

``delta`` equals the true penetration -y to within eps^2/(4|y|) deep in the ground, is eps/2
at the surface, and decays like eps^2/(4y) above it, so every derivative exists everywhere;
with eps = 1 mm a sole element 1 cm above the ground pushes with under 1e-6 N.
"""

from __future__ import annotations

import casadi as ca

from .parameters import Contact


def penetration(y, ydot, eps: float):
    root = ca.sqrt(y * y + eps * eps)
    delta = 0.5 * (root - y)
    deltadot = 0.5 * (y / root - 1.0) * ydot
    return delta, deltadot


def element_force(y, xdot, ydot, c: Contact):
    """(f_x, f_y) [N] on one element."""
    delta, deltadot = penetration(y, ydot, c.penetration_smoothing)
    fy = c.stiffness * delta**3 * (1.0 + c.damping * deltadot)
    fx = -ca.tanh(xdot / (2.0 * c.friction_velocity)) * c.friction_coefficient * fy
    return fx, fy
