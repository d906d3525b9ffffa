"""The minimum-effort double integrator as an OCP with a known optimum (see test_analytic):
small enough to solve in a fraction of a second wherever a real IPOPT run is needed."""

import casadi as ca
import numpy as np

from optigait.transcription import OCP


def double_integrator(duration=1.0) -> OCP:
    x = ca.SX.sym("x", 2)
    xd = ca.SX.sym("xd", 2)
    u = ca.SX.sym("u", 1)
    p = ca.SX.sym("p", 0)
    x0 = ca.SX.sym("x0", 2)
    x1 = ca.SX.sym("x1", 2)
    t = ca.SX.sym("T")
    return OCP(
        nx=2,
        nu=1,
        dynamics=ca.Function("f", [x, xd, u], [ca.vertcat(xd[0] - x[1], xd[1] - u)]),
        stage_cost=ca.Function("L", [x, u, p], [u**2]),
        cost_names=("effort",),
        boundary=ca.Function("b", [x0, x1, t], [ca.vertcat(x0, x1 - ca.DM([1.0, 0.0]))]),
        boundary_lb=np.zeros(4),
        boundary_ub=np.zeros(4),
        x_lb=-10 * np.ones(2),
        x_ub=10 * np.ones(2),
        u_lb=-100 * np.ones(1),
        u_ub=100 * np.ones(1),
        duration_lb=duration,
        duration_ub=duration,
        x_scale=np.ones(2),
        residual_scale=np.ones(2),
    )
