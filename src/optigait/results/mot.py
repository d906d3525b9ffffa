"""OpenSim Storage (.mot) export of the full gait cycle: kinematics and ground reactions.

Kinematics: our coordinate names; translations in m, angles in degrees (inDegrees=yes).
gait2d's signs match OpenSim's gait models (hip flexion +, knee flexion -, ankle dorsiflexion +).
GRF: per foot force (vx, vy, vz) [N], centre of pressure (px, py, pz) [m] and free torque
about the vertical [N m], in the column names OpenSim's ExternalLoads expect.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..atomic import atomic_file
from ..model import Model
from .solution import Solution


def _write_mot(path: Path, name: str, columns: list[str], data: np.ndarray, in_degrees: bool) -> Path:
    with atomic_file(path) as tmp, open(tmp, "w") as fh:
        fh.write(f"{name}\nversion=1\nnRows={data.shape[0]}\nnColumns={data.shape[1]}\n")
        fh.write(f"inDegrees={'yes' if in_degrees else 'no'}\nendheader\n")
        fh.write("\t".join(columns) + "\n")
        for row in data:
            fh.write("\t".join(f"{v:.10g}" for v in row) + "\n")
    return path


def write_kinematics_mot(model: Model, sol: Solution, path: str | Path) -> Path:
    full = sol.full_cycle(model)
    q = full.states[:, : model.nq].copy()
    q[:, 2:] = np.degrees(q[:, 2:])
    return _write_mot(Path(path), "optigait_kinematics", ["time"] + model.coordinate_names, np.column_stack([full.time, q]), True)


def write_grf_mot(model: Model, sol: Solution, path: str | Path) -> Path:
    full = sol.full_cycle(model)
    cols = ["time"]
    data = [full.time]
    for side in ("r", "l"):
        fx = full.column(f"grf_x_{side}")
        fy = full.column(f"grf_y_{side}")
        px = np.zeros_like(fx)
        for k in range(full.states.shape[0]):
            out = model.ground_reaction(full.states[k])
            fy_el = np.asarray(out[2 if side == "r" else 4]).ravel()
            pts = np.asarray(model.kinematics(q=full.states[k, : model.nq])[f"contact_points_{side}"])
            px[k] = float(fy_el @ pts[0] / fy_el.sum()) if fy_el.sum() > 1.0 else float(np.mean(pts[0]))
        prefix = "ground_force" if side == "r" else "1_ground_force"
        cols += [f"{prefix}_v{a}" for a in "xyz"] + [f"{prefix}_p{a}" for a in "xyz"]
        data += [fx, fy, np.zeros_like(fx), px, np.zeros_like(fx), np.zeros_like(fx)]
    for side in ("r", "l"):
        prefix = "ground_torque" if side == "r" else "1_ground_torque"
        cols += [f"{prefix}_{a}" for a in "xyz"]
        data += [np.zeros_like(full.time)] * 3
    return _write_mot(Path(path), "optigait_grf", cols, np.column_stack(data), False)
