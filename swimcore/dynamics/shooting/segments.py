"""The shooting problem's pieces: the mesh of nodes on the shooting interval, the segments'
flows with their monodromies, the residual, its dense Jacobian, the growth (strain) of a
mesh and the noise floor of a residual.
"""

import math
from dataclasses import dataclass

import numpy as np

from generated.model import rhs

from ...numerics.continuation import StepFailed
from ..floquet import LogMonodromy
from ..integrate import (
    FULL,
    I_DXDZ,
    I_LOGDET,
    I_MEAN,
    I_PHI,
    I_S,
    I_X,
    MONODROMY,
    QUADRATURES,
    SENSITIVITY,
    SUCCESS,
    run,
)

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

    ends: np.ndarray  # (K, 2)
    jacobians: np.ndarray  # (K, 2, 2)
    sensitivities: np.ndarray  # (K, 2, 3)
    x: float
    int_theta: float
    int_phi: float
    log_det: float
    nfev: int
    mesh: Mesh = SINGLE
    log_dets: np.ndarray | None = None  # int tr J dt over each segment
    dx_dz: np.ndarray | None = None  # (K, 2): d x_k / d z_k ("full" evaluations only)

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
    monodromy underflowed to 0, nan where it is nan).  (Float arithmetic per segment: for
    the few segments of a typical mesh, numpy's calls would cost ten times more.)"""
    weight = math.log(GROWTH_TARGET) / math.log(DECAY_TARGET)
    out = []
    for m in np.asarray(jacobians, float).reshape(-1, 4).tolist():
        n = math.hypot(*m)
        g = math.nan if n != n else (math.log(n) if n > 0.0 else -math.inf)
        out.append(g if g >= 0 else g * weight)
    return np.array(out)


def node_times(params, kind, mesh):
    return np.asarray(mesh.fractions) * (FRACTION[kind] * params.period)


#: what an evaluation integrates, by the name a caller gives it
LEVELS = {
    "monodromy": MONODROMY,
    "quadratures": QUADRATURES,
    "sensitivities": SENSITIVITY,
    "full": FULL,
}


def evaluate_segment(
    params, z, t0, t1, first, rtol=1e-11, atol=1e-13, max_steps=200_000, need="full"
):
    """The flow from z at t0 to t1 with its variational equations: (end, M, d end/dp, the
    integrated state, nfev); the node times are t_k = s_k tau, so they move with omega
    (dt/domega = -t/omega), with d phi(t1; t0, z)/dt1 = f(t1) and d phi/dt0 = -M f(t0, z)
    (``first``: t0 = 0, which does not move).  ``need``: "monodromy" (state, M and
    int tr J; d end/dp is None), "quadratures" (+ x, y and the means), "sensitivities"
    (+ d end/dp) or "full" (+ the derivatives of x; ``integrate.I_*`` index the
    integrated state).
    Raises IntegrationError."""
    level = LEVELS[need]
    r = run(params, z, t1, variational=level, rtol=rtol, atol=atol, max_steps=max_steps, t0=t0)
    if r["status"] != SUCCESS:
        raise IntegrationError(f"{r['message']} (t = {t0:.6g} to {t1:.6g}, {params})")
    y = r["y"]
    M = y[I_PHI : I_PHI + 4].reshape(2, 2).copy()
    sens = None
    if level >= SENSITIVITY:
        p = params.as_tuple()
        sens = y[I_S : I_S + 6].reshape(2, 3).copy()
        sens[:, 2] -= np.array(rhs(t1, y[0], y[1], *p)[:2]) * t1 / params.omega
        if not first:
            sens[:, 2] += M @ np.array(rhs(t0, z[0], z[1], *p)[:2]) * t0 / params.omega
    return y[0:2].copy(), M, sens, y, r["nfev"]


def evaluate(params, nodes, kind, mesh, rtol=1e-11, atol=1e-13, max_steps=200_000, need="full"):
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
                params, nodes[k], t[k], t[k + 1], k == 0, rtol, atol, max_steps, need
            )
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
            dx_dz[k] = y[I_DXDZ : I_DXDZ + 2]
        nfev += n
    return Segments(
        ends,
        jacs,
        sens,
        float(x),
        float(ith),
        float(iph),
        float(logdets.sum()),
        nfev,
        mesh,
        logdets,
        dx_dz,
    )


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
        J[2 * k : 2 * k + 2, 2 * k : 2 * k + 2] = seg.jacobians[k]
        if k < K - 1:
            J[2 * k : 2 * k + 2, 2 * k + 2 : 2 * k + 4] = -np.eye(2)
    J[2 * K - 2 :, 0:2] += corner(kind) * np.eye(2)
    return J


def noise_floor(seg, nodes, rtol, atol):
    """The residual that integration errors alone produce: (rtol |z| + atol) times the
    largest growth of a segment (nan where a node is nan)."""
    z = [abs(v) for v in np.asarray(nodes, dtype=float).ravel().tolist()]
    scale = 1.0 + (math.nan if any(v != v for v in z) else max(z))
    return (rtol * scale + atol) * seg.growth()
