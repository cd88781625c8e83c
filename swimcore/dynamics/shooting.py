"""Single and multiple shooting for periodic orbits (Section 3.1).

The shooting interval is tau = T/2 for symmetric orbits, z(T/2) = S z(0) with
S(theta, phi) = (2c - theta, -phi) (docs/design.md, 'Symmetry'), and tau = T for any
orbit, z(T) = z(0).  It is cut at the nodes t_k = s_k tau, 0 = s_0 < ... < s_K = 1 (a
``Mesh``); the unknowns are the states z_k at the nodes and the conditions are

    r_k     = phi(t_{k+1}; t_k, z_k) - z_{k+1}      k = 0 .. K-2
    r_{K-1} = phi(tau; t_{K-1}, z_{K-1}) - S z_0    (symmetric;  z_0 when periodic)

whose Jacobian is block-bidiagonal (M_k on the diagonal, -I above it) plus one corner
block (+I symmetric, since dS = -I; -I periodic).  K = 1 is single shooting, the fast
path wherever the orbit is mild; where the monodromy grows (an unstable orbit over a long
period), the nodes are placed so that no segment's monodromy grows by more than
``GROWTH_TARGET``, which keeps each segment's error near the integration tolerance
instead of rtol times the spectral radius; where it decays (a strongly stable orbit over
a long period), so that none decays by more than ``DECAY_TARGET``, far from underflow.  The linear system is solved in O(K) by
orthogonal (Householder) elimination of one block column at a time (``solve_cyclic``).
"""
import math
from dataclasses import dataclass

import numba
import numpy as np

from generated.model import rhs

from ..numerics.continuation import StepFailed
from .floquet import LogMonodromy
from .integrate import (FULL, I_DXDZ, I_LOGDET, I_MEAN, I_PHI, I_S, I_X, MONODROMY, N_ERR_MONODROMY,
                        N_VAR, QUADRATURES, SENSITIVITY, STATUS_MESSAGES, SUCCESS,
                        integrate_level, run)

#: the shooting interval as a fraction of the period
FRACTION = {"symmetric": 0.5, "periodic": 1.0}
#: growth of a segment's monodromy (Frobenius norm) aimed at when placing nodes
GROWTH_TARGET = 20.0
#: beyond this growth in one segment the mesh is refined (single shooting included)
GROWTH_MAX = 1e3
#: most segments a mesh may have (the growth of e^1500 over a half period)
MAX_SEGMENTS = 512
#: the loosest integration tolerance of an early Newton iteration
LOOSEST_RTOL = 1e-6
#: decay of a segment's monodromy aimed at where it contracts (a strongly stable orbit):
#: far from the end of the float range (1e-308), where the monodromy would underflow and
#: its multipliers be lost; it counts as much as a growth of GROWTH_TARGET (``strain``)
DECAY_TARGET = 1e-100


class IntegrationError(StepFailed):
    """The integrator stopped before the end of the interval (a continuation step fails
    with it)."""


@dataclass(frozen=True)
class Mesh:
    """Node fractions s_0 = 0 < s_1 < ... < s_K = 1 of the shooting interval."""
    fractions: tuple

    @classmethod
    def uniform(cls, K):
        return cls(tuple(float(s) for s in np.linspace(0.0, 1.0, int(K) + 1)))

    @property
    def K(self):
        return len(self.fractions) - 1


SINGLE = Mesh((0.0, 1.0))


@dataclass
class Segments:
    """The flow over every segment of a mesh from its node: end states, monodromies
    M_k, sensitivities d(end_k)/dp (p = beta, gamma, omega; with the motion of the node
    times with omega), and the sums over the interval of x, the time integrals of theta
    and phi, and int tr J dt.  What was not integrated is None (``sensitivities``) or
    nan (``x``, ``int_theta``, ``int_phi``): see ``evaluate``'s ``need``."""
    ends: np.ndarray          # (K, 2)
    jacobians: np.ndarray     # (K, 2, 2)
    sensitivities: np.ndarray  # (K, 2, 3)
    x: float
    int_theta: float
    int_phi: float
    log_det: float
    nfev: int
    mesh: Mesh = SINGLE
    log_dets: np.ndarray = None     # int tr J dt over each segment
    dx_dz: np.ndarray = None        # (K, 2): d x_k / d z_k ("full" evaluations only)

    def growth(self):
        """max_k ||M_k||_F, at least 1 (1 where a norm is nan, as max(1.0, nan))."""
        norms = [math.hypot(*m) for m in np.asarray(self.jacobians).reshape(-1, 4).tolist()]
        return 1.0 if any(n != n for n in norms) else max(1.0, *norms)

    def log_monodromy(self):
        return LogMonodromy.product(self.jacobians, self.log_det)

    def strain(self):
        """max_k of ``strain``: by it the mesh is refined (inf where a monodromy
        underflowed; 0 where one is nan, as ``growth``)."""
        g = strain(self.jacobians)
        return 0.0 if np.isnan(g).any() else float(g.max())


def strain(jacobians):
    """The log growth of each segment's monodromy (Frobenius norm), its log decay weighted
    so that a decay of DECAY_TARGET counts as a growth of GROWTH_TARGET: the measure by
    which nodes are placed, for unstable and strongly stable orbits alike (inf where a
    monodromy underflowed to 0, nan where it is nan)."""
    with np.errstate(divide="ignore"):
        g = np.log(np.linalg.norm(np.asarray(jacobians, float).reshape(-1, 2, 2),
                                  axis=(1, 2)))
    return np.where(g >= 0, g, g * (math.log(GROWTH_TARGET) / math.log(DECAY_TARGET)))


def node_times(params, kind, mesh):
    return np.asarray(mesh.fractions) * (FRACTION[kind] * params.period)


#: what an evaluation integrates, by the name a caller gives it
LEVELS = {"monodromy": MONODROMY, "quadratures": QUADRATURES, "sensitivities": SENSITIVITY,
          "full": FULL}


def evaluate_segment(params, z, t0, t1, first, rtol=1e-11, atol=1e-13, max_steps=200_000,
                     need="full"):
    """The flow from z at t0 to t1 with its variational equations: (end, M, d end/dp, the
    integrated state, nfev); the node times are t_k = s_k tau, so they move with omega
    (dt/domega = -t/omega), with d phi(t1; t0, z)/dt1 = f(t1) and d phi/dt0 = -M f(t0, z)
    (``first``: t0 = 0, which does not move).  ``need``: "monodromy" (state, M and
    int tr J; d end/dp is None), "quadratures" (+ x, y and the means), "sensitivities"
    (+ d end/dp) or "full" (+ the derivatives of x; ``integrate.I_*`` index the
    integrated state).
    Raises IntegrationError."""
    level = LEVELS[need]
    r = run(params, z, t1, variational=level, rtol=rtol, atol=atol, max_steps=max_steps,
            t0=t0)
    if r["status"] != SUCCESS:
        raise IntegrationError(f"{r['message']} (t = {t0:.6g} to {t1:.6g}, {params})")
    y = r["y"]
    M = y[I_PHI:I_PHI + 4].reshape(2, 2).copy()
    sens = None
    if level >= SENSITIVITY:
        p = params.as_tuple()
        sens = y[I_S:I_S + 6].reshape(2, 3).copy()
        sens[:, 2] -= np.array(rhs(t1, y[0], y[1], *p)[:2]) * t1 / params.omega
        if not first:
            sens[:, 2] += M @ np.array(rhs(t0, z[0], z[1], *p)[:2]) * t0 / params.omega
    return y[0:2].copy(), M, sens, y, r["nfev"]


def evaluate(params, nodes, kind, mesh, rtol=1e-11, atol=1e-13, max_steps=200_000,
             need="full"):
    """The flow with its variational equations over each segment; raises IntegrationError.
    ``need`` (see ``evaluate_segment``): "full" integrates everything (the default),
    "sensitivities" leaves out the derivatives of x, "quadratures" the sensitivities too,
    "monodromy" also x and the means (nan)."""
    nodes = np.asarray(nodes, dtype=float).reshape(-1, 2)
    K = mesh.K
    if nodes.shape[0] != K:
        raise ValueError(f"{nodes.shape[0]} nodes for a mesh of {K} segments")
    t = node_times(params, kind, mesh)
    level = LEVELS[need]
    ends, jacs = np.empty((K, 2)), np.empty((K, 2, 2))
    sens = np.empty((K, 2, 3)) if level >= SENSITIVITY else None
    x = ith = iph = 0.0 if level >= QUADRATURES else math.nan
    logdets = np.empty(K)
    dx_dz = np.empty((K, 2)) if level == FULL else None
    nfev = 0
    for k in range(K):
        try:
            ends[k], jacs[k], s_k, y, n = evaluate_segment(
                params, nodes[k], t[k], t[k + 1], k == 0, rtol, atol, max_steps, need)
        except IntegrationError as exc:
            raise IntegrationError(f"segment {k + 1} of {K}: {exc}") from None
        if sens is not None:
            sens[k] = s_k
        if level >= QUADRATURES:
            x += y[I_X]
            ith += y[I_MEAN]
            iph += y[I_MEAN + 1]
        logdets[k] = y[I_LOGDET]
        if dx_dz is not None:
            dx_dz[k] = y[I_DXDZ:I_DXDZ + 2]
        nfev += n
    return Segments(ends, jacs, sens, float(x), float(ith), float(iph), float(logdets.sum()),
                    nfev, mesh, logdets, dx_dz)


def symmetry(z, center):
    """S z = (2c - theta, -phi)."""
    return np.array([2 * center - z[0], -z[1]])


def corner(kind):
    """The corner block's factor: -dS = +I (symmetric), -I (periodic)."""
    return 1.0 if kind == "symmetric" else -1.0


def residual(seg, nodes, kind, center):
    """The shooting conditions r (2K entries)."""
    nodes = np.asarray(nodes, dtype=float).reshape(-1, 2)
    target = np.empty_like(nodes)
    target[:-1] = nodes[1:]
    target[-1] = symmetry(nodes[0], center) if kind == "symmetric" else nodes[0]
    return (seg.ends - target).ravel()


def dense_jacobian(seg, kind):
    """dr/d(nodes), 2K x 2K (for the continuation's bordered systems)."""
    K = seg.jacobians.shape[0]
    J = np.zeros((2 * K, 2 * K))
    for k in range(K):
        J[2 * k:2 * k + 2, 2 * k:2 * k + 2] = seg.jacobians[k]
        if k < K - 1:
            J[2 * k:2 * k + 2, 2 * k + 2:2 * k + 4] = -np.eye(2)
    J[2 * K - 2:, 0:2] += corner(kind) * np.eye(2)
    return J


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
        v0, v1 = _mul2(U1[k], n0, n1)        # at k = K-2 the next node is the last one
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


def noise_floor(seg, nodes, rtol, atol):
    """The residual that integration errors alone produce: (rtol |z| + atol) times the
    largest growth of a segment."""
    scale = 1.0 + float(np.max(np.abs(nodes)))
    return (rtol * scale + atol) * seg.growth()


@dataclass
class ShootingResult:
    nodes: np.ndarray
    mesh: Mesh
    segments: Segments      # at the final integration tolerance
    residual: float         # max |r_k|
    iterations: int
    converged: bool
    message: str
    nfev: int
    noise_floor: float = math.nan       # at the final nodes (``noise_floor``)
    #: the integration's rtol, atol and max_steps (for evaluations at the final nodes)
    integration: dict = None


#: the residual aimed at by default, where the noise floor is lower
DEFAULT_TOL = 1e-10


#: Newton outcomes of the compiled iteration
_CONVERGED, _MAX_ITER, _SINGULAR, _STALLED, _FAILED = 0, 1, 2, 3, 4


@numba.njit(cache=True, error_model="numpy")
def _flow_nodes(nodes, t, beta, gamma, omega, rtol, atol, max_steps, ends, jacs, logdets,
                quad):
    """The flow over every segment into ends, jacs, logdets: the state, the monodromy and
    int tr J (error norm over the state and the monodromy), with x and the means where
    ``quad`` (the same steps: quadratures are not in the norm).  Returns (status,
    failing segment, nfev, x, int theta, int phi), the sums nan without ``quad``."""
    K = nodes.shape[0]
    level = QUADRATURES if quad else MONODROMY
    n_err = N_ERR_MONODROMY + 0 * K          # not literal constants (integrate.derivative)
    y0 = np.zeros(11)
    none_t, none_rows = np.empty(0), np.empty((0, N_VAR))
    nfev = 0
    x = ith = iph = 0.0 if quad else math.nan
    for k in range(K):
        for i in range(11):
            y0[i] = 0.0
        y0[0], y0[1], y0[2], y0[5] = nodes[k, 0], nodes[k, 1], 1.0, 1.0
        y, status, _, _, nf = integrate_level(y0, t[k], t[k + 1], beta, gamma, omega, level,
                                              n_err, rtol, atol, max_steps, none_t,
                                              none_rows)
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
        nrm = math.sqrt(jacs[k, 0, 0] ** 2 + jacs[k, 0, 1] ** 2 + jacs[k, 1, 0] ** 2
                        + jacs[k, 1, 1] ** 2)
        if nrm != nrm:
            g = math.nan
            break
        if nrm > g:
            g = nrm
    growth = 1.0 if not g > 1.0 else g          # max(1.0, nan) is 1.0, as in Python
    return (rtol * (1.0 + zmax) + atol) * growth


@numba.njit(cache=True, error_model="numpy")
def _newton_kernel(nodes0, t, symmetric, center, beta, gamma, omega, tol, max_iter, rtol,
                   atol, max_steps):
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
    always = has_tol or not has_tol         # True, not a literal (integrate.derivative)
    tol_ls = tol if has_tol else 0.0
    nfev = 0
    it = 0
    x_t = ith_t = iph_t = math.nan
    floor = math.nan
    acc = LOOSEST_RTOL
    st, kf, nf, x, ith, iph = _flow_nodes(nodes, t, beta, gamma, omega, acc, atol * acc / rtol,
                                          max_steps, ends, jacs, logdets, acc <= rtol)
    nfev += nf
    if st != SUCCESS:
        return (_FAILED, st, kf, nodes, ends, jacs, logdets, math.nan, it, nfev, floor,
                math.nan, math.nan, math.nan)
    norm = _residual_into(ends, nodes, symmetric, center, r)
    outcome = _CONVERGED
    while True:
        floor = _noise_floor_of(jacs, nodes, rtol, atol)
        if norm <= (tol if has_tol else max(DEFAULT_TOL, floor)):
            if acc <= rtol:
                outcome = _CONVERGED
                break
            acc = rtol                                   # confirm at the final tolerance
            st, kf, nf, x, ith, iph = _flow_nodes(nodes, t, beta, gamma, omega, acc,
                                                  atol * acc / rtol, max_steps, ends, jacs,
                                                  logdets, always)
            nfev += nf
            if st != SUCCESS:
                return (_FAILED, st, kf, nodes, ends, jacs, logdets, norm, it, nfev, floor,
                        x, ith, iph)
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
            st, kf, nf, x_t, ith_t, iph_t = _flow_nodes(z_try, t, beta, gamma, omega, acc,
                                                        atol * acc / rtol, max_steps, ends_t,
                                                        jacs_t, logdets_t, acc <= rtol)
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
            if acc_now > rtol:           # the step came from a loose evaluation: redo it
                acc = rtol
                st, kf, nf, x, ith, iph = _flow_nodes(nodes, t, beta, gamma, omega, acc,
                                                      atol * acc / rtol, max_steps, ends,
                                                      jacs, logdets, always)
                nfev += nf
                if st != SUCCESS:
                    return (_FAILED, st, kf, nodes, ends, jacs, logdets, norm, it, nfev,
                            floor, math.nan, math.nan, math.nan)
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
    if math.isnan(x):      # not converged, the last evaluation a loose one: x at its nodes
        _, _, nf, x, ith, iph = _flow_nodes(nodes, t, beta, gamma, omega, acc,
                                            atol * acc / rtol, max_steps, ends_t, jacs_t,
                                            logdets_t, always)
        nfev += nf
    return (outcome, SUCCESS, -1, nodes, ends, jacs, logdets, norm, it, nfev, floor, x, ith,
            iph)


def newton(params, nodes, kind, center, mesh, tol=None, max_iter=30, rtol=1e-11, atol=1e-13,
           max_steps=200_000):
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
    (outcome, status, kfail, z, ends, jacs, logdets, norm, it, nfev, floor, x, ith,
     iph) = _newton_kernel(nodes, t, kind == "symmetric", float(center), *params.as_tuple(),
                           math.nan if tol is None else float(tol), int(max_iter),
                           float(rtol), float(atol), int(max_steps))
    if outcome == _FAILED:
        raise IntegrationError(f"segment {kfail + 1} of {K}: {STATUS_MESSAGES[int(status)]} "
                               f"(t = {t[kfail]:.6g} to {t[kfail + 1]:.6g}, {params})")
    seg = Segments(ends, jacs, None, float(x), float(ith), float(iph), float(logdets.sum()),
                   int(nfev), mesh, logdets)
    norm = float(norm)
    message = {_CONVERGED: "converged",
               _MAX_ITER: f"no convergence in {max_iter} Newton iterations (|r| = {norm:.2e})",
               _SINGULAR: "singular Jacobian in Newton's method",
               _STALLED: f"Newton stalled at |r| = {norm:.2e} (noise floor of the "
                         f"integration {floor:.1e})"}[int(outcome)]
    return ShootingResult(z, mesh, seg, norm, int(it), outcome == _CONVERGED, message,
                          int(nfev), noise_floor(seg, z, rtol, atol),
                          {"rtol": rtol, "atol": atol, "max_steps": max_steps})


def newton_python(params, nodes, kind, center, mesh, tol=None, max_iter=30, rtol=1e-11,
                  atol=1e-13, max_steps=200_000):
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
        return ShootingResult(nodes, mesh, seg, norm, it, converged, message, nfev,
                              noise_floor(seg, nodes, rtol, atol), integration)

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
            acc = rtol                                   # confirm at the final tolerance
            seg, r = at(nodes, acc)
            nfev += seg.nfev
            norm = float(np.max(np.abs(r)))
            continue
        if it >= max_iter:
            return result(False, f"no convergence in {max_iter} Newton iterations "
                                 f"(|r| = {norm:.2e})")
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
            if acc_now > rtol:           # the step came from a loose evaluation: redo it
                acc = rtol
                seg, r = at(nodes, acc)
                nfev += seg.nfev
                norm = float(np.max(np.abs(r)))
                continue
            return result(False, f"Newton stalled at |r| = {norm:.2e} (noise floor of "
                                 f"the integration {floor:.1e})")
        nodes, seg, r, norm = z_try, seg_try, r_try, n_try


def sample_nodes(params, nodes, kind, mesh, new_mesh, rtol=1e-11, atol=1e-13,
                 max_steps=200_000):
    """States at the nodes of ``new_mesh``, each integrated from the latest node of
    ``mesh`` at or before it (short, mild pieces of trajectory)."""
    nodes = np.asarray(nodes, dtype=float).reshape(-1, 2)
    t_old = node_times(params, kind, mesh)
    t_new = node_times(params, kind, new_mesh)[:-1]
    out = np.empty((len(t_new), 2))
    for i, t in enumerate(t_new):
        k = int(np.searchsorted(t_old, t, side="right")) - 1
        k = min(max(k, 0), mesh.K - 1)
        if t - t_old[k] <= 1e-14 * max(1.0, t):
            out[i] = nodes[k]
            continue
        r = run(params, nodes[k], t, rtol=rtol, atol=atol, max_steps=max_steps, t0=t_old[k])
        if r["status"] != SUCCESS:
            raise IntegrationError(STATUS_MESSAGES[r["status"]])
        out[i] = r["y"][0:2]
    return out


def mesh_for_growth(params, nodes, kind, mesh, rtol=1e-11, atol=1e-13, max_steps=200_000,
                    probe=64):
    """A mesh whose segments each grow by about GROWTH_TARGET, and the states at its
    nodes, from the trajectory pieces through ``nodes`` on ``mesh``.

    The interval is cut into ``probe`` equal pieces (each integrated from the nearest
    earlier node), the growth log ||M|| of each is measured (``strain``: decay counts
    too, weighted), and consecutive pieces are merged while their summed growth stays
    below log GROWTH_TARGET.  A piece that grows by more than GROWTH_MAX (or decays by
    the weighted equivalent) makes the probe finer.
    """
    while True:
        fine = Mesh.uniform(probe)
        fine_nodes = sample_nodes(params, nodes, kind, mesh, fine, rtol, atol, max_steps)
        seg = evaluate(params, fine_nodes, kind, fine, rtol, atol, max_steps,
                       need="monodromy")
        g = strain(seg.jacobians)
        if g.max() <= math.log(GROWTH_MAX) or probe >= MAX_SEGMENTS:
            break
        probe *= 4
    keep, acc = [0], 0.0
    for k in range(1, probe):
        acc += g[k - 1]
        if acc + g[k] > math.log(GROWTH_TARGET):
            keep.append(k)
            acc = 0.0
    new = Mesh(tuple(fine.fractions[k] for k in keep) + (1.0,))
    if new.K > MAX_SEGMENTS:
        raise IntegrationError(f"the orbit needs {new.K} shooting segments, more than "
                               f"{MAX_SEGMENTS}")
    return new, fine_nodes[keep]


#: continuation re-places the shooting nodes when a segment grows by more than this
#: (``strain``: or decays by the weighted equivalent)
REFINE_GROWTH = 5 * GROWTH_TARGET


def remesh(params, nodes, kind, seg, rtol=1e-11, atol=1e-13, max_steps=200_000):
    """A new (mesh, nodes) for a continued point whose evaluation is ``seg``, where a
    segment grows by more than REFINE_GROWTH or half as many segments would do (one
    segment: single shooting again); None where the mesh should stay."""
    mesh = seg.mesh
    g = strain(seg.jacobians)
    total = g.sum() / math.log(GROWTH_TARGET)
    needed = max(1, math.ceil(total)) if math.isfinite(total) else MAX_SEGMENTS
    refine = g.max() > math.log(REFINE_GROWTH)
    if not refine and not (mesh.K > 1 and 2 * needed <= mesh.K):
        return None
    if needed == 1 and not refine:
        return SINGLE, np.asarray(nodes, float).reshape(-1, 2)[:1]
    try:
        new, new_nodes = mesh_for_growth(params, nodes, kind, mesh, rtol, atol, max_steps)
    except IntegrationError:
        return None
    return None if new == mesh else (new, new_nodes)


def solve(params, nodes, kind, center, mesh=None, auto=True, tol=None, max_iter=30,
          rtol=1e-11, atol=1e-13, max_steps=200_000, max_remesh=4):
    """Shooting from ``nodes`` on ``mesh`` (by default uniform, K = len(nodes): one node
    is single shooting).  With ``auto`` the mesh follows the growth of the monodromy:
    where Newton fails, or converges with a segment that grows by more than GROWTH_MAX
    (or decays by the weighted equivalent, ``strain``: its monodromy near underflow),
    the nodes are re-placed (``mesh_for_growth``) and Newton runs again.
    Raises IntegrationError only when no mesh allows an evaluation."""
    integ = {"tol": tol, "max_iter": max_iter, "rtol": rtol, "atol": atol,
             "max_steps": max_steps}
    nodes = np.asarray(nodes, dtype=float).reshape(-1, 2)
    mesh = mesh if mesh is not None else (SINGLE if nodes.shape[0] == 1
                                          else Mesh.uniform(nodes.shape[0]))
    first_error = None
    try:
        res = newton(params, nodes, kind, center, mesh, **integ)
    except IntegrationError as exc:
        if not auto:
            raise
        res, first_error = None, str(exc)
    if not auto:
        return res
    nfev = 0 if res is None else res.nfev
    for _ in range(max_remesh):
        if res is not None and res.converged and res.segments.strain() <= math.log(GROWTH_MAX):
            break
        if res is not None and (res.converged or res.mesh.K > 1):
            base_nodes, base_mesh = res.nodes, res.mesh
        else:                            # the guess held at every node of a fine mesh
            base_mesh = Mesh.uniform(64)
            base_nodes = nodes[np.minimum(np.searchsorted(mesh.fractions,
                                                          base_mesh.fractions[:-1],
                                                          side="right") - 1, mesh.K - 1)]
        try:
            new_mesh, new_nodes = mesh_for_growth(params, base_nodes, kind, base_mesh,
                                                  rtol, atol, max_steps)
            if res is not None and new_mesh == res.mesh:
                break
            res = newton(params, new_nodes, kind, center, new_mesh, **integ)
        except IntegrationError:
            break
        nfev += res.nfev
    if res is None:
        raise IntegrationError(f"{first_error}; multiple shooting from the guess failed too")
    res.nfev = nfev
    return res
