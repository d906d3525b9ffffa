"""Initial guesses: the tracked data's kinematics (Winter's by default) for tracking, earlier
results for prediction."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

from ..model import Model
from ..model.statics import IsometricSolver
from ..transcription import Trajectory
from .gait import half_cycles
from .gait_data import GaitData
from .winter import winter_data

# The hip height at each node is set so that the feet's static vertical contact force equals
# the data's vertical GRF (both feet; body weight where the data have none): found by bisection
# over this band about the height that just touches the ground with the lowest sole element.
# A fixed penetration of the lowest element (8 mm, the earlier guess) let the feet carry only
# 0.04-0.08 body weights: IPOPT's first step, linearising the cubic contact law at that shallow
# depth, drove a heel 4 cm deep (15 body weights), and the tracking solve spent ~120 of its
# ~290 iterations (25 intervals) getting feasible again with the Hessian regularised 1e4-1e7.
HEIGHT_SEARCH = (-0.06, 0.01)  # m, about the height at which the lowest element touches


def data_guess(
    model: Model, intervals: int, speed: float, duration: float, data: GaitData | None = None, activation: float = 0.05,
    cycle: str = "half",
) -> Trajectory:
    """States on the intervals + 1 nodes of the half cycle (``cycle="full"``: of the whole
    cycle, ``duration`` then being its duration) from the data's (default: Winter's) mean joint
    angles: trunk upright, hip height such that the feet carry the data's vertical GRF
    (``support_height``), velocities by periodic central differences, CE lengths in isometric balance at
    ``activation``; controls equal to that activation."""
    w = data if data is not None else winter_data()
    n = intervals
    span = half_cycles(cycle)
    tau = np.linspace(0.0, 1.0, n + 1)
    q = np.zeros((n + 1, model.nq))
    q[:, model.state_index("trunk_x")] = speed * duration * tau
    for side in ("r", "l"):
        for j in ("hip", "knee", "ankle"):
            q[:, model.state_index(f"{j}_{side}")] = w.at(f"{j}_{side}", 50.0 * span * tau)
    height = model.state_index("trunk_y")
    support = vertical_grf(w, 50.0 * span * tau)
    for k in range(n + 1):
        q[k, height] = support_height(model, q[k], support[k])
    # periodic central differences over the full cycle implied by symmetry: the node before
    # the first is the last but one half a cycle earlier, the one after the last the second
    # half a cycle later (over a full cycle: a whole cycle earlier and later)
    later = model.cycle_later if cycle == "full" else model.half_cycle_later
    h = duration / n
    qd = np.zeros_like(q)
    for k in range(n + 1):
        prev = q[k - 1] if k > 0 else later(q[n - 1], -speed * duration)
        nxt = q[k + 1] if k < n else later(q[1], speed * duration)
        qd[k] = (nxt - prev) / (2 * h)
    iso = IsometricSolver(model)
    lce = iso.lce_many(q, activation)
    a = np.full((n + 1, model.n_muscles), activation)
    x = np.hstack([q, qd, lce, a])
    u = np.full((n, model.nu), activation)
    return Trajectory(x=x, u=u, duration=duration)


def vertical_grf(data: GaitData, percent) -> np.ndarray:
    """Both feet's vertical GRF in the data [body weights] at ``percent`` of the cycle; where
    the data have no GRF, body weight (its mean over a cycle of level walking)."""
    names = ("grf_y_r", "grf_y_l")
    if not all(name in data.mean for name in names):
        return np.ones(np.shape(percent))
    return sum(data.at(name, percent) for name in names)


def support_height(model: Model, q: np.ndarray, load_bw: float, iterations: int = 50) -> float:
    """The hip height (trunk_y) at which, in posture ``q`` and at rest, the contact elements of
    both feet push up with ``load_bw`` body weights. The force falls monotonically with the
    height, so bisection over HEIGHT_SEARCH about the touching height finds it."""
    q = np.array(q, dtype=float)
    height = model.state_index("trunk_y")
    q[height] = 0.0
    kin = model.kinematics(q=q)
    touch = -min(float(np.min(np.asarray(kin[f"contact_points_{s}"])[1])) for s in ("r", "l"))
    x = np.zeros(model.nx)
    target = load_bw * model.params.body_weight
    lo, hi = touch + HEIGHT_SEARCH[0], touch + HEIGHT_SEARCH[1]
    for _ in range(iterations):
        x[: model.nq] = q
        x[height] = 0.5 * (lo + hi)
        grf = np.asarray(model.ground_reaction(x=x)["grf"]).ravel()
        if grf[model.grf_index("grf_y_r")] + grf[model.grf_index("grf_y_l")] > target:
            lo = x[height]  # pushing harder than the load: the hip goes up
        else:
            hi = x[height]
    return 0.5 * (lo + hi)


def resample(traj: Trajectory, intervals: int) -> Trajectory:
    """The same half (or full) cycle on another number of intervals: the states by a cubic
    spline in normalized time (not-a-knot ends) through the old nodes, the controls (constant
    over each interval, as the NLP has them) averaged over each new interval. Where the meshes
    share nodes those keep their values exactly, and a control that is constant over a new
    interval keeps its value, so refining by an integer factor and coarsening back returns the
    original to the bit: a solve on a finer mesh that first solves the coarse one
    (pipeline.refine) starts that from the coarse guess itself.

    A finer mesh's backward differences of linearly interpolated positions are the coarse
    velocities, constant between the old nodes and jumping at them, so the accelerations they
    imply are zero inside and the whole jump over one fine step at every old node: four times
    the coarse accelerations at 200 intervals from 50. With the velocities derived from the
    positions (``BackwardEuler``) those spikes are the guess's largest dynamics defects, and
    IPOPT's first steps went far from it (J2 at 200 intervals: 246 iterations, the first 50
    with the Hessian regularised 1e3-1e6). A cubic spline's second derivative is continuous,
    so the implied accelerations are the signal's. Between nodes it may pass a bound that a
    state touches at them (an activation at 0); the solver clips the guess to the bounds."""
    old = traj.x.shape[0] - 1
    if old == intervals:
        return traj
    x_old = np.asarray(traj.x, dtype=float)
    if old % intervals == 0:  # every new node is an old one
        x = x_old[:: old // intervals].copy()
    else:
        t_old, t_new = np.linspace(0.0, 1.0, old + 1), np.linspace(0.0, 1.0, intervals + 1)
        x = CubicSpline(t_old, x_old, axis=0)(t_new) if old > 1 else np.column_stack([np.interp(t_new, t_old, c) for c in x_old.T])
        if intervals % old == 0:  # every old node is a new one
            x[:: intervals // old] = x_old
    return Trajectory(x=x, u=_interval_averages(np.asarray(traj.u, dtype=float), intervals), duration=traj.duration)


def _interval_averages(u: np.ndarray, intervals: int) -> np.ndarray:
    """A control constant over each of len(u) equal intervals, averaged over each of
    ``intervals`` equal intervals of the same span; exactly the old value where it is constant
    over a new interval."""
    old = u.shape[0]
    edges_old, edges_new = np.linspace(0.0, 1.0, old + 1), np.linspace(0.0, 1.0, intervals + 1)
    overlap = np.minimum(edges_new[1:, None], edges_old[None, 1:]) - np.maximum(edges_new[:-1, None], edges_old[None, :-1])
    overlap[overlap < 1e-9 / max(old, intervals)] = 0.0  # edges that coincide up to rounding share no span
    weights = overlap / overlap.sum(axis=1, keepdims=True)
    average = weights @ u
    inside = weights > 0
    lo = np.where(inside[:, :, None], u[None], np.inf).min(axis=1)
    hi = np.where(inside[:, :, None], u[None], -np.inf).max(axis=1)
    return np.where(lo == hi, lo, average)


def at_speed(traj: Trajectory, state_names: list[str], advance: float, speed: float, duration_bounds: tuple[float, float]) -> Trajectory:
    """An earlier half cycle (covering ``advance`` metres) as a guess at another ``speed``:
    the same strides walked in another time. Positions stay, the duration becomes
    advance / speed and every velocity state is scaled by the inverse, so the feet do not
    slide and the ground forces stay what they were. Only where that duration leaves
    ``duration_bounds`` is the rest made up by stretching the forward position.

    Stretching the forward position alone (the earlier guess) keeps the leg motion's timing at
    a trunk speed it was not made for: at Winter's 1.325 m/s tracked and 1.1 m/s predicted the
    stance foot slides, the first dynamics defects reach 19 (scaled), and IPOPT needed 378
    iterations at 1.3 s each for J2 where this guess needs 188 at 0.06 s."""
    old_speed = advance / traj.duration if traj.duration > 0 else 0.0
    if old_speed <= 0:
        return traj
    lo, hi = duration_bounds
    duration = min(max(advance / speed, lo), hi)
    time_factor = traj.duration / duration  # velocities scale with it
    x = np.array(traj.x, dtype=float)
    for j, name in enumerate(state_names):
        if name.endswith("_dot"):
            x[:, j] *= time_factor
    forward = state_names.index("trunk_x")
    stretch = speed * duration / advance  # 1 unless the duration was clipped
    x[:, forward] = x[0, forward] + (x[:, forward] - x[0, forward]) * stretch
    x[:, state_names.index("trunk_x_dot")] *= stretch
    return Trajectory(x=x, u=np.array(traj.u, dtype=float), duration=duration)
