"""Multiple shooting for any model of the family in N dimensions.

nlink.py shoots once over the (half) period; where the orbit's monodromy over that interval
outgrows floating point (long periods, large beta) its Newton iteration and multipliers
are lost and it reports the orbit as not converged.  Here the interval [0, s T] (s = 1/2
for the symmetric condition, 1 for the periodic one) is cut at the fractions of a
shooting.Mesh into K segments with nodes z_0, ..., z_{K-1} at times t_k, and the unknowns
are the nodes, the conditions those of the paper's multiple shooting (shooting/ for N = 2)
in N dimensions:

    r_k = F_k(z_k) - z_{k+1}  (k < K - 1),   r_{K-1} = F_{K-1}(z_{K-1}) - S z_0 (symmetric)
                                                               or - z_0 (periodic),

F_k the flow from t_k to t_{k+1}, S the half-period symmetry (nlink._reflect, dS = -I).
The interval's monodromy is the product of the segments' M_k, never formed: its N log
multipliers come from the product's periodic Schur form (periodic_spectrum), each finite
and accurate to its own size however strongly the orbit grows or decays.  The mesh is
chosen so that each segment strains (grows or contracts) by about shooting's
GROWTH_TARGET (mesh_for_growth); K = 1 is single shooting (nlink's conditions).

The conditions, their block-cyclic Newton and the product's spectrum are one method, which
reads best whole.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..common import validate
from . import nlink
from .orbits import MAX_RESIDUAL, wrap_angle
from .shooting import DECAY_TARGET, GROWTH_MAX, GROWTH_TARGET, SINGLE, IntegrationError, Mesh
from .shooting.mesh import coarsen
from .shooting.segments import FRACTION, MAX_SEGMENTS

#: the pieces the interval is cut into to measure the orbit's growth (mesh_for_growth)
PROBE = 64


def node_times(params, kind, mesh):
    """t_k = s_k f T of the mesh's fractions s_k (f = 1/2 symmetric, 1 periodic)."""
    return FRACTION[kind] * params.period * np.asarray(mesh.fractions, dtype=float)


@dataclass
class ChainSegments:
    """The K segments' flows from their nodes: the ends F_k(z_k), the monodromies M_k and
    log det M_k; with sensitivities, dF_k/d(beta, gamma, omega) (the node times moving
    with omega), the x gained on each segment, its derivative by the node, and the
    integral of z over each segment; with model sensitivities, dF_k/dq (K x N x P, q the
    model parameters, Model.model_parameter_names: the node times do not move with q)."""

    mesh: Mesh
    ends: np.ndarray
    jacobians: np.ndarray
    log_dets: np.ndarray
    nfev: int
    sensitivities: np.ndarray | None = None
    x: np.ndarray | None = None
    dx_dz: np.ndarray | None = None
    z_integral: np.ndarray | None = None
    model_sensitivities: np.ndarray | None = None

    @property
    def log_det(self):
        return float(np.sum(self.log_dets))

    def product(self):
        """(P, s) with M_{K-1} ... M_0 = e^s P and ||P|| = 1 (s nan where not finite)."""
        n = self.ends.shape[1]
        P, s = np.eye(n), 0.0
        for M in self.jacobians:
            P = M @ P
            norm = float(np.linalg.norm(P))
            if not (math.isfinite(norm) and norm > 0):
                return P, math.nan
            P, s = P / norm, s + math.log(norm)
        return P, s

    def floquet(self, squared=False):
        """(phases, log moduli) of the interval's multipliers, largest first (``squared``:
        of the full period of a symmetric orbit, M = M_half^2 as dS = -I), by the periodic
        Schur form of the product (periodic_spectrum): each accurate to its own size, not
        to the largest's (an eigenvalue of the formed product e^-70 below the largest
        would be rounding)."""
        if self.mesh.K == 1:  # single shooting: nlink's multipliers
            mult, logs = nlink.log_floquet(self.jacobians[0], self.log_det, squared)
            return np.where(
                np.isfinite(mult) & (mult != 0), mult / np.where(mult == 0, 1.0, np.abs(mult)), 1.0
            ), logs
        phase, logs = periodic_spectrum(self.jacobians, self.log_dets)
        if squared:
            phase, logs = phase * phase, 2 * logs
        order = np.argsort(-logs, kind="stable")
        return phase[order], logs[order]


#: cycles of the periodic QR iteration at most; the coupling of T below which it has
#: converged (the segments' monodromies are exact only to the integration's tolerance, so
#: T settles at about that); and the coupling that makes one block of two multipliers (a
#: complex pair's rotation, or a real pair of nearly equal moduli, |mu_2 / mu_1| above
#: SCHUR_COUPLING^(1 / SCHUR_CYCLES) ~ 0.97: a block of similar scales, solved accurately)
SCHUR_CYCLES, SCHUR_CONVERGED, SCHUR_COUPLING = 200, 1e-8, 1e-3


def periodic_spectrum(jacobians, log_dets):
    """(phases, log moduli) of the eigenvalues of M_{K-1} ... M_0 without forming it: the
    periodic QR iteration M_k Q_k = Q_{k+1} R_k (diag R_k > 0), cycled until
    T = Q_0^T Q_K is block diagonal in blocks of one or two, so that
    Q_0^T M Q_0 = T R_{K-1} ... R_0 (or for SCHUR_CYCLES: multipliers of nearly equal
    moduli separate slowly, and stay in one block).  A block of
    one is a real multiplier, log |mu| = sum_k log R_k[i, i] and its sign T[i, i]; a larger
    block (a complex pair, coupled by T) gives its multipliers as the eigenvalues of
    T[b, b] times the product of the R_k[b, b], formed normalised with its log scale.
    The last diagonal entry of each R_k is set by Liouville, log det M_k (``log_dets``)
    less the others' logs: a segment's monodromy resolves a strongly contracting
    direction only to the integration's tolerance (nlink.log_floquet's fix per segment)."""
    n = jacobians.shape[1]
    Q0 = np.eye(n)
    for _ in range(SCHUR_CYCLES):
        Q, Rs = Q0, []
        for M in jacobians:
            Q, R = np.linalg.qr(M @ Q)
            sign = np.where(np.diag(R) < 0, -1.0, 1.0)
            Q, R = Q * sign, R * sign[:, None]
            Rs.append(R)
        for R, log_det in zip(Rs, log_dets):
            R[-1, -1] = math.exp(log_det - float(np.sum(np.log(np.diag(R)[:-1]))))
        T = Q0.T @ Q
        coupled = np.abs(np.diag(T, -1)) > SCHUR_COUPLING
        starts = [0] + [i + 1 for i in range(n - 1) if not coupled[i]]
        blocks = [range(a, b) for a, b in zip(starts, [*starts[1:], n])]
        label = np.concatenate([[k] * len(b) for k, b in enumerate(blocks)])
        outside = np.tril(label[:, None] != label[None, :])
        if max(map(len, blocks)) <= 2 and not np.any(np.abs(T[outside]) > SCHUR_CONVERGED):
            break
        Q0 = Q
    phase, logs = np.empty(n, complex), np.empty(n)
    for b in blocks:
        idx = np.ix_(b, b)
        B, scale = np.eye(len(b)), 0.0
        for R in Rs:
            B = R[idx] @ B
            norm = float(np.linalg.norm(B))
            B, scale = B / norm, scale + math.log(norm)
        # the block's smallest by its determinant (Liouville within the block)
        log_det = (
            math.log(abs(np.linalg.det(T[idx])))
            - len(b) * scale
            + sum(float(np.sum(np.log(np.diag(R)[list(b)]))) for R in Rs)
        )
        mult, block_logs = nlink.log_floquet(T[idx] @ B, log_det)
        logs[list(b)] = scale + block_logs
        phase[list(b)] = np.where(
            np.isfinite(mult) & (mult != 0), mult / np.where(mult == 0, 1.0, np.abs(mult)), 1.0
        )
    return phase, logs


def multipliers(phase, logs):
    """The multipliers e^log * phase (nan where they underflow, inf where they overflow,
    as nlink.log_floquet)."""
    with np.errstate(over="ignore"):
        moduli = np.where(logs < -708.0, np.nan, np.exp(np.minimum(logs, 710.0)))
    return phase * moduli


def evaluate(
    model, params, nodes, kind, mesh, integ, sensitivities=True, model_sensitivities=False
):
    """The segments of ``mesh`` from ``nodes`` (K x N), with ``model_sensitivities``
    dF_k/dq too (the flow's MODEL level; implies ``sensitivities``); raises
    IntegrationError."""
    flow = model.package.flow
    n, K = model.n_links, mesh.K
    nodes = np.asarray(nodes, dtype=float).reshape(K, n)
    t = node_times(params, kind, mesh)
    sensitivities = sensitivities or model_sensitivities
    level = flow.MODEL if model_sensitivities else flow.FULL if sensitivities else flow.MONODROMY
    ends, jacs, log_dets, nfev = np.empty((K, n)), np.empty((K, n, n)), np.empty(K), 0
    if sensitivities:
        sens, x, dx_dz, z_int = np.empty((K, n, 3)), np.empty(K), np.empty((K, n)), np.empty((K, n))
    sens_q = np.empty((K, n, flow.P)) if model_sensitivities else None
    for k in range(K):
        y, f = nlink._integrate(
            model,
            params,
            nodes[k],
            t[k + 1],
            level,
            integ["rtol"],
            integ["atol"],
            integ["max_steps"],
            t0=float(t[k]),
        )
        nfev += f
        ends[k], jacs[k] = y[:n], y[flow.I_PHI : flow.I_LOGDET].reshape(n, n)
        log_dets[k] = y[flow.I_LOGDET]
        if sensitivities:
            s = y[flow.I_S : flow.I_DXDZ].reshape(n, 3).copy()
            # t_k = s_k f 2 pi / omega moves with omega: dt_k / domega = -t_k / omega
            f1, _ = nlink._velocity(model, t[k + 1], ends[k], *params.as_tuple())
            s[:, 2] -= f1 * t[k + 1] / params.omega
            if k > 0:
                f0, _ = nlink._velocity(model, t[k], nodes[k], *params.as_tuple())
                s[:, 2] += jacs[k] @ f0 * t[k] / params.omega
            sens[k], x[k] = s, y[flow.I_X]
            dx_dz[k], z_int[k] = y[flow.I_DXDZ : flow.I_DXDP], y[flow.I_MEAN : flow.I_MEAN + n]
        if model_sensitivities:
            sens_q[k] = y[flow.I_SQ : flow.I_DXDQ].reshape(n, flow.P)
    seg = ChainSegments(mesh, ends, jacs, log_dets, nfev, model_sensitivities=sens_q)
    if sensitivities:
        seg.sensitivities, seg.x, seg.dx_dz, seg.z_integral = sens, x, dx_dz, z_int
    return seg


def residual(seg, nodes, kind, center):
    """The shooting conditions r (K N) of the module's docstring."""
    nodes = np.asarray(nodes, dtype=float).reshape(seg.ends.shape)
    following = np.roll(nodes, -1, axis=0)
    following[-1] = nlink._reflect(nodes[0], center) if kind == "symmetric" else nodes[0]
    return (seg.ends - following).ravel()


def jacobian(seg, kind):
    """dr / d(nodes): M_k on the diagonal, -I beside it, and dS = -I (symmetric) or I
    closing the cycle."""
    K, n = seg.ends.shape
    J = np.zeros((K * n, K * n))
    eye = np.eye(n)
    for k in range(K):
        rows, j = slice(k * n, (k + 1) * n), (k + 1) % K
        J[rows, k * n : (k + 1) * n] += seg.jacobians[k]
        J[rows, j * n : (j + 1) * n] += eye if (k == K - 1 and kind == "symmetric") else -eye
    return J


def noise_floor(seg, integ):
    """The residual the integration's own errors produce: each segment's local tolerance
    amplified by its growth (nlink._conditions's for one segment)."""
    grow = np.maximum(1.0, np.linalg.norm(seg.jacobians, 2, axis=(1, 2)))
    local = integ["rtol"] * np.max(np.abs(seg.ends), axis=1) + integ["atol"]
    return float(np.max(local * grow))


def newton(model, params, nodes, kind, center, mesh, integ):
    """Damped Newton on the conditions from ``nodes`` (the step halved, at most 10 times,
    until the residual decreases).  Returns (nodes, residual, iterations, converged,
    message)."""
    nodes = np.asarray(nodes, dtype=float).ravel().copy()

    def conditions(u):
        seg = evaluate(model, params, u, kind, mesh, integ, sensitivities=False)
        return residual(seg, u, kind, center), jacobian(seg, kind), noise_floor(seg, integ)

    r, J, noise = conditions(nodes)
    norm = float(np.max(np.abs(r)))
    for it in range(integ["max_iter"] + 1):
        if norm <= (max(1e-10, noise) if integ["tol"] is None else integ["tol"]):
            return nodes, norm, it, True, "converged"
        if it == integ["max_iter"] or not math.isfinite(norm):
            break
        try:
            step = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            return nodes, norm, it, False, "the shooting Jacobian is singular"
        lam = 1.0
        for _ in range(11):
            trial = nodes + lam * step
            tr, tJ, tnoise = conditions(trial)
            tnorm = float(np.max(np.abs(tr)))
            if tnorm < norm:
                break
            lam /= 2
        else:
            return nodes, norm, it, False, f"Newton stalled at residual {norm:.2e}"
        nodes, r, J, noise, norm = trial, tr, tJ, tnoise, tnorm
    return (
        nodes,
        norm,
        integ["max_iter"],
        False,
        (f"no convergence in {integ['max_iter']} Newton iterations (residual {norm:.2e})"),
    )


def sample_nodes(model, params, nodes, kind, mesh, new_mesh, integ):
    """The states at the nodes of ``new_mesh``, each integrated from the latest node of
    ``mesh`` at or before it."""
    flow, n = model.package.flow, model.n_links
    nodes = np.asarray(nodes, dtype=float).reshape(mesh.K, n)
    t_old, t_new = node_times(params, kind, mesh), node_times(params, kind, new_mesh)[:-1]
    out = np.empty((len(t_new), n))
    for i, t in enumerate(t_new):
        k = min(max(int(np.searchsorted(t_old, t, side="right")) - 1, 0), mesh.K - 1)
        if t - t_old[k] <= 1e-14 * max(1.0, t):
            out[i] = nodes[k]
            continue
        y, _ = nlink._integrate(
            model,
            params,
            nodes[k],
            t,
            flow.STATE,
            integ["rtol"],
            integ["atol"],
            integ["max_steps"],
            t0=float(t_old[k]),
        )
        out[i] = y[:n]
    return out


def mesh_for_growth(model, params, nodes, kind, mesh, integ):
    """A mesh whose segments each strain by about GROWTH_TARGET and the states at its
    nodes, from the trajectory pieces through ``nodes`` on ``mesh`` (shooting.mesh_for_growth
    in N dimensions): the interval cut into PROBE equal pieces (finer where one strains
    by more than GROWTH_MAX), consecutive pieces merged while their ``strain`` stays
    below log GROWTH_TARGET."""
    probe = PROBE
    while True:
        fine = Mesh.uniform(probe)
        fine_nodes = sample_nodes(model, params, nodes, kind, mesh, fine, integ)
        seg = evaluate(model, params, fine_nodes, kind, fine, integ, sensitivities=False)
        g = strain(seg)
        if g.max() <= math.log(GROWTH_MAX) or probe >= MAX_SEGMENTS:
            break
        probe *= 4
    keep, new = coarsen(fine, g)
    return new, fine_nodes[keep]


def strain(seg):
    """Each segment's log growth log ||M_k|| and log contraction -log det M_k: a segment's
    monodromy is exact only to the integration's tolerance, so a direction that shrinks
    far below its largest is lost; Liouville recovers the smallest multiplier (all but it
    for N = 2, where the contraction counts as shooting's ``strain`` weights it: a decay
    of DECAY_TARGET as a growth of GROWTH_TARGET), and for N > 2 the others are kept by
    counting the contraction in full."""
    n = seg.ends.shape[1]
    weight = 1.0 if n > 2 else math.log(GROWTH_TARGET) / -math.log(DECAY_TARGET)
    grow = np.log(np.maximum(1.0, np.linalg.norm(seg.jacobians, 2, axis=(1, 2))))
    return grow + weight * np.maximum(0.0, -seg.log_dets)


def growth_mismatch(seg):
    """Whether the mesh no longer fits the orbit's strain: a segment strains by more than
    5 GROWTH_TARGET, or the whole interval needs fewer than half the segments."""
    g = strain(seg)
    need = max(1, math.ceil(g.sum() / math.log(GROWTH_TARGET)))
    return bool(g.max() > math.log(5 * GROWTH_TARGET) or (seg.mesh.K > 1 and need < seg.mesh.K / 2))


@dataclass
class ChainShooting:
    """The nodes (K x N) and mesh behind an orbit of nshooting."""

    nodes: np.ndarray
    mesh: Mesh


def orbit(
    model,
    params,
    branch,
    kind,
    center,
    nodes,
    mesh,
    integ,
    iterations=0,
    message="converged",
    converged=True,
    other_center=None,
    max_residual=MAX_RESIDUAL,
):
    """The ChainOrbit at converged ``nodes`` on ``mesh``: its N multipliers from the
    segments' product, X, the means, the error estimates (as nlink's: the Newton
    correction left and X's first-order response to the residual) and the stability.
    ``other_center``: the other branch's theta mean (a periodic orbit nearer it is not
    this branch's; None: not checked)."""
    n, T = model.n_links, params.period
    nodes = np.asarray(nodes, dtype=float).reshape(mesh.K, n)
    nan = np.full(n, np.nan)
    phase, logs, M, X, x_error, log_error, z_mean = (
        nan.astype(complex),
        nan,
        np.full((n, n), np.nan),
        math.nan,
        math.nan,
        math.nan,
        nan,
    )
    res = math.nan
    if converged:
        seg = evaluate(model, params, nodes, kind, mesh, integ)
        r = residual(seg, nodes, kind, center)
        res = float(np.max(np.abs(r)))
        if res > max_residual:
            converged, message = (
                False,
                (
                    f"residual {res:.1e} above {max_residual:g}: the "
                    f"integration is too loose for this orbit "
                    f"(tighten rtol)"
                ),
            )
    if converged:
        squared = kind == "symmetric"
        phase, logs = seg.floquet(squared)
        P, s = seg.product()
        with np.errstate(over="ignore", invalid="ignore"):
            M = (P @ P) * math.exp(min(2 * s, 709.0)) if squared else P * math.exp(min(s, 709.0))
        X, dX_dz = nlink.period_x(
            model, params, nodes[0], kind, float(np.sum(seg.x)), seg.dx_dz.ravel(), integ
        )
        # the means: exactly (theta_c, 0, ..., 0) by the symmetry, else the flow's
        z_mean = np.zeros(n) if squared else np.sum(seg.z_integral, axis=0) / T
        if squared:
            z_mean[0] = center
        noise = noise_floor(seg, integ)
        try:
            J = jacobian(seg, kind)
            delta = np.linalg.solve(J, r)
            w = np.linalg.solve(J.T, np.pad(dX_dz, (0, J.shape[0] - len(dX_dz))))
            log_error = float(noise + np.max(np.abs(delta)))
            x_error = float(abs(w @ r) + noise * np.sum(np.abs(w)))
        except np.linalg.LinAlgError:
            log_error = x_error = math.inf
        if not np.all(np.isfinite(logs)):
            converged, message = False, "the Floquet multipliers are not representable"
        elif (
            kind == "periodic"
            and other_center is not None
            and (abs(wrap_angle(z_mean[0] - center)) > abs(wrap_angle(z_mean[0] - other_center)))
        ):
            converged, message = (
                False,
                (
                    f"the orbit found has theta mean {z_mean[0]:.4g}, "
                    f"nearer the other branch's centre "
                    f"{other_center:.4g}: not the {branch} orbit"
                ),
            )
    if not converged:
        X, z_mean, phase, logs = math.nan, nan, nan.astype(complex), nan
    mult = multipliers(phase, logs)
    z0 = nodes[0].copy()
    z0[0] = wrap_angle(z0[0], center)
    stability, margin, stable, rho = nlink.classify_stability(converged, logs, mult, log_error)
    return nlink.ChainOrbit(
        params,
        branch,
        z0,
        T,
        mult,
        rho,
        stable,
        float(z_mean[0]),
        float(z_mean[1]),
        X / T,
        X,
        res,
        iterations,
        converged,
        message,
        M,
        kind,
        float(logs[0]),
        logs.copy(),
        mesh.K,
        ChainShooting(nodes, mesh),
        stability,
        margin,
        log_error,
        x_error if converged else math.nan,
        model=model,
        state_names=model.state_names,
        z_mean=z_mean,
    )


def find_orbit(
    params,
    branch="forward",
    guess=None,
    method=None,
    segments=None,
    tol=None,
    max_iter=30,
    rtol=1e-11,
    atol=1e-13,
    homotopy_steps=12,
    max_steps=200_000,
    *,
    model,
):
    """A periodic orbit of ``model``'s branch by multiple shooting where single shooting
    (nlink.find_orbit) does not converge.

    ``segments``: None, nlink's single shooting first and, where it fails, the orbit
    followed from beta / homotopy_steps up to beta, each step's mesh re-placed for the
    orbit's growth (mesh_for_growth) and Newton solved on it; an integer K, K equal
    segments from ``guess`` (or the static equilibrium) and no homotopy.  The other
    arguments as nlink.find_orbit's; the orbit's ``segments`` says how many were used."""
    model, params = nlink.as_model(model), nlink.as_params(params)
    n = model.n_links
    if segments is not None:
        segments = validate.integer("segments", segments, 1, MAX_SEGMENTS)
    single = nlink.find_orbit(
        params,
        branch,
        guess,
        method,
        tol,
        max_iter,
        rtol,
        atol,
        homotopy_steps if segments is None else 0,
        max_steps,
        model=model,
    )
    if segments is None and single.converged:
        single.shooting = ChainShooting(single.z0[None, :].copy(), SINGLE)
        return single
    method = single.method
    integ = {"tol": tol, "max_iter": max_iter, "rtol": rtol, "atol": atol, "max_steps": max_steps}
    equilibrium = nlink.static_equilibrium(model, params.gamma, branch)
    other = nlink.static_equilibrium(
        model, params.gamma, "forward" if branch == "backward" else "backward"
    )
    center = float(equilibrium[0])
    guess = None if guess is None else validate.point("guess", guess, n)
    start = equilibrium if guess is None else guess
    if segments is not None:
        mesh = Mesh.uniform(segments)
        try:
            nodes = sample_nodes(model, params, start[None, :], method, SINGLE, mesh, integ)
            nodes, _, its, ok, message = newton(model, params, nodes, method, center, mesh, integ)
        except IntegrationError as exc:
            nodes, its, ok, message = np.tile(start, (segments, 1)), 0, False, str(exc)
        return orbit(
            model,
            params,
            branch,
            method,
            center,
            nodes,
            mesh,
            integ,
            its,
            message,
            ok,
            float(other[0]),
        )
    return _follow(
        model, params, branch, method, center, float(other[0]), guess, integ, homotopy_steps, single
    )


def _follow(model, params, branch, method, center, other_center, guess, integ, steps, single):
    """The orbit followed in beta from beta / steps (single shooting there, from ``guess``
    or as nlink.find_orbit starts), the mesh re-placed for the growth at each step; a step
    that fails is halved (down to 1/64 of the first).  ``single``: the single-shooting
    orbit, returned where this fails too."""
    first = params.replace(beta=params.beta / steps)
    o = nlink.find_orbit(
        first,
        branch,
        guess,
        method,
        integ["tol"],
        integ["max_iter"],
        integ["rtol"],
        integ["atol"],
        steps,
        integ["max_steps"],
        model=model,
    )
    if not o.converged:
        return single
    nodes, mesh, beta, h = o.z0[None, :].copy(), SINGLE, first.beta, first.beta
    total = o.iterations
    while beta < params.beta:
        b = min(params.beta, beta + h)
        p = params.replace(beta=b)
        try:
            new_mesh, trial = mesh_for_growth(model, p, nodes, method, mesh, integ)
            trial, _, its, ok, message = newton(model, p, trial, method, center, new_mesh, integ)
        except IntegrationError as exc:
            ok, message = False, str(exc)
        if ok:
            nodes, mesh, beta, total = trial, new_mesh, b, total + its
            h = min(2 * h, params.beta / steps)
            continue
        h /= 2
        if h < params.beta / steps / 64:
            single.message += f"; multiple shooting stopped at beta = {beta:g} ({message})"
            return single
    return orbit(
        model,
        params,
        branch,
        method,
        center,
        nodes,
        mesh,
        integ,
        total,
        "converged (multiple shooting, followed from small beta)",
        True,
        other_center,
    )
