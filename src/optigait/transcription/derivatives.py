"""IPOPT's derivatives of a transcription's NLP, differentiated one interval at a time.

Every interval contributes the same function of its own variables z_k = (x_k, x_k+1, u_k, T)
and parameters p_k: its defects, its path constraints and its share of the objective; the
boundary constraint adds one function of (x_0, x_N, T). (Where the scheme leaves the rates out,
z_k also holds the positions of node k-1, which the rates of x_k are differences of.) So the
Lagrangian is

    L = sigma f + lambda' g = sum_k l(z_k, p_k; sigma, lambda_k, mu_k) + lambda_b' b(x_0, x_N, T)

and its Hessian is the sum of the interval Hessians scattered into the NLP's matrix (x_k+1
and T are shared by neighbouring intervals: their entries add up). CasADi's own derivatives
of the expanded NLP come from one colouring of the whole graph, which at 50 intervals takes
5-6 s per new problem; here the interval's derivatives are made once (a few hundred
milliseconds), mapped over the intervals, and placed by constant 0/1 matrices.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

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


def _nonzeros(x: ca.SX) -> ca.SX:
    return ca.vertcat(*x.nonzeros()) if x.nnz() else ca.SX(0, 1)


@dataclass(frozen=True)
class _Pieces:
    """The derivative functions of one interval (or of the boundary), each returning the
    nonzeros of its block, and the blocks' sparsity."""

    hess: ca.Function
    hess_sparsity: ca.Sparsity
    jac: ca.Function
    jac_sparsity: ca.Sparsity
    grad: ca.Function | None = None


def _interval(tr) -> _Pieces:
    """One interval, in the NLP's scaled variables z = (x_k, x_k+1, u_k, T) and parameters p_k:
    gradient of its objective share, Jacobian of its defects and path constraints, Hessian of
    sigma f + lambda' c + mu' h (upper triangle). Where the scheme leaves the rates out, z =
    (positions of node k-1, kept states of x_k and x_k+1, u_k, T): the rates of x_k need the
    positions one node back (of the first interval: the positions before the first node)."""
    # the number of intervals stays a constant: as an input it reorders CasADi's constant
    # folding in the derivatives, and the results change in the last bits
    o, n, nu, nb, ny = tr.ocp, tr.n, tr.ocp.nu, tr.n_before, tr.ny
    n_path = 0 if o.path is None else o.path.size1_out(0)
    z, pk = ca.SX.sym("z", nb + 2 * ny + nu + 1), ca.SX.sym("p", tr._params.shape[0])
    u, duration = z[nb + 2 * ny : nb + 2 * ny + nu], z[-1] * tr._t_scale
    kept_scale = ca.DM(o.x_scale[tr.kept])
    y = ca.horzcat(z[nb : nb + ny] * kept_scale, z[nb + ny : nb + 2 * ny] * kept_scale)
    x = tr.states(z[:nb] * ca.DM(o.x_scale[tr.positions]), y, duration / n)
    xa, xb = x[:, 0], x[:, 1]
    xe = tr.evaluation_state(xa, xb)
    xdot = (xb - xa) / (duration / n)
    cost = _sx(o.stage_cost)
    f = ca.sum1(cost(xe, xdot, u, pk) if cost.n_in() == 4 else cost(xe, u, pk)) / n
    residual = (_sx(o.dynamics)(xe, xdot, u) / ca.DM(o.residual_scale))[tr.residual_rows.tolist()]
    c = ca.vertcat(residual, _sx(o.path)(xe) if n_path else ca.SX(0, 1))
    sigma, lam = ca.SX.sym("sigma"), ca.SX.sym("lam", len(tr.residual_rows) + n_path)
    h = ca.triu(ca.hessian(sigma * f + ca.dot(lam, c), z)[0])
    j = ca.jacobian(c, z)
    return _Pieces(
        ca.Function("hk", [z, pk, sigma, lam], [_nonzeros(h)]), h.sparsity(),
        ca.Function("jk", [z, pk], [_nonzeros(j)]), j.sparsity(),
        ca.Function("gk", [z, pk], [ca.densify(ca.gradient(f, z))]),
    )


def _boundary(tr) -> _Pieces:
    """The boundary constraint on zb = (x_0, x_N, T): Jacobian, Hessian of lambda_b' b. Where
    the scheme leaves the rates out, zb = (positions before the first node, kept states of
    x_0, positions of node N-1, kept states of x_N, T)."""
    o, nb, ny = tr.ocp, tr.n_before, tr.ny
    zb, lam = ca.SX.sym("zb", 2 * (nb + ny) + 1), ca.SX.sym("lam_b", o.boundary.size1_out(0))
    duration = zb[-1] * tr._t_scale
    pos_scale, kept_scale, h = ca.DM(o.x_scale[tr.positions]), ca.DM(o.x_scale[tr.kept]), duration / tr.n
    first = tr.states(zb[:nb] * pos_scale, zb[nb : nb + ny] * kept_scale, h)
    last = tr.states(zb[nb + ny : 2 * nb + ny] * pos_scale, zb[2 * nb + ny : 2 * (nb + ny)] * kept_scale, h)
    b = _sx(o.boundary)(first, last, duration)
    h, j = ca.triu(ca.hessian(ca.dot(lam, b), zb)[0]), ca.jacobian(b, zb)
    return _Pieces(ca.Function("hb", [zb, lam], [_nonzeros(h)]), h.sparsity(), ca.Function("jb", [zb], [_nonzeros(j)]), j.sparsity())


def _scatters(tr, k_: _Pieces, b_: _Pieces) -> tuple[_Scatter, _Scatter, _Scatter]:
    """Where the blocks go: the NLP variables and constraint rows of each interval and of the
    boundary (increasing indices, so an upper triangle stays one)."""
    o, n, nu, nv, nb, ny = tr.ocp, tr.n, tr.ocp.nu, tr.n_variables, tr.n_before, tr.ny
    nyv, ng_b, nr = tr.n_node_variables, o.boundary.size1_out(0), len(tr.residual_rows)
    n_path = 0 if o.path is None else o.path.size1_out(0)

    def node(k: int) -> np.ndarray:
        return nb + k * ny + np.arange(ny)

    def before(k: int) -> np.ndarray:  # the positions one node before node k
        return np.arange(nb) if k == 0 else node(k - 1)[tr._position_rows]

    def columns(k: int) -> np.ndarray:
        return np.concatenate([before(k), node(k), node(k + 1), nyv + k * nu + np.arange(nu), [nv - 1]])

    def rows(k: int) -> np.ndarray:
        return np.concatenate([k * nr + np.arange(nr), n * nr + ng_b + k * n_path + np.arange(n_path)])

    ends = np.concatenate([before(0), node(0), before(n), node(n), [nv - 1]])
    hess = [_block(k_.hess_sparsity, columns(k), columns(k)) for k in range(n)] + [_block(b_.hess_sparsity, ends, ends)]
    jac = [_block(k_.jac_sparsity, rows(k), columns(k)) for k in range(n)] + [_block(b_.jac_sparsity, n * nr + np.arange(ng_b), ends)]
    grad = np.concatenate([columns(k) for k in range(n)])
    ng = n * nr + ng_b + n * n_path
    return (
        _Scatter((nv, nv), np.concatenate([r for r, _ in hess]), np.concatenate([c for _, c in hess])),
        _Scatter((ng, nv), np.concatenate([r for r, _ in jac]), np.concatenate([c for _, c in jac])),
        _Scatter((nv, 1), grad, np.zeros(grad.size, dtype=int)),
    )


def interval_derivatives(tr, evaluate: Callable[[list[ca.Function]], list[ca.Function]] | None = None) -> dict[str, ca.Function]:
    """``grad_f``, ``jac_g`` and ``hess_lag`` for nlpsol, of ``tr.nlp`` (a Transcription).
    ``evaluate`` turns the interval's functions (Hessian, Jacobian, gradient) into ones that
    compute the same values (compiled libraries, say); None keeps them as they are."""
    o, n, nu, nb, ny = tr.ocp, tr.n, tr.ocp.nu, tr.n_before, tr.ny
    nyv, ng_b, nr = tr.n_node_variables, o.boundary.size1_out(0), len(tr.residual_rows)
    n_path = 0 if o.path is None else o.path.size1_out(0)
    k_, b_ = _interval(tr), _boundary(tr)
    if evaluate is not None:
        hess_k, jac_k, grad_k = evaluate([k_.hess, k_.jac, k_.grad])
        k_ = replace(k_, hess=hess_k, jac=jac_k, grad=grad_k)
    hess, jac, grad = _scatters(tr, k_, b_)
    # the NLP's symbols, cut into the intervals' inputs (lam_g: defects, boundary, path)
    w, p = tr.nlp["x"], tr.nlp["p"]
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", tr.lbg.size)
    ys = ca.reshape(w[nb:nyv], ny, n + 1)
    Z = ca.vertcat(ys[:, :-1], ys[:, 1:], ca.reshape(w[nyv : nyv + n * nu], nu, n), ca.repmat(w[-1], 1, n))
    Zb = ca.vertcat(ys[:, 0], ys[:, -1], w[-1])
    if nb:  # the positions one node back: before the first node, then nodes 0 .. N-2
        back = ca.horzcat(w[:nb], ys[tr._position_rows, : n - 1])
        Z = ca.vertcat(back, Z)
        Zb = ca.vertcat(w[:nb], ys[:, 0], ys[tr._position_rows, n - 1], ys[:, -1], w[-1])
    P = ca.reshape(p, tr._params.shape[0], n)
    LAM = ca.vertcat(ca.reshape(lam_g[: n * nr], nr, n), ca.reshape(lam_g[n * nr + ng_b :], n_path, n))
    LAMB = lam_g[n * nr : n * nr + ng_b]
    h_nz = ca.vertcat(ca.vec(k_.hess.map(n)(Z, P, ca.repmat(lam_f, 1, n), LAM)), b_.hess(Zb, LAMB))
    j_nz = ca.vertcat(ca.vec(k_.jac.map(n)(Z, P)), b_.jac(Zb))
    g_nz = ca.vec(k_.grad.map(n)(Z, P))
    return {
        "grad_f": ca.Function("nlp_grad_f", [w, p], [tr.nlp["f"], grad.place(g_nz, dense=True)], ["x", "p"], ["f", "grad_f_x"]),
        "jac_g": ca.Function("nlp_jac_g", [w, p], [tr.nlp["g"], jac.place(j_nz)], ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function(
            "nlp_hess_l", [w, p, lam_f, lam_g], [hess.place(h_nz)], ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"]
        ),
    }
