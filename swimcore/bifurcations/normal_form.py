"""Criticality of a symmetry-breaking pitchfork from its cubic normal-form coefficient.

A symmetric orbit is a fixed point of the half-period map H(z) = S F_half(z), with
dH = -M_half, and F = H o H.  At a pitchfork M_half q = q, so H has the multiplier -1:
the pitchfork of F is a flip of H, and the asymmetric orbits are H's period-2 points.
On H's centre manifold, eta -> -(1 + mu) eta + c eta^3 with (Kuznetsov, Elements of
Applied Bifurcation Theory, Sec. 5.4)

    c = <p, C(q, q, q)> / 6 + <p, B(q, (I - A)^{-1} B(q, q))> / 2,
    A = dH,  A q = -q,  A^T p = -p,  <p, q> = 1,

B and C the second and third derivatives of H.  Then H^2: eta -> (1 + 2 mu) eta - 2 c eta^3,
so the period-2 points (the asymmetric orbits) lie where mu / c > 0: for c > 0 on the side
where the symmetric orbit is unstable in q (supercritical), for c < 0 on the side where
it is stable (subcritical).  B and C are central differences of H; the coefficient is
computed at halving step sizes until two successive ones agree, and the difference of
the best pair (plus rounding) is its error estimate.  The coefficient decides the
criticality only where |c| exceeds DECIDED times its error; closer to zero it is
"undecided", for a second method to decide (the side of the asymmetric branches,
asymmetric.switch_branches; the flow beside the transition, ``simulated_criticality``).
Where the differences of H are not resolved at any step (H strongly contracting onto a
curve, gamma -> 0: H(z + eps q) - H(z) nearly independent of eps) successive steps give
c ~ eps^-3 and an error of 7/8 |c|: undecided, whatever the sign.  The same for a
model of the family in N dimensions (chain_pitchfork_coefficient: H integrated by nlink,
M_half from nshooting's segments).
"""

import math

import numpy as np

from ..common import validate
from ..dynamics import nlink, nshooting, shooting
from ..dynamics.integrate import SUCCESS, run
from ..dynamics.orbits import CENTERS, find_orbit
from ..model.params import PARAM_NAMES, as_params

#: the finite-difference steps (in the units of z, |q| = 1), tried in turn: truncation
#: errors O(eps^2), rounding errors 10 rtol |z| / eps^3 (below 1e-6 at rtol 1e-13 down to
#: 1e-2, 1e-4 at 2.5e-3); smaller steps only where the larger ones disagree (a strongly
#: expanding half map, e.g. the upper boundary of Fig. 3(a))
STEPS = (4e-2, 2e-2, 1e-2, 5e-3, 2.5e-3)
#: the relative difference of two successive steps at which the coefficient has converged
CONVERGED = 1e-3
#: the coefficient decides the criticality only where |c| > DECIDED * its error estimate
DECIDED = 2.0


def decided(c, err):
    """Whether a coefficient ``c`` with error estimate ``err`` decides its sign (both
    known, finite, |c| > DECIDED err)."""
    return (
        c is not None
        and err is not None
        and math.isfinite(c)
        and math.isfinite(err)
        and abs(c) > DECIDED * err
    )


def criticality(c, err):
    """The criticality a coefficient gives: "supercritical" (c > 0), "subcritical" (c < 0)
    where it is decided, else "undecided"."""
    if not decided(c, err):
        return "undecided"
    return "supercritical" if c > 0 else "subcritical"


def _half_map(params, center, rtol, atol):
    t1 = params.period / 2

    def H(z):
        r = run(params, z, t1, rtol=rtol, atol=atol)
        if r["status"] != SUCCESS:
            raise shooting.IntegrationError(r["message"])
        return shooting.symmetry(r["y"][0:2], center)

    return H


def _coefficient(H, z, A, q, p, eps):
    Hz = H(z)
    Bqq = (H(z + eps * q) - 2 * Hz + H(z - eps * q)) / eps**2
    Cqqq = (H(z + 2 * eps * q) - 2 * H(z + eps * q) + 2 * H(z - eps * q) - H(z - 2 * eps * q)) / (
        2 * eps**3
    )
    h2 = np.linalg.solve(np.eye(len(z)) - A, Bqq)
    nh = float(np.linalg.norm(h2))
    if nh == 0.0:
        Bqh = np.zeros(len(z))
    else:
        h = h2 / nh
        Bqh = (
            nh
            * (
                H(z + eps * (q + h))
                - H(z + eps * (q - h))
                - H(z - eps * (q - h))
                + H(z - eps * (q + h))
            )
            / (4 * eps**2)
        )
    return float(p @ Cqqq / 6 + p @ Bqh / 2)


def _converged(coefficient, rounding):
    """The coefficient at the STEPS in turn, until two successive ones agree to CONVERGED:
    (value, error) of the pair with the smallest error estimate, |difference| + the
    rounding error rounding / eps^3 of the smaller step."""
    best, prev = (math.nan, math.inf), coefficient(STEPS[0])
    for eps in STEPS[1:]:
        c = coefficient(eps)
        err = abs(c - prev) + rounding / eps**3
        if err < best[1]:
            best = (c, err)
        if abs(c - prev) <= CONVERGED * abs(c):
            break
        prev = c
    return best


def pitchfork_coefficient(params, special_point, branch, rtol=1e-13, atol=1e-15):
    """The normal-form coefficient c of a pitchfork of the symmetric orbit of ``branch``
    (``special_point`` as found by continuation: its "nodes" and "mesh"), its error, and
    the criticality it gives: {"criticality_coefficient", "criticality_coefficient_error",
    "normal_form_criticality": "subcritical" | "supercritical" | "undecided"}."""
    params = as_params(params)
    nodes, fractions = validate.special_point("special_point", special_point)
    center = CENTERS[validate.choice("branch", branch, tuple(CENTERS))]
    rtol, atol = validate.tolerances(rtol, atol)
    mesh = shooting.Mesh(fractions)
    try:
        seg = shooting.evaluate(params, nodes, "symmetric", mesh, rtol, atol)
        Mh = seg.log_monodromy().matrix()
        return half_map_coefficient(_half_map(params, center, rtol, atol), nodes[0], Mh, rtol)
    except (shooting.IntegrationError, np.linalg.LinAlgError) as exc:
        return undetermined(exc)


def null_vector(params, special_point, rtol=1e-12, atol=1e-14):
    """q, the unit eigenvector of M_half for the multiplier +1 at the pitchfork
    ``special_point`` (its nodes and mesh, at ``params``): the direction of the
    coordinate eta of the coefficient c (z = z* + eta q).  c / q[0]^2 is the coefficient
    in the coordinate along theta (the first harmonic balance's a0, criticality_hb)."""
    params = as_params(params)
    nodes, fractions = validate.special_point("special_point", special_point)
    seg = shooting.evaluate(params, nodes, "symmetric", shooting.Mesh(fractions), rtol, atol)
    vals, vecs = np.linalg.eig(seg.log_monodromy().matrix())
    q = np.real(vecs[:, int(np.argmin(np.abs(vals - 1.0)))])
    return q / np.linalg.norm(q)


def undetermined(exc):
    """pitchfork_coefficient's result where the coefficient could not be computed."""
    return {
        "criticality_coefficient": None,
        "criticality_coefficient_error": None,
        "normal_form_criticality": f"undetermined ({exc})",
    }


def half_map_coefficient(H, z, Mh, rtol):
    """The coefficient c (module docstring) of the half-period map ``H`` (a function of
    z, N values) at its fixed point ``z`` with dH = -``Mh``, M_half having the multiplier
    +1 (any N: the paper's two links, chain_pitchfork_coefficient's N), integrated at ``rtol``:
    pitchfork_coefficient's dict; raises IntegrationError or LinAlgError."""
    if not np.all(np.isfinite(Mh)):
        raise shooting.IntegrationError("the half-period monodromy is not representable")
    A = -Mh
    vals, vecs = np.linalg.eig(Mh)
    i = int(np.argmin(np.abs(vals - 1.0)))
    q = np.real(vecs[:, i])
    q /= np.linalg.norm(q)
    lvals, lvecs = np.linalg.eig(Mh.T)
    p = np.real(lvecs[:, int(np.argmin(np.abs(lvals - 1.0)))])
    p /= p @ q
    c_fine, err = _converged(
        lambda eps: _coefficient(H, z, A, q, p, eps), 10 * rtol * (1.0 + float(np.max(np.abs(z))))
    )
    return {
        "criticality_coefficient": c_fine,
        "criticality_coefficient_error": err,
        "normal_form_criticality": criticality(c_fine, err),
    }


def chain_half_map(model, params, center, integ):
    """H(z) = S F_half(z) of ``model`` at ``params`` (one integration over T/2)."""
    flow, t1 = model.package.flow, params.period / 2

    def H(z):
        y, _ = nlink._integrate(
            model, params, z, t1, flow.STATE, integ["rtol"], integ["atol"], integ["max_steps"]
        )
        return nlink._reflect(y[: model.n_links], center)

    return H


def half_segments(model, params, special_point, integ):
    """(nodes, mesh, segments) of the symmetric orbit of ``special_point``."""
    mesh = nshooting.Mesh(tuple(special_point["mesh"]))
    nodes = np.asarray(special_point["nodes"], float).reshape(mesh.K, model.n_links)
    return nodes, mesh, nshooting.evaluate(model, params, nodes, "symmetric", mesh, integ, False)


def chain_pitchfork_coefficient(model, params, special_point, center, rtol=1e-13, atol=1e-15):
    """pitchfork_coefficient for ``model`` of the family (N links): the coefficient c of the
    pitchfork of the symmetric orbit (theta mean ``center``) at ``special_point`` (its
    nodes and mesh, at ``params``), its error estimate and the criticality it gives."""
    integ = {"rtol": rtol, "atol": atol, "max_steps": 200_000}
    try:
        nodes, _, seg = half_segments(model, params, special_point, integ)
        P, s = seg.product()
        with np.errstate(over="ignore", invalid="ignore"):
            Mh = P * math.exp(s) if math.isfinite(s) and s < 709.0 else P * math.nan
        return half_map_coefficient(
            chain_half_map(model, params, center, integ), nodes[0], Mh, rtol
        )
    except (shooting.IntegrationError, np.linalg.LinAlgError) as exc:
        return undetermined(exc)


#: where the integral of theta over the period sits in the integrator's state (run at its
#: STATE level: theta, phi, x, y, then the integrals of theta and phi)
I_THETA_INTEGRAL = 4
#: the smallest start simulated_criticality takes (a hundred times the integration's
#: rounding at rtol 1e-11 and |z| ~ 5)
MIN_START = 5e-9
#: simulated_criticality's defaults: the relative offset of the varied parameter from the
#: pitchfork, the start's distance from the symmetric orbit along its unstable Floquet
#: vector, the distance at which the flow has left the symmetric orbit, the settling
#: tolerance of |F(z) - z|, and the most periods followed
SIMULATION = {
    "offset": 3e-2,
    "start": 1e-5,
    "radius": 0.3,
    "settled": 1e-10,
    "max_periods": 20000,
}


def simulated_criticality(params, vary, value, branch="backward", rtol=1e-11, atol=1e-13, **kw):
    """The criticality of the pitchfork of the symmetric orbit of ``branch`` at ``vary`` =
    ``value`` decided by the flow itself (a second method beside the normal form): on the
    side of the pitchfork where the symmetric orbit is unstable (``vary`` = value (1 -+
    offset)), the stroboscopic map F is iterated from the orbit plus a small multiple of
    its unstable Floquet vector, and each period's mean theta_n is read.  A supercritical
    pitchfork has stable asymmetric orbits on that side, their means c +- a0 with a0 ~
    offset^(1/2): the iterates settle on one (|F(z) - z| < ``settled`` and theta_n steady,
    |theta_n - c| within ``radius`` and clear of the orbit's own).  A subcritical one has
    none there (its unstable asymmetric orbits lie on the stable side): the iterates
    withdraw, |theta_n - c| > ``radius``.

    The distance is measured on the mean, not on z(0): at gamma -> 0 every orbit passes the
    equilibria theta = +-pi/2 at t = 0 (the forward orbit within 5e-3 of the backward one
    at beta 6, omega 0.5).  The start is ``start`` or, where the orbit passes nearer than
    100 ``start`` to an equilibrium, 1 % of that distance (a perturbation as large as the
    distance changes the passage itself: it is not beside the orbit); where that is below
    MIN_START (rounding) the result is undecided.  Returns {"simulated_criticality":
    "subcritical" | "supercritical" | "undecided (why)", "periods", "asymmetry" (the last
    |theta_n - c|), "side" (the varied parameter's value there), "start"}."""
    params = as_params(params)
    vary = validate.choice("vary", vary, PARAM_NAMES)
    center = CENTERS[validate.choice("branch", branch, tuple(CENTERS))]
    for k in kw:
        validate.choice("setting", k, tuple(SIMULATION))
        kw[k] = (
            validate.integer(k, kw[k], 1, 10**7)
            if k == "max_periods"
            else validate.positive(k, kw[k])
        )
    o = {**SIMULATION, **kw}
    out = {"periods": 0, "asymmetry": None, "side": None, "start": None}
    orbit = None
    for sign in (-1.0, 1.0):
        x = value * (1 + sign * o["offset"])
        got = find_orbit(params.replace(**{vary: x}), branch, rtol=rtol, atol=atol)
        if got.converged and got.log_spectral_radius > 0:
            orbit, out["side"] = got, x
            break
    if orbit is None:
        return {**out, "simulated_criticality": "undecided (no unstable symmetric orbit beside)"}
    M = np.asarray(orbit.monodromy, float)
    if not np.all(np.isfinite(M)):
        return {**out, "simulated_criticality": "undecided (monodromy not representable)"}
    start = min(o["start"], 1e-2 * orbit.equilibrium_distance)
    out["start"] = start
    if start < MIN_START:
        return {
            **out,
            "simulated_criticality": (
                f"undecided (the orbit passes within {orbit.equilibrium_distance:.1e} of "
                "theta = +-pi/2: no start beside it above rounding)"
            ),
        }
    vals, vecs = np.linalg.eig(M)
    v = np.real(vecs[:, int(np.argmax(np.abs(vals)))])
    p, T = orbit.params, orbit.params.period

    def period(z):
        r = run(p, z, T, rtol=rtol, atol=atol)
        if r["status"] != SUCCESS:
            raise shooting.IntegrationError(r["message"])
        a = abs(math.remainder(r["y"][I_THETA_INTEGRAL] / T - center, 2 * math.pi))
        return np.array(r["y"][0:2], float), a

    try:
        _, a_orbit = period(orbit.z0)  # the orbit's own mean, as this integration reads it
        z, prev = orbit.z0 + start * v / np.linalg.norm(v), math.nan
        for n in range(1, o["max_periods"] + 1):
            new, a = period(z)
            step = math.hypot(math.remainder(new[0] - z[0], 2 * math.pi), new[1] - z[1])
            z, out["periods"], out["asymmetry"] = new, n, a
            if a > o["radius"]:
                return {**out, "simulated_criticality": "subcritical"}
            steady = abs(a - prev) <= 1e-3 * a
            if step < o["settled"] and steady and a > 10 * (a_orbit + start):
                return {**out, "simulated_criticality": "supercritical"}
            prev = a
    except shooting.IntegrationError as exc:
        return {**out, "simulated_criticality": f"undecided ({exc})"}
    return {**out, "simulated_criticality": f"undecided (neither after {n} periods)"}


def decided_criticality(params, vary, value, normal_form, branch="backward"):
    """The pitchfork's criticality and the method that decided it, given the normal
    form's verdict ``normal_form`` there: the normal form where its coefficient decides
    (DECIDED), else the flow beside the transition (simulated_criticality in ``vary``),
    else undecided.  Returns {"criticality", "criticality_method": "normal form" |
    "simulation" | None, "simulation": simulated_criticality's dict where it ran}."""
    if normal_form in ("subcritical", "supercritical"):
        return {"criticality": normal_form, "criticality_method": "normal form"}
    sim = simulated_criticality(params, vary, value, branch)
    got = sim["simulated_criticality"]
    ok = got in ("subcritical", "supercritical")
    return {
        "criticality": got if ok else "undecided",
        "criticality_method": "simulation" if ok else None,
        "simulation": sim,
    }
