"""Re-check an optimum by forward simulation: integrate the explicit dynamics, driven by the
optimal excitations (piecewise constant on the mesh intervals), from the solution's initial
state, and compare the joint angles with the collocation solution."""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

from ..model import Model
from ..results import Solution


@dataclass(frozen=True)
class Verification:
    rms_joint_angle_deg: float  # over the six joint angles and all nodes
    max_joint_angle_deg: float
    rms_per_joint_deg: dict[str, float]
    integrator: str
    steps: int
    success: bool
    message: str
    simulated_states: np.ndarray  # (N + 1, nx) at the nodes


def verify(model: Model, sol: Solution, rtol: float = 1e-6, atol: float = 1e-8, method: str = "Radau") -> Verification:
    x_sym = ca.SX.sym("x", model.nx)
    u_sym = ca.SX.sym("u", model.nu)
    f = model.explicit(x_sym, u_sym)
    jac = ca.Function("explicit_jacobian", [x_sym, u_sym], [ca.jacobian(f, x_sym)])
    rhs = ca.Function("explicit_rhs", [x_sym, u_sym], [f])
    t = sol.time
    n = sol.nodes
    controls = sol.controls[1:]  # control of interval k-1 -> k is row k
    x = sol.states[0].copy()
    out = [x.copy()]
    steps, ok, msg = 0, True, "ok"
    for k in range(n):
        u = controls[k]
        res = solve_ivp(
            lambda _t, y, u=u: np.asarray(rhs(y, u)).ravel(),
            (t[k], t[k + 1]),
            x,
            method=method,
            jac=lambda _t, y, u=u: np.asarray(jac(y, u)),
            rtol=rtol,
            atol=atol,
        )
        steps += res.t.size - 1
        if not res.success:
            ok, msg = False, f"interval {k}: {res.message}"
            out.extend([np.full(model.nx, np.nan)] * (n - k))
            break
        x = res.y[:, -1]
        out.append(x.copy())
    sim = np.array(out)
    joints = [model.state_names.index(j) for j in model.joint_names]
    diff = np.degrees(sim[:, joints] - sol.states[:, joints])
    per_joint = {name: float(np.sqrt(np.mean(diff[:, i] ** 2))) for i, name in enumerate(model.joint_names)}
    return Verification(
        rms_joint_angle_deg=float(np.sqrt(np.mean(diff**2))),
        max_joint_angle_deg=float(np.max(np.abs(diff))),
        rms_per_joint_deg=per_joint,
        integrator=f"scipy {method} rtol={rtol} atol={atol}",
        steps=steps,
        success=ok,
        message=msg,
        simulated_states=sim,
    )
