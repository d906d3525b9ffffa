"""State and control bounds and nominal scales for gait (physical units)."""

from __future__ import annotations

import numpy as np

from ..model import Model

# bounds that are not model properties: generous but physical for walking
TRUNK_Y = (0.5, 1.3)  # m, hip height
TRUNK_ANGLE = (-0.5, 0.5)  # rad (about +-29 deg)
TRUNK_X_DOT = (-1.0, 5.0)  # m/s
TRUNK_Y_DOT = (-3.0, 3.0)  # m/s
ANGULAR_SPEED = 30.0  # rad/s, every angle
LCE = (0.05, 2.0)  # Lceopt


def state_bounds(model: Model, speed: float, duration_ub: float) -> tuple[np.ndarray, np.ndarray]:
    sl = model.slices()
    lo = np.zeros(model.nx)
    hi = np.zeros(model.nx)
    lo[0], hi[0] = -1.0, 1.0 + speed * duration_ub
    lo[1], hi[1] = TRUNK_Y
    lo[2], hi[2] = TRUNK_ANGLE
    joints = model.params.joints
    for i, name in enumerate(model.joint_names):
        j = joints[name.rsplit("_", 1)[0]]
        lo[3 + i], hi[3 + i] = j.phi_min, j.phi_max
    qd = sl["qdot"]
    lo[qd], hi[qd] = -ANGULAR_SPEED, ANGULAR_SPEED
    lo[qd.start], hi[qd.start] = TRUNK_X_DOT
    lo[qd.start + 1], hi[qd.start + 1] = TRUNK_Y_DOT
    lo[sl["lce"]], hi[sl["lce"]] = LCE
    lo[sl["a"]], hi[sl["a"]] = 0.0, 1.0
    return lo, hi


def control_bounds(model: Model) -> tuple[np.ndarray, np.ndarray]:
    return np.zeros(model.nu), np.ones(model.nu)


def state_scale(model: Model) -> np.ndarray:
    sl = model.slices()
    s = np.ones(model.nx)
    s[sl["qdot"]] = 3.0
    s[sl["qdot"].start : sl["qdot"].start + 2] = 1.0
    return s


def residual_scale(model: Model) -> np.ndarray:
    """Typical magnitudes of the residual rows: velocity [m/s, rad/s], force [N] and moment
    [N m], contraction balance [Fmax], activation rate [1/s]."""
    sl = model.slices()
    s = np.ones(model.nx)
    s[sl["q"]] = 3.0
    s[sl["qdot"]] = 50.0
    s[sl["qdot"].start : sl["qdot"].start + 2] = model.params.body_weight
    s[sl["lce"]] = 1.0
    s[sl["a"]] = 10.0
    return s
