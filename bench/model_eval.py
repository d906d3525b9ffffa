"""Benchmark: cost of one evaluation of the implicit residual and of its sparse Jacobian.

Prints, for CasADi's virtual machine (what nlpsol uses without code generation):
  * per call from Python (includes Python/CasADi call overhead), median of many calls;
  * per evaluation inside a mapped Function of 1000 evaluations (the overhead amortised,
    which is what a collocation NLP sees);
and the Jacobian's non-zero count. Run: .venv/bin/python bench/model_eval.py
"""

from __future__ import annotations

import statistics
import time

import casadi as ca
import numpy as np

from optigait.model import Model


def median_us(fun, repeat: int, inner: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(inner):
            fun()
        times.append((time.perf_counter() - t0) / inner)
    return statistics.median(times) * 1e6


def main() -> None:
    t0 = time.perf_counter()
    model = Model()
    build = time.perf_counter() - t0
    f = model.implicit
    x = ca.SX.sym("x", model.nx)
    xd = ca.SX.sym("xd", model.nx)
    u = ca.SX.sym("u", model.nu)
    z = ca.vertcat(x, xd, u)
    jac = ca.Function("residual_jacobian", [z], [ca.jacobian(f(x, xd, u), z)])
    nnz = jac.sparsity_out(0).nnz()
    rng = np.random.default_rng(0)
    x0 = np.concatenate([[0, 0.92, 0], rng.uniform(-0.3, 0.3, 6), rng.uniform(-1, 1, 9), np.ones(16), 0.2 * np.ones(16)])
    xd0 = rng.uniform(-1, 1, model.nx)
    u0 = rng.uniform(0, 1, model.nu)
    z0 = np.concatenate([x0, xd0, u0])

    res_call = median_us(lambda: f(x0, xd0, u0), repeat=21, inner=2000)
    jac_call = median_us(lambda: jac(z0), repeat=21, inner=500)

    n = 1000
    fmap = f.map(n)
    jmap = jac.map(n)
    X, XD, U, Z = (np.tile(v[:, None], (1, n)) for v in (x0, xd0, u0, z0))
    res_map = median_us(lambda: fmap(X, XD, U), repeat=11, inner=5) / n
    jac_map = median_us(lambda: jmap(Z), repeat=11, inner=3) / n

    print(f"model build: {build * 1e3:.0f} ms; residual {f.n_instructions()} instructions, Jacobian {jac.n_instructions()} instructions")
    print(f"Jacobian of the residual w.r.t. (x, xdot, u): {jac.size1_out(0)} x {jac.size2_out(0)}, {nnz} non-zeros "
          f"({100.0 * nnz / (jac.size1_out(0) * jac.size2_out(0)):.1f} % dense)")
    print(f"residual evaluation:  {res_map:7.2f} us per evaluation (mapped x{n}),  {res_call:7.2f} us per Python call")
    print(f"sparse Jacobian:      {jac_map:7.2f} us per evaluation (mapped x{n}),  {jac_call:7.2f} us per Python call")


if __name__ == "__main__":
    from record import recorded

    with recorded("model-eval"):
        main()
