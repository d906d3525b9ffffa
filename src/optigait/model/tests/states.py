"""Random admissible states for the tests: a walking-like posture with the feet near and in
the ground, moderate velocities, CE lengths around optimum, activations in [0, 1]."""

import numpy as np

from optigait.model import Model


def random_state(model: Model, rng: np.random.Generator, height: float = 0.92) -> np.ndarray:
    q = np.zeros(model.nq)
    q[0] = rng.uniform(-0.5, 0.5)
    q[1] = height + rng.uniform(-0.02, 0.02)
    q[2] = rng.uniform(-0.1, 0.1)
    q[3:9] = rng.uniform(-0.3, 0.3, 6)
    q[[4, 7]] = rng.uniform(-0.6, 0.0, 2)  # knees flexed
    qd = rng.uniform(-1.0, 1.0, model.nq)
    lce = rng.uniform(0.7, 1.3, model.n_muscles)
    a = rng.uniform(0.0, 1.0, model.n_muscles)
    return np.concatenate([q, qd, lce, a])


def elements_in_ground(model: Model, x: np.ndarray) -> int:
    """How many contact elements penetrate the ground."""
    kin = model.kinematics(q=x[: model.nq])
    heights = np.concatenate([np.asarray(kin[f"contact_points_{s}"])[1] for s in ("r", "l")])
    return int(np.sum(heights < 0))
