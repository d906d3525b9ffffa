"""IPOPT's derivatives of a transcription's NLP, differentiated one interval at a time.

Every interval contributes the same function of its own variables z_k = (x_k, x_k+1, u_k, T)
and parameters p_k: its defects, its path constraints and its share of the objective; the
boundary constraint adds one function of (x_0, x_N, T). So the Lagrangian is

    L = sigma f + lambda' g = sum_k l(z_k, p_k; sigma, lambda_k, mu_k) + lambda_b' b(x_0, x_N, T)

and its Hessian is the sum of the interval Hessians scattered into the NLP's matrix (x_k+1
and T are shared by neighbouring intervals: their entries add up). CasADi's own derivatives
of the expanded NLP come from one colouring of the whole graph, which at 50 intervals takes
5-6 s per new problem; here the interval's derivatives are made once (a few hundred
milliseconds), mapped over the intervals, and placed by constant 0/1 matrices.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np


def _sx(f: ca.Function) -> ca.Function:
    return f if f.is_a("SXFunction") else f.expand()


@dataclass(frozen=True)
class _Scatter:
    """Where the nonzeros of stacked blocks go in one sparse matrix of the NLP: triplets
    (row, column) in the order of the stacked nonzeros; entries given twice add up."""

    shape: tuple[int, int]
    rows: np.ndarray
    cols: np.ndarray

    def place(self, nonzeros: ca.MX, dense: bool = False) -> ca.MX:
        key = self.cols * self.shape[0] + self.rows  # column-major, as CasADi stores nonzeros
        unique, where = np.unique(key, return_inverse=True)
        n = len(self.rows)
        gather = ca.DM(ca.Sparsity.triplet(len(unique), n, where.tolist(), list(range(n))), 1.0)
        values = ca.mtimes(gather, nonzeros)
        sparsity = ca.Sparsity.triplet(*self.shape, (unique % self.shape[0]).tolist(), (unique // self.shape[0]).tolist())
        placed = ca.sparsity_cast(ca.densify(values), sparsity)
        return ca.densify(placed) if dense else placed


def _block(sparsity: ca.Sparsity, row_index: np.ndarray, col_index: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r, c = sparsity.get_triplet()
    return row_index[np.asarray(r, dtype=int)], col_index[np.asarray(c, dtype=int)]


def interval_derivatives(tr) -> dict[str, ca.Function]:
    """``grad_f``, ``jac_g`` and ``hess_lag`` for nlpsol, of ``tr.nlp`` (a Transcription)."""
    o, n = tr.ocp, tr.n
    nx, nu, nv = o.nx, o.nu, tr.n_variables
    n_par = tr._params.shape[0]
    nxv = (n + 1) * nx
    n_path = 0 if o.path is None else o.path.size1_out(0)
    nb = o.boundary.size1_out(0)

    # one interval, in the NLP's scaled variables
    z = ca.SX.sym("z", 2 * nx + nu + 1)
    pk = ca.SX.sym("p", n_par)
    xa, xb = z[:nx] * ca.DM(o.x_scale), z[nx : 2 * nx] * ca.DM(o.x_scale)
    u, duration = z[2 * nx : 2 * nx + nu], z[-1] * tr._t_scale
    xe = tr.evaluation_state(xa, xb)
    xdot = (xb - xa) / (duration / n)
    cost = _sx(o.stage_cost)
    terms = cost(xe, xdot, u, pk) if cost.n_in() == 4 else cost(xe, u, pk)
    f = ca.sum1(terms) / n
    c = _sx(o.dynamics)(xe, xdot, u) / ca.DM(o.residual_scale)
    c_path = _sx(o.path)(xe) if n_path else ca.SX(0, 1)
    sigma, lam, mu = ca.SX.sym("sigma"), ca.SX.sym("lam", nx), ca.SX.sym("mu", n_path)
    h_int = ca.triu(ca.hessian(sigma * f + ca.dot(lam, c) + ca.dot(mu, c_path), z)[0])
    j_int = ca.jacobian(ca.vertcat(c, c_path), z)
    g_int = ca.gradient(f, z)
    hk = ca.Function("hk", [z, pk, sigma, lam, mu], [ca.vertcat(*h_int.nonzeros()) if h_int.nnz() else ca.SX(0, 1)])
    jk = ca.Function("jk", [z, pk], [ca.vertcat(*j_int.nonzeros())])
    gk = ca.Function("gk", [z, pk], [ca.densify(g_int)])

    # the boundary, on (x_0, x_N, T)
    zb = ca.SX.sym("zb", 2 * nx + 1)
    lam_b = ca.SX.sym("lam_b", nb)
    b = _sx(o.boundary)(zb[:nx] * ca.DM(o.x_scale), zb[nx : 2 * nx] * ca.DM(o.x_scale), zb[-1] * tr._t_scale)
    h_b = ca.triu(ca.hessian(ca.dot(lam_b, b), zb)[0])
    j_b = ca.jacobian(b, zb)
    hb = ca.Function("hb", [zb, lam_b], [ca.vertcat(*h_b.nonzeros()) if h_b.nnz() else ca.SX(0, 1)])
    jb = ca.Function("jb", [zb], [ca.vertcat(*j_b.nonzeros()) if j_b.nnz() else ca.SX(0, 1)])

    # which NLP variables and constraint rows each block belongs to (increasing indices)
    def columns(k: int) -> np.ndarray:
        return np.concatenate([np.arange(k * nx, (k + 2) * nx), nxv + k * nu + np.arange(nu), [nv - 1]])

    boundary_cols = np.concatenate([np.arange(nx), n * nx + np.arange(nx), [nv - 1]])

    def constraint_rows(k: int) -> np.ndarray:
        return np.concatenate([k * nx + np.arange(nx), n * nx + nb + k * n_path + np.arange(n_path)])

    h_rows, h_cols, j_rows, j_cols, g_rows = [], [], [], [], []
    for k in range(n):
        r, cc = _block(h_int.sparsity(), columns(k), columns(k))
        h_rows.append(r), h_cols.append(cc)
        r, cc = _block(j_int.sparsity(), constraint_rows(k), columns(k))
        j_rows.append(r), j_cols.append(cc)
        g_rows.append(columns(k))
    r, cc = _block(h_b.sparsity(), boundary_cols, boundary_cols)
    h_rows.append(r), h_cols.append(cc)
    r, cc = _block(j_b.sparsity(), n * nx + np.arange(nb), boundary_cols)
    j_rows.append(r), j_cols.append(cc)
    ng = n * nx + nb + n * n_path
    hess = _Scatter((nv, nv), np.concatenate(h_rows), np.concatenate(h_cols))
    jac = _Scatter((ng, nv), np.concatenate(j_rows), np.concatenate(j_cols))
    grad = _Scatter((nv, 1), np.concatenate(g_rows), np.zeros(n * len(columns(0)), dtype=int))

    # the NLP's symbols, cut into the intervals' inputs
    w, p = tr.nlp["x"], tr.nlp["p"]
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", ng)
    xs = ca.reshape(w[:nxv], nx, n + 1)
    Z = ca.vertcat(xs[:, :-1], xs[:, 1:], ca.reshape(w[nxv : nxv + n * nu], nu, n), ca.repmat(w[-1], 1, n))
    P = ca.reshape(p, n_par, n)
    Zb = ca.vertcat(xs[:, 0], xs[:, -1], w[-1])
    LAM = ca.reshape(lam_g[: n * nx], nx, n)
    MU = ca.reshape(lam_g[n * nx + nb :], n_path, n)
    LAMB = lam_g[n * nx : n * nx + nb]
    f_nlp, g_nlp = tr.nlp["f"], tr.nlp["g"]

    h_nz = ca.vertcat(ca.vec(hk.map(n)(Z, P, ca.repmat(lam_f, 1, n), LAM, MU)), hb(Zb, LAMB))
    j_nz = ca.vertcat(ca.vec(jk.map(n)(Z, P)), jb(Zb))
    g_nz = ca.vec(gk.map(n)(Z, P))
    return {
        "grad_f": ca.Function("nlp_grad_f", [w, p], [f_nlp, grad.place(g_nz, dense=True)], ["x", "p"], ["f", "grad_f_x"]),
        "jac_g": ca.Function("nlp_jac_g", [w, p], [g_nlp, jac.place(j_nz)], ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function(
            "nlp_hess_l", [w, p, lam_f, lam_g], [hess.place(h_nz)], ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"]
        ),
    }
