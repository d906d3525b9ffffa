"""Initial guesses: the tracked data's kinematics (Winter's by default) for tracking, earlier
results for prediction."""

from __future__ import annotations

import numpy as np

from ..model import Model
from ..model.statics import IsometricSolver
from ..transcription import Trajectory
from .gait_data import GaitData
from .winter import winter_data

PENETRATION_GUESS = 0.008  # m, about what ten elements need to carry body weight


def data_guess(
    model: Model, nodes: int, speed: float, duration: float, data: GaitData | None = None, activation: float = 0.05
) -> Trajectory:
    """States on nodes + 1 points of the half cycle from the data's (default: Winter's) mean
    joint angles: trunk
    upright, hip height such that the lowest sole element is PENETRATION_GUESS deep,
    velocities by periodic central differences, CE lengths in isometric balance at
    ``activation``; controls equal to that activation."""
    w = data if data is not None else winter_data()
    tau = np.linspace(0.0, 1.0, nodes + 1)
    names = model.coordinate_names
    q = np.zeros((nodes + 1, model.nq))
    q[:, 0] = speed * duration * tau
    for side in ("r", "l"):
        for j in ("hip", "knee", "ankle"):
            q[:, names.index(f"{j}_{side}")] = w.at(f"{j}_{side}", 50.0 * tau)
    for k in range(nodes + 1):
        kin = model.kinematics(q=q[k])
        lowest = min(float(np.min(np.asarray(kin[f"contact_points_{s}"])[1])) for s in ("r", "l"))
        q[k, 1] = -lowest - PENETRATION_GUESS
    # periodic central differences over the full cycle implied by symmetry
    h = duration / nodes
    qd = np.zeros_like(q)
    mirror_q = model.state_mirror[: model.nq, : model.nq]
    for k in range(nodes + 1):
        prev = q[k - 1] if k > 0 else mirror_q @ q[nodes - 1] - np.eye(model.nq)[0] * speed * duration
        nxt = q[k + 1] if k < nodes else mirror_q @ q[1] + np.eye(model.nq)[0] * speed * duration
        qd[k] = (nxt - prev) / (2 * h)
    iso = IsometricSolver(model)
    lce = np.array([iso.lce(q[k], activation) for k in range(nodes + 1)])
    a = np.full((nodes + 1, model.n_muscles), activation)
    x = np.hstack([q, qd, lce, a])
    u = np.full((nodes, model.nu), activation)
    return Trajectory(x=x, u=u, duration=duration)


def resample(traj: Trajectory, nodes: int) -> Trajectory:
    """The same half cycle on another number of nodes (linear in normalized time)."""
    old = traj.x.shape[0] - 1
    if old == nodes:
        return traj
    t_old = np.linspace(0.0, 1.0, old + 1)
    t_new = np.linspace(0.0, 1.0, nodes + 1)
    x = np.column_stack([np.interp(t_new, t_old, traj.x[:, i]) for i in range(traj.x.shape[1])])
    tu_old = (np.arange(old) + 0.5) / old
    tu_new = (np.arange(nodes) + 0.5) / nodes
    u = np.column_stack([np.interp(tu_new, tu_old, traj.u[:, i]) for i in range(traj.u.shape[1])])
    return Trajectory(x=x, u=u, duration=traj.duration)
