"""Where the ground pushes on each foot: the centre of pressure of its contact elements."""

from __future__ import annotations

import numpy as np

from .gait2d import Model

MIN_COP_LOAD = 1.0  # N: below this vertical force the centre of pressure is undefined


def centre_of_pressure(model: Model, x: np.ndarray, side: str) -> float:
    """x of the point on the ground (y = 0) where the foot's total force has the same moment
    about Z as its ten element forces: px = (sum x_i fy_i - sum y_i fx_i) / Fy. Elements sit a
    few mm below y = 0, so leaving out the fx term would misplace the moment by fx * depth.
    In swing (less than MIN_COP_LOAD) there is no load to place: the point under the foot."""
    out = model.ground_reaction(x=x)
    fx = np.asarray(out[f"fx_{side}"]).ravel()
    fy = np.asarray(out[f"fy_{side}"]).ravel()
    pts = np.asarray(model.kinematics(q=x[model.slices()["q"]])[f"contact_points_{side}"])
    if fy.sum() < MIN_COP_LOAD:
        return float(np.mean(pts[0]))
    return float((pts[0] @ fy - pts[1] @ fx) / fy.sum())


def centre_of_pressure_path(model: Model, states: np.ndarray, side: str) -> np.ndarray:
    """``centre_of_pressure`` at every state (rows of ``states``) [m]."""
    return np.array([centre_of_pressure(model, x, side) for x in states])
