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
TRANSLATION_SPEEDS = ("trunk_x_dot", "trunk_y_dot")


def state_bounds(model: Model, speed: float, duration_ub: float) -> tuple[np.ndarray, np.ndarray]:
    names = model.state_names
    lo = np.zeros(model.nx)
    hi = np.zeros(model.nx)

    def bound(name: str, limits: tuple[float, float]) -> None:
        lo[names.index(name)], hi[names.index(name)] = limits

    bound("trunk_x", (-1.0, 1.0 + speed * duration_ub))
    bound("trunk_y", TRUNK_Y)
    bound("trunk_angle", TRUNK_ANGLE)
    for joint in model.joint_names:
        j = model.params.joint(joint)
        bound(joint, (j.phi_min, j.phi_max))
    for c in model.coordinate_names:
        bound(f"{c}_dot", (-ANGULAR_SPEED, ANGULAR_SPEED))
    bound("trunk_x_dot", TRUNK_X_DOT)
    bound("trunk_y_dot", TRUNK_Y_DOT)
    for muscle, top in zip(model.muscle_names, model.excitable):
        bound(f"lce_{muscle}", LCE)
        # a paralysed muscle's activation decays to 0 under u = 0 and periodicity keeps it there;
        # bounding it at 0 too says so to the solver instead of leaving it to find out
        bound(f"a_{muscle}", (0.0, top))
    return lo, hi


def control_bounds(model: Model) -> tuple[np.ndarray, np.ndarray]:
    """Excitations in [0, 1]; [0, 0] for a paralysed or removed muscle."""
    return np.zeros(model.nu), model.excitable.copy()


def state_scale(model: Model) -> np.ndarray:
    """Nominal magnitudes: 3 rad/s for angular velocities, 1 for everything else."""
    return np.array([3.0 if n.endswith("_dot") and n not in TRANSLATION_SPEEDS else 1.0 for n in model.state_names])


def residual_scale(model: Model) -> np.ndarray:
    """Typical magnitudes of the residual rows, one per state in the model's order: velocity
    [m/s, rad/s] for coordinates, force [N] (translations) and moment [N m] for velocities,
    contraction balance [Fmax] for CE lengths, activation rate [1/s] for activations."""
    def scale(name: str) -> float:
        if name in TRANSLATION_SPEEDS:
            return model.params.body_weight
        if name.endswith("_dot"):
            return 50.0
        if name.startswith("lce_"):
            return 1.0
        if name.startswith("a_"):
            return 10.0
        return 3.0  # a coordinate: its row is the velocity definition

    return np.array([scale(n) for n in model.state_names])
