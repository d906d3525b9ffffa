"""Isometric joint-moment curves at full activation, the way the gait2d manual validates its
muscles: for each joint, sweep its angle with one other joint held at several angles, and
compute the moment with the muscles that have a positive (or negative) moment arm at that
joint fully active, with all muscles passive, and the difference ("active").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .gait2d import Model
from .statics import IsometricSolver

DEG = np.pi / 180.0

# joint -> (swept range [deg], the other joint that is varied, its angles [deg])
DEFAULT_SWEEPS = {
    "hip": ((-30.0, 90.0), "knee", (-120.0, -90.0, -60.0, -30.0, 0.0)),
    "knee": ((-120.0, 0.0), "hip", (-30.0, 0.0, 30.0, 60.0, 90.0)),
    "ankle": ((-60.0, 60.0), "knee", (-120.0, -90.0, -60.0, -30.0, 0.0)),
}


@dataclass(frozen=True)
class MomentCurves:
    joint: str
    angles_deg: np.ndarray  # (n,)
    other_joint: str
    other_angles_deg: np.ndarray  # (k,)
    passive: np.ndarray  # (k, n) N m, all muscles at a = 0
    total_positive: np.ndarray  # (k, n) muscles with positive moment arm at a = 1
    total_negative: np.ndarray  # (k, n) muscles with negative moment arm at a = 1

    @property
    def active_positive(self) -> np.ndarray:
        return self.total_positive - self.passive

    @property
    def active_negative(self) -> np.ndarray:
        return self.total_negative - self.passive


def isometric_curves(model: Model, joint: str, n_angles: int = 41, sweeps=None) -> MomentCurves:
    """Right-leg isometric moment curves for ``joint`` (hip, knee or ankle)."""
    sweeps = sweeps or DEFAULT_SWEEPS
    (lo, hi), other, others = sweeps[joint]
    angles = np.linspace(lo, hi, n_angles)
    idx = model.coordinate_names.index(f"{joint}_r")
    other_idx = model.coordinate_names.index(f"{other}_r")
    jrow = model.joint_names.index(f"{joint}_r")
    arms = model.muscle.moment_arms[:, jrow]
    # "fully active" is what the muscle can do: a paralysed or removed one stays at 0
    a_pos = (arms > 0) * model.excitable
    a_neg = (arms < 0) * model.excitable
    solver = IsometricSolver(model)
    q = np.zeros((len(others), n_angles, model.nq))
    q[..., model.state_index("trunk_y")] = 2.0  # clear of the ground (contact does not enter joint moments anyway)
    q[..., idx] = angles[None, :] * DEG
    q[..., other_idx] = np.asarray(others)[:, None] * DEG
    poses = q.reshape(-1, model.nq)
    moments = model.joint_moments.map(poses.shape[0])
    out = {}
    for key, act in (("passive", 0.0), ("pos", a_pos), ("neg", a_neg)):
        x = solver.states(poses, act)
        total = np.asarray(moments(x=x.T)["total"])[jrow]
        out[key] = total.reshape(len(others), n_angles)
    return MomentCurves(joint, angles, other, np.asarray(others), out["passive"], out["pos"], out["neg"])
