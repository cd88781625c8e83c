"""Newton's method on the shooting conditions, compiled from the guess to the result in one
call (``newton``), with its Python twin step by step (``newton_python``, the reference its
tests compare with), and the O(K) block solver of the cyclic block-bidiagonal system
(``solve_cyclic``, Householder elimination), and single shooting with the Floquet values
of its result in one call (``single_orbit``, ``floquet_values``).  One module that reads
best whole: the one compiled path from a guess to an orbit's values, each part called
only from the others here or from the atlas's walk, which runs the same path.
"""

import math
import sys
from dataclasses import dataclass

import numba
import numpy as np

from ..integrate import (
    I_LOGDET,
    I_MEAN,
    I_X,
    MONODROMY,
    N_ERR_MONODROMY,
    N_VAR,
    QUADRATURES,
    STATUS_MESSAGES,
    SUCCESS,
    integrate_level,
)
from .segments import (
    DECAY_TARGET,
    FRACTION,
    GROWTH_TARGET,
    LOOSEST_RTOL,
    SINGLE,
    IntegrationError,
    Mesh,
    Segments,
    corner,
    evaluate,
    node_times,
    noise_floor,
    residual,
)

#: the smallest normal float (floquet.LogMonodromy.product)
FLOAT_MIN = sys.float_info.min
#: shooting.strain's weight of a log decay
DECAY_WEIGHT = math.log(GROWTH_TARGET) / math.log(DECAY_TARGET)


@numba.njit(cache=True)
def _householder_two_columns(W):
    """Reduce the first two columns of W (4 x m) to upper triangular form in place by
    two Householder reflections applied to all of its columns.  Returns False when a
    column is zero (singular system)."""
    rows, cols = W.shape
    for j in range(2):
        nrm = 0.0
        for i in range(j, rows):
            nrm += W[i, j] * W[i, j]
        nrm = math.sqrt(nrm)
        if nrm == 0.0:
            return False
        alpha = -nrm if W[j, j] >= 0 else nrm
        v = np.zeros(rows)
        v[j] = W[j, j] - alpha
        for i in range(j + 1, rows):
            v[i] = W[i, j]
        vv = 0.0
        for i in range(j, rows):
            vv += v[i] * v[i]
        if vv == 0.0:
            continue
        for c in range(cols):
            d = 0.0
            for i in range(j, rows):
                d += v[i] * W[i, c]
            f = 2.0 * d / vv
            for i in range(j, rows):
                W[i, c] -= f * v[i]
    return True


@numba.njit(cache=True)
def _solve2(A, b):
    det = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
    out = np.empty(2)
    out[0] = (A[1, 1] * b[0] - A[0, 1] * b[1]) / det
    out[1] = (A[0, 0] * b[1] - A[1, 0] * b[0]) / det
    return out


@numba.njit(cache=True)
def _mul2(A, x0, x1):
    """A @ (x0, x1) for a 2 x 2 A."""
    return A[0, 0] * x0 + A[0, 1] * x1, A[1, 0] * x0 + A[1, 1] * x1


@numba.njit(cache=True)
def solve_cyclic(M, c, b):
    """Solve the multiple-shooting system in O(K): M_k d_k - d_{k+1} = b_k (k < K-1),
    M_{K-1} d_{K-1} + c d_0 = b_{K-1}; M is (K, 2, 2), b is (2K,).  Each step takes
    the row block of column k and the running last row block and eliminates column k by
    Householder reflections (no pivoting needed, no growth).  Returns (d, ok).
    (Element loops rather than slice copies and matrix products: nothing of numpy's
    shape checks and BLAS to compile.)"""
    K = M.shape[0]
    d = np.zeros(2 * K)
    A = np.empty((2, 2))
    if K == 1:
        for i in range(2):
            for j in range(2):
                A[i, j] = M[0, i, j]
        A[0, 0] += c
        A[1, 1] += c
        det = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
        scale = abs(A[0, 0]) + abs(A[0, 1]) + abs(A[1, 0]) + abs(A[1, 1])
        if scale == 0.0 or abs(det) <= 1e-300 * scale * scale:
            return d, False
        sol = _solve2(A, b)
        d[0], d[1] = sol[0], sol[1]
        return d, True
    # saved upper rows: R_k (2x2), U1_k (col k+1), U2_k (col K-1), rho_k
    R = np.zeros((K - 1, 2, 2))
    U1 = np.zeros((K - 1, 2, 2))
    U2 = np.zeros((K - 1, 2, 2))
    rho = np.zeros((K - 1, 2))
    # the running last row block: B on column k, L on column K-1, beta
    B = np.zeros((2, 2))
    B[0, 0] = c
    B[1, 1] = c
    L = np.empty((2, 2))
    for i in range(2):
        for j in range(2):
            L[i, j] = M[K - 1, i, j]
    beta = np.empty(2)
    beta[0], beta[1] = b[2 * K - 2], b[2 * K - 1]
    W = np.zeros((4, 7))
    for k in range(K - 1):
        for i in range(4):
            for j in range(7):
                W[i, j] = 0.0
        for i in range(2):
            for j in range(2):
                W[i, j] = M[k, i, j]
                W[2 + i, j] = B[i, j]
                W[2 + i, 4 + j] = L[i, j]
            W[i, 6] = b[2 * k + i]
            W[2 + i, 6] = beta[i]
        W[0, 2] = -1.0
        W[1, 3] = -1.0
        if not _householder_two_columns(W):
            return d, False
        for i in range(2):
            for j in range(2):
                R[k, i, j] = W[i, j]
                U1[k, i, j] = W[i, 2 + j]
                U2[k, i, j] = W[i, 4 + j]
                B[i, j] = W[2 + i, 2 + j]
                L[i, j] = W[2 + i, 4 + j]
            rho[k, i] = W[i, 6]
            beta[i] = W[2 + i, 6]
    # the last row block acts on d_{K-1} through both of its columns
    for i in range(2):
        for j in range(2):
            A[i, j] = B[i, j] + L[i, j]
    det = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
    scale = abs(A[0, 0]) + abs(A[0, 1]) + abs(A[1, 0]) + abs(A[1, 1])
    if scale == 0.0 or abs(det) <= 1e-300 * scale * scale:
        return d, False
    last = _solve2(A, beta)
    d[2 * K - 2], d[2 * K - 1] = last[0], last[1]
    n0, n1 = last[0], last[1]
    for k in range(K - 2, -1, -1):
        u0, u1 = _mul2(U2[k], last[0], last[1])
        v0, v1 = _mul2(U1[k], n0, n1)  # at k = K-2 the next node is the last one
        r0 = rho[k, 0] - u0 - v0
        r1 = rho[k, 1] - u1 - v1
        if R[k, 0, 0] == 0.0 or R[k, 1, 1] == 0.0:
            return d, False
        x1 = r1 / R[k, 1, 1]
        x0 = (r0 - R[k, 0, 1] * x1) / R[k, 0, 0]
        d[2 * k] = x0
        d[2 * k + 1] = x1
        n0, n1 = x0, x1
    return d, True


@dataclass
class ShootingResult:
    nodes: np.ndarray
    mesh: Mesh
    segments: Segments  # at the final integration tolerance
    residual: float  # max |r_k|
    iterations: int
    converged: bool
    message: str
    nfev: int
    noise_floor: float = math.nan  # at the final nodes (``noise_floor``)
    #: the integration's rtol, atol and max_steps (for evaluations at the final nodes)
    integration: dict | None = None


#: the residual aimed at by default, where the noise floor is lower
DEFAULT_TOL = 1e-10


#: Newton outcomes of the compiled iteration
_CONVERGED, _MAX_ITER, _SINGULAR, _STALLED, _FAILED = 0, 1, 2, 3, 4


@numba.njit(cache=True, error_model="numpy")
def _flow_nodes(nodes, t, beta, gamma, omega, rtol, atol, max_steps, ends, jacs, logdets, quad):
    """The flow over every segment into ends, jacs, logdets: the state, the monodromy and
    int tr J (error norm over the state and the monodromy), with x and the means where
    ``quad`` (the same steps: quadratures are not in the norm).  Returns (status,
    failing segment, nfev, x, int theta, int phi), the sums nan without ``quad``."""
    K = nodes.shape[0]
    level = QUADRATURES if quad else MONODROMY
    n_err = N_ERR_MONODROMY + 0 * K  # not literal constants (integrate.derivative)
    y0 = np.zeros(11)
    none_t, none_rows = np.empty(0), np.empty((0, N_VAR))
    nfev = 0
    x = ith = iph = 0.0 if quad else math.nan
    for k in range(K):
        for i in range(11):
            y0[i] = 0.0
        y0[0], y0[1], y0[2], y0[5] = nodes[k, 0], nodes[k, 1], 1.0, 1.0
        y, status, _, _, nf = integrate_level(
            y0,
            t[k],
            t[k + 1],
            beta,
            gamma,
            omega,
            level,
            n_err,
            rtol,
            atol,
            max_steps,
            none_t,
            none_rows,
        )
        if status != SUCCESS:
            return status, k, nfev, x, ith, iph
        nfev += nf
        ends[k, 0], ends[k, 1] = y[0], y[1]
        jacs[k, 0, 0], jacs[k, 0, 1], jacs[k, 1, 0], jacs[k, 1, 1] = y[2], y[3], y[4], y[5]
        logdets[k] = y[I_LOGDET]
        if quad:
            x += y[I_X]
            ith += y[I_MEAN]
            iph += y[I_MEAN + 1]
    return SUCCESS, -1, nfev, x, ith, iph


@numba.njit(cache=True, error_model="numpy")
def _residual_into(ends, nodes, symmetric, center, r):
    """r = the shooting conditions; returns max |r| (nan if any entry is nan)."""
    K = nodes.shape[0]
    for k in range(K - 1):
        r[2 * k] = ends[k, 0] - nodes[k + 1, 0]
        r[2 * k + 1] = ends[k, 1] - nodes[k + 1, 1]
    if symmetric:
        r[2 * K - 2] = ends[K - 1, 0] - (2.0 * center - nodes[0, 0])
        r[2 * K - 1] = ends[K - 1, 1] + nodes[0, 1]
    else:
        r[2 * K - 2] = ends[K - 1, 0] - nodes[0, 0]
        r[2 * K - 1] = ends[K - 1, 1] - nodes[0, 1]
    m = 0.0
    for i in range(2 * K):
        a = abs(r[i])
        if a != a:
            return math.nan
        if a > m:
            m = a
    return m


@numba.njit(cache=True, error_model="numpy")
def _noise_floor_of(jacs, nodes, rtol, atol):
    """``noise_floor`` on arrays."""
    K = nodes.shape[0]
    zmax = 0.0
    for k in range(K):
        for j in range(2):
            a = abs(nodes[k, j])
            if a != a:
                zmax = math.nan
                break
            if a > zmax:
                zmax = a
    g = 0.0
    for k in range(K):
        nrm = math.sqrt(
            jacs[k, 0, 0] ** 2 + jacs[k, 0, 1] ** 2 + jacs[k, 1, 0] ** 2 + jacs[k, 1, 1] ** 2
        )
        if nrm != nrm:
            g = math.nan
            break
        if nrm > g:
            g = nrm
    growth = 1.0 if not g > 1.0 else g  # max(1.0, nan) is 1.0, as in Python
    return (rtol * (1.0 + zmax) + atol) * growth


@numba.njit(cache=True, error_model="numpy")
def _newton_kernel(
    nodes0, t, symmetric, center, beta, gamma, omega, tol, max_iter, rtol, atol, max_steps
):
    """``newton`` compiled end to end (tol nan: the default test).  Returns (outcome,
    integration status, failing segment, nodes, ends, jacs, logdets, |r|, iterations,
    nfev, noise floor, x, int theta, int phi)."""
    K = nodes0.shape[0]
    c = 1.0 if symmetric else -1.0
    nodes = nodes0.copy()
    z_try = nodes0.copy()
    ends, jacs, logdets = np.empty((K, 2)), np.empty((K, 2, 2)), np.empty(K)
    ends_t, jacs_t, logdets_t = np.empty((K, 2)), np.empty((K, 2, 2)), np.empty(K)
    r, r_t, b = np.empty(2 * K), np.empty(2 * K), np.empty(2 * K)
    has_tol = not math.isnan(tol)
    always = has_tol or not has_tol  # noqa: SIM221 True, not a literal (integrate.derivative)
    tol_ls = tol if has_tol else 0.0
    nfev = 0
    it = 0
    x_t = ith_t = iph_t = math.nan
    floor = math.nan
    acc = LOOSEST_RTOL
    st, kf, nf, x, ith, iph = _flow_nodes(
        nodes,
        t,
        beta,
        gamma,
        omega,
        acc,
        atol * acc / rtol,
        max_steps,
        ends,
        jacs,
        logdets,
        acc <= rtol,
    )
    nfev += nf
    if st != SUCCESS:
        return (
            _FAILED,
            st,
            kf,
            nodes,
            ends,
            jacs,
            logdets,
            math.nan,
            it,
            nfev,
            floor,
            math.nan,
            math.nan,
            math.nan,
        )
    norm = _residual_into(ends, nodes, symmetric, center, r)
    outcome = _CONVERGED
    while True:
        floor = _noise_floor_of(jacs, nodes, rtol, atol)
        if norm <= (tol if has_tol else max(DEFAULT_TOL, floor)):
            if acc <= rtol:
                outcome = _CONVERGED
                break
            acc = rtol  # confirm at the final tolerance
            st, kf, nf, x, ith, iph = _flow_nodes(
                nodes,
                t,
                beta,
                gamma,
                omega,
                acc,
                atol * acc / rtol,
                max_steps,
                ends,
                jacs,
                logdets,
                always,
            )
            nfev += nf
            if st != SUCCESS:
                return (
                    _FAILED,
                    st,
                    kf,
                    nodes,
                    ends,
                    jacs,
                    logdets,
                    norm,
                    it,
                    nfev,
                    floor,
                    x,
                    ith,
                    iph,
                )
            norm = _residual_into(ends, nodes, symmetric, center, r)
            continue
        if it >= max_iter:
            outcome = _MAX_ITER
            break
        it += 1
        for i in range(2 * K):
            b[i] = -r[i]
        dz, ok = solve_cyclic(jacs, c, b)
        finite = True
        for i in range(2 * K):
            if not math.isfinite(dz[i]):
                finite = False
        if not ok or not finite:
            outcome = _SINGULAR
            break
        acc_now = acc
        acc = min(LOOSEST_RTOL, max(rtol, 1e-3 * norm))
        lam = 1.0
        n_try = math.inf
        while True:
            for k in range(K):
                z_try[k, 0] = nodes[k, 0] + lam * dz[2 * k]
                z_try[k, 1] = nodes[k, 1] + lam * dz[2 * k + 1]
            st, kf, nf, x_t, ith_t, iph_t = _flow_nodes(
                z_try,
                t,
                beta,
                gamma,
                omega,
                acc,
                atol * acc / rtol,
                max_steps,
                ends_t,
                jacs_t,
                logdets_t,
                acc <= rtol,
            )
            if st == SUCCESS:
                nfev += nf
                n_try = _residual_into(ends_t, z_try, symmetric, center, r_t)
            else:
                n_try = math.inf
            if n_try < (1 - 1e-4 * lam) * norm or n_try <= tol_ls:
                break
            lam *= 0.5
            if lam < 1e-4:
                break
        if lam < 1e-4:
            if acc_now > rtol:  # the step came from a loose evaluation: redo it
                acc = rtol
                st, kf, nf, x, ith, iph = _flow_nodes(
                    nodes,
                    t,
                    beta,
                    gamma,
                    omega,
                    acc,
                    atol * acc / rtol,
                    max_steps,
                    ends,
                    jacs,
                    logdets,
                    always,
                )
                nfev += nf
                if st != SUCCESS:
                    return (
                        _FAILED,
                        st,
                        kf,
                        nodes,
                        ends,
                        jacs,
                        logdets,
                        norm,
                        it,
                        nfev,
                        floor,
                        math.nan,
                        math.nan,
                        math.nan,
                    )
                norm = _residual_into(ends, nodes, symmetric, center, r)
                continue
            outcome = _STALLED
            break
        nodes, z_try = z_try, nodes
        ends, ends_t = ends_t, ends
        jacs, jacs_t = jacs_t, jacs
        logdets, logdets_t = logdets_t, logdets
        r, r_t = r_t, r
        x, ith, iph = x_t, ith_t, iph_t
        norm = n_try
    if math.isnan(x):  # not converged, the last evaluation a loose one: x at its nodes
        _, _, nf, x, ith, iph = _flow_nodes(
            nodes,
            t,
            beta,
            gamma,
            omega,
            acc,
            atol * acc / rtol,
            max_steps,
            ends_t,
            jacs_t,
            logdets_t,
            always,
        )
        nfev += nf
    return (outcome, SUCCESS, -1, nodes, ends, jacs, logdets, norm, it, nfev, floor, x, ith, iph)


@numba.njit(cache=True, error_model="numpy")
def _exp(x):
    """floquet._exp: exp, inf beyond the float range."""
    return x if x != x else (math.exp(x) if x < 709.0 else math.inf)


@numba.njit(cache=True, error_model="numpy")
def _normalised(a, b, c, d):
    """(a, b, c, d) / their norm and its log (floquet.LogMonodromy.product's step); nan
    where the norm is not a normal float."""
    big = max(abs(a), abs(b), abs(c), abs(d))  # scaled, as math.hypot: no underflow
    nrm = (
        big * math.sqrt((a / big) ** 2 + (b / big) ** 2 + (c / big) ** 2 + (d / big) ** 2)
        if 0.0 < big < math.inf
        else big
    )
    if not (FLOAT_MIN < nrm < math.inf):
        return math.nan, math.nan, math.nan, math.nan, math.nan
    return a / nrm, b / nrm, c / nrm, d / nrm, math.log(nrm)


@numba.njit(cache=True, error_model="numpy")
def floquet_values(jac, logdet, symmetric):
    """floquet.py's multipliers of a single-shooting result, compiled: M = M_half^2 for
    symmetric shooting (dS = -I), M = jac for full-period shooting, in log form
    (M = e^s P, ||P||_F = 1, normalised as the product is formed; det M from Liouville,
    L = int tr J dt).  Returns (log1, log2, multiplier 1 (re, im), multiplier 2 (re, im),
    s, P (4 entries, row-major)); the logs are nan where M is not representable, and
    -inf where P is nilpotent to working accuracy (``floquet.multipliers``)."""
    nan = math.nan
    p00, p01, p10, p11, s = _normalised(jac[0, 0], jac[0, 1], jac[1, 0], jac[1, 1])
    L = logdet
    if symmetric:  # LogMonodromy.squared: product (P, P)
        a, b, c, d, s1 = _normalised(p00, p01, p10, p11)
        p00, p01, p10, p11, s2 = _normalised(
            p00 * a + p01 * c, p00 * b + p01 * d, p10 * a + p11 * c, p10 * b + p11 * d
        )
        s, L = s1 + s2 + 2 * s, 2 * logdet
    if not (math.isfinite(s) and math.isfinite(L)):
        return nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan
    tr = p00 + p11
    disc = tr * tr - 4 * _exp(L - 2 * s)
    if disc >= 0:
        mu1 = 0.5 * (tr + math.copysign(math.sqrt(disc), tr))
        if mu1 == 0.0:
            return (-math.inf, -math.inf, 0.0, 0.0, 0.0, 0.0, s, p00, p01, p10, p11)
        log1 = s + math.log(abs(mu1))
        log2 = L - log1
        v1 = math.copysign(nan if log1 < -708.0 else _exp(log1), mu1)
        v2 = math.copysign(1.0, mu1) * (nan if log2 < -708.0 else _exp(log2))
        return log1, log2, v1, 0.0, v2, 0.0, s, p00, p01, p10, p11
    angle = math.atan2(math.sqrt(-disc), tr)
    r = nan if L / 2 < -708.0 else _exp(L / 2)
    return (
        L / 2,
        L / 2,
        r * math.cos(angle),
        r * math.sin(angle),
        r * math.cos(angle),
        -(r * math.sin(angle)),
        s,
        p00,
        p01,
        p10,
        p11,
    )


#: the entries of ``_single_orbit``'s flat output
(
    O_OUTCOME,
    O_STATUS,
    O_ITERATIONS,
    O_NFEV,
    O_NORM,
    O_FLOOR,
    O_X,
    O_INT_THETA,
    O_INT_PHI,
    O_Z,
    O_END,
    O_JAC,
    O_LOGDET,
    O_STRAIN,
    O_LOG,
    O_VALUES,
    O_MONODROMY,
    O_OFFSET,
    N_OUT,
) = (0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 13, 17, 18, 19, 21, 25, 29, 30)


@numba.njit(cache=True, error_model="numpy")
def _single_orbit(
    z0, t1, symmetric, center, beta, gamma, omega, tol, max_iter, rtol, atol, max_steps
):
    """``_newton_kernel`` on one segment [0, t1] from z0, and what a single-shooting orbit
    takes from its result, in one flat array (the O_* entries): the outcome, the
    final node, end, monodromy and int tr J, the noise floor, x and the means, the
    segment's strain (``shooting.strain``) and, where converged, ``floquet_values`` (the
    monodromy M = e^s P as its entries, inf where they overflow, as
    ``LogMonodromy.matrix``) and max |J^-1 r| (``orbits._floquet_error``'s offset)."""
    nodes = np.empty((1, 2))
    nodes[0, 0], nodes[0, 1] = z0[0], z0[1]
    t = np.empty(2)
    t[0], t[1] = 0.0, t1
    (outcome, status, _, z, ends, jacs, logdets, norm, it, nfev, floor, x, ith, iph) = (
        _newton_kernel(
            nodes, t, symmetric, center, beta, gamma, omega, tol, max_iter, rtol, atol, max_steps
        )
    )
    out = np.full(N_OUT, math.nan)
    out[O_OUTCOME], out[O_STATUS], out[O_ITERATIONS], out[O_NFEV] = outcome, status, it, nfev
    if outcome == _FAILED:
        return out
    out[O_NORM], out[O_FLOOR], out[O_X], out[O_INT_THETA], out[O_INT_PHI] = (
        norm,
        floor,
        x,
        ith,
        iph,
    )
    out[O_Z], out[O_Z + 1], out[O_END], out[O_END + 1] = z[0, 0], z[0, 1], ends[0, 0], ends[0, 1]
    for i in range(4):
        out[O_JAC + i] = jacs[0, i // 2, i % 2]
    out[O_LOGDET] = logdets[0]
    n = math.sqrt(jacs[0, 0, 0] ** 2 + jacs[0, 0, 1] ** 2 + jacs[0, 1, 0] ** 2 + jacs[0, 1, 1] ** 2)
    g = n if n != n else (math.log(n) if n > 0.0 else -math.inf)
    out[O_STRAIN] = 0.0 if g != g else (g if g >= 0 else g * DECAY_WEIGHT)
    if outcome != _CONVERGED:
        return out
    v = floquet_values(jacs[0], logdets[0], symmetric)
    for i in range(6):
        out[O_LOG + i] = v[i]
    e = _exp(v[6])
    for i in range(4):
        out[O_MONODROMY + i] = v[7 + i] * e
    r = np.empty(2)
    _residual_into(ends, z, symmetric, center, r)
    delta, ok = solve_cyclic(jacs, 1.0 if symmetric else -1.0, r)
    out[O_OFFSET] = max(abs(delta[0]), abs(delta[1])) if ok else math.inf
    return out


def single_orbit(
    params, z0, kind, center, tol=None, max_iter=30, rtol=1e-11, atol=1e-13, max_steps=200_000
):
    """``newton`` on one segment (single shooting) from z0, with the Floquet values of its
    result, in one compiled call: (ShootingResult, its strain (``Segments.strain``),
    floquet) where floquet is None unless converged, else (multipliers, log moduli,
    monodromy, max |J^-1 r|) as ``orbits.orbit_from_shooting`` takes them.  Raises IntegrationError
    as ``newton``."""
    t1 = FRACTION[kind] * params.period  # node_times of SINGLE
    out = _single_orbit(
        z0,
        t1,
        kind == "symmetric",
        center,
        *params.as_tuple(),
        math.nan if tol is None else tol,
        max_iter,
        rtol,
        atol,
        max_steps,
    )
    outcome = int(out[O_OUTCOME])
    if outcome == _FAILED:
        raise _failure(out[O_STATUS], 0, (0.0, t1), 1, params)
    z = out[O_Z : O_Z + 2].reshape(1, 2)
    nfev, norm, floor = int(out[O_NFEV]), float(out[O_NORM]), float(out[O_FLOOR])
    seg = Segments(
        out[O_END : O_END + 2].reshape(1, 2),
        out[O_JAC : O_JAC + 4].reshape(1, 2, 2),
        None,
        float(out[O_X]),
        float(out[O_INT_THETA]),
        float(out[O_INT_PHI]),
        float(out[O_LOGDET]),
        nfev,
        SINGLE,
        out[O_LOGDET : O_LOGDET + 1],
    )
    res = ShootingResult(
        z,
        SINGLE,
        seg,
        norm,
        int(out[O_ITERATIONS]),
        outcome == _CONVERGED,
        _message(outcome, norm, max_iter, floor),
        nfev,
        floor,
        {"rtol": rtol, "atol": atol, "max_steps": max_steps},
    )
    strain = float(out[O_STRAIN])
    if outcome != _CONVERGED:
        return res, strain, None
    v = out[O_VALUES : O_VALUES + 4]
    return (
        res,
        strain,
        (
            np.array([complex(v[0], v[1]), complex(v[2], v[3])]),
            out[O_LOG : O_LOG + 2],
            out[O_MONODROMY : O_MONODROMY + 4].reshape(2, 2),
            float(out[O_OFFSET]),
        ),
    )


def newton(
    params,
    nodes,
    kind,
    center,
    mesh,
    tol=None,
    max_iter=30,
    rtol=1e-11,
    atol=1e-13,
    max_steps=200_000,
):
    """Damped, inexact Newton on the shooting conditions, compiled end to end (one call
    from the guess to the result; ``newton_python`` is the same iteration in Python).

    Early iterations integrate at rtol_k = clip(1e-3 |r_k|, rtol, LOOSEST_RTOL) (fewer
    steps while Newton's error dominates); the result is converged only when max |r| is
    at most ``tol`` at the final tolerance ``rtol`` (by default, tol = None:
    max(DEFAULT_TOL, noise floor), so the test scales with the integration's accuracy,
    the size of the state and the growth of the segments).  A line search that cannot
    decrease |r| is reported as a stall, never accepted.  Each Newton evaluation
    integrates the state, the monodromy and int tr J only (error norm over the state and
    the monodromy), those at the final tolerance x and the means too.  The
    result's ``segments.sensitivities`` is None (``evaluate`` integrates them).
    Raises IntegrationError when an evaluation at the current nodes fails (the first
    one, or a re-evaluation at the final tolerance), as ``newton_python`` does.
    """
    nodes = np.array(nodes, dtype=float).reshape(-1, 2)
    K = mesh.K
    if nodes.shape[0] != K:
        raise ValueError(f"{nodes.shape[0]} nodes for a mesh of {K} segments")
    t = node_times(params, kind, mesh)
    (outcome, status, kfail, z, ends, jacs, logdets, norm, it, nfev, floor, x, ith, iph) = (
        _newton_kernel(
            nodes,
            t,
            kind == "symmetric",
            float(center),
            *params.as_tuple(),
            math.nan if tol is None else float(tol),
            int(max_iter),
            float(rtol),
            float(atol),
            int(max_steps),
        )
    )
    if outcome == _FAILED:
        raise _failure(status, kfail, t, K, params)
    seg = Segments(
        ends,
        jacs,
        None,
        float(x),
        float(ith),
        float(iph),
        float(logdets.sum()),
        int(nfev),
        mesh,
        logdets,
    )
    norm = float(norm)
    return ShootingResult(
        z,
        mesh,
        seg,
        norm,
        int(it),
        outcome == _CONVERGED,
        _message(outcome, norm, max_iter, floor),
        int(nfev),
        noise_floor(seg, z, rtol, atol),
        {"rtol": rtol, "atol": atol, "max_steps": max_steps},
    )


def _message(outcome, norm, max_iter, floor):
    """The message of a Newton outcome (formatted for that outcome only: f-strings cost)."""
    if outcome == _CONVERGED:
        return "converged"
    if outcome == _MAX_ITER:
        return f"no convergence in {max_iter} Newton iterations (|r| = {norm:.2e})"
    if outcome == _SINGULAR:
        return "singular Jacobian in Newton's method"
    return f"Newton stalled at |r| = {norm:.2e} (noise floor of the integration {floor:.1e})"


def _failure(status, kfail, t, K, params):
    """The IntegrationError of a failed evaluation at the current nodes."""
    return IntegrationError(
        f"segment {kfail + 1} of {K}: {STATUS_MESSAGES[int(status)]} "
        f"(t = {t[kfail]:.6g} to {t[kfail + 1]:.6g}, {params})"
    )


def newton_python(
    params,
    nodes,
    kind,
    center,
    mesh,
    tol=None,
    max_iter=30,
    rtol=1e-11,
    atol=1e-13,
    max_steps=200_000,
):
    """``newton`` step by step in Python, each evaluation integrating everything
    (``evaluate``): the reference that the compiled ``newton`` is tested against.

    Early iterations integrate at rtol_k = clip(1e-3 |r_k|, rtol, LOOSEST_RTOL) (fewer
    steps while Newton's error dominates); the result is converged only when max |r| is
    at most ``tol`` at the final tolerance ``rtol`` (by default, tol = None:
    max(DEFAULT_TOL, noise floor), so the test scales with the integration's accuracy,
    the size of the state and the growth of the segments).  A line search that cannot
    decrease |r| is reported as a stall, never accepted.
    Raises IntegrationError only when the first evaluation fails.
    """
    nodes = np.array(nodes, dtype=float).reshape(-1, 2)
    c = corner(kind)
    nfev = 0
    integration = {"rtol": rtol, "atol": atol, "max_steps": max_steps}

    def result(converged, message):
        return ShootingResult(
            nodes,
            mesh,
            seg,
            norm,
            it,
            converged,
            message,
            nfev,
            noise_floor(seg, nodes, rtol, atol),
            integration,
        )

    def at(z, acc):
        seg = evaluate(params, z, kind, mesh, acc, atol * acc / rtol, max_steps)
        return seg, residual(seg, z, kind, center)

    acc = LOOSEST_RTOL
    seg, r = at(nodes, acc)
    nfev += seg.nfev
    norm = float(np.max(np.abs(r)))
    it = 0
    while True:
        floor = noise_floor(seg, nodes, rtol, atol)
        if norm <= (max(DEFAULT_TOL, floor) if tol is None else tol):
            if acc <= rtol:
                return result(True, "converged")
            acc = rtol  # confirm at the final tolerance
            seg, r = at(nodes, acc)
            nfev += seg.nfev
            norm = float(np.max(np.abs(r)))
            continue
        if it >= max_iter:
            return result(
                False, f"no convergence in {max_iter} Newton iterations (|r| = {norm:.2e})"
            )
        it += 1
        dz, ok = solve_cyclic(seg.jacobians, c, -r)
        if not ok or not np.all(np.isfinite(dz)):
            return result(False, "singular Jacobian in Newton's method")
        dz = dz.reshape(-1, 2)
        acc_now, acc = acc, min(LOOSEST_RTOL, max(rtol, 1e-3 * norm))
        lam = 1.0
        while True:
            z_try = nodes + lam * dz
            try:
                seg_try, r_try = at(z_try, acc)
                nfev += seg_try.nfev
                n_try = float(np.max(np.abs(r_try)))
            except IntegrationError:
                n_try = math.inf
            if n_try < (1 - 1e-4 * lam) * norm or n_try <= (tol or 0.0):
                break
            lam *= 0.5
            if lam < 1e-4:
                break
        if lam < 1e-4:
            if acc_now > rtol:  # the step came from a loose evaluation: redo it
                acc = rtol
                seg, r = at(nodes, acc)
                nfev += seg.nfev
                norm = float(np.max(np.abs(r)))
                continue
            return result(
                False,
                f"Newton stalled at |r| = {norm:.2e} (noise floor of the integration {floor:.1e})",
            )
        nodes, seg, r, norm = z_try, seg_try, r_try, n_try
