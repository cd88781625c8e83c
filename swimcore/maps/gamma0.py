"""gamma -> 0: the stability surface gamma_c(beta, omega) of a symmetric orbit as gamma
falls to 0, the crossing at each of its points, its codimension-2 points and the scaling
laws that hold along it (the paper's closing question, Sec. 4: "the dynamics at
gamma -> 0 needs further investigation").

gamma_c is the root of ln rho(gamma) = 0 (rho the spectral radius of the orbit's
monodromy, from ``find_orbit``) in ln gamma, by Brent's method: a surface that falls by
decades (gamma_c ~ 2e-3 at beta 6, omega 0.5 and 1e-5 at omega 0.28) is continued in
ln gamma, where it is smooth, with no parameter step to shrink.  Along a line of the
family (one of beta, omega fixed, the other stepping) each root is bracketed from the
secant predictor of the two before it in (ln x, ln gamma_c); without one, from
GAMMA_FLOOR up in half decades, so that the first loss of stability from gamma = 0 is
found.  At each root the crossing is read from the multipliers
(``crossing.crossing``: +1, -1 or a complex pair; for a pitchfork its criticality from
the cubic normal-form coefficient), and the orbit's closest approach to theta = +-pi/2
is checked (``Orbit.unresolved``: where rounding decides the orbit, the root is flagged,
not reported as a plain number).

The two-parameter continuation of ``bifurcations.curves`` (pseudo-arclength in the
parameters themselves) follows the same surface as a curve, into gamma_c ~ 3e-7 at
beta 6 (omega 0.2158; docs/gamma0_curve.py), its corrector quadratic since the test
function's derivatives resolve its scale, which shrinks with gamma; the lines here are
roots in ln gamma, which need no start on the surface.
"""

import itertools
import math

import numpy as np
from scipy.optimize import brentq

from ..bifurcations.crossing import crossing
from ..bifurcations.normal_form import decided_criticality
from ..common import validate
from ..dynamics import shooting
from ..dynamics.floquet import multipliers
from ..dynamics.orbits import CENTERS, find_orbit
from ..model.params import as_params

#: the smallest gamma searched: below it no root is looked for (at beta / omega ~ 30 and
#: more the orbits near gamma = 0 sit on the equilibria theta = +-pi/2, Orbit.unresolved)
GAMMA_FLOOR = 1e-8
#: the largest gamma searched for the first loss of stability
GAMMA_CEILING = 10.0
#: the relative accuracy of a root in gamma
ROOT_RTOL = 1e-10

#: The scaling laws, fixed before any curve was computed.  A law is fitted by
#: least squares of ln gamma_c against ln x ("power": gamma_c ~ x^p) or against x
#: ("exponential": gamma_c ~ exp(p x), with x = beta / omega, the equilibrium passage's
#: contraction at gamma = 0 being exponential in it) on the resolved roots with gamma_c in
#: SCALING_WINDOW (below the paper's gammas, above the guard's reach).  It "holds" over a
#: contiguous run of at least SCALING_MIN_POINTS roots spanning SCALING_MIN_DECADES in
#: gamma_c on which every local slope (of successive roots) lies within SCALING_TOLERANCE
#: (relative) of the run's fitted slope; the longest such run (then the widest in x) is
#: reported, with the slope's standard error and the local slopes' range.
SCALING_WINDOW = (1e-6, 1e-2)
SCALING_MIN_POINTS = 4
SCALING_MIN_DECADES = 1.0
SCALING_TOLERANCE = 0.1


def _orbit(params, branch, guess=None):
    return find_orbit(params, branch, guess=guess)


def _kind(half):
    """The bifurcation of the symmetric branch from the half-period multiplier nearest the
    unit circle (docs/design.md, 'Symmetry'): M_half -> +1 pitchfork, -1 fold, +-i period
    doubling, another complex pair Neimark-Sacker."""
    k = int(np.argmin(np.abs(half.log_moduli)))
    mu = complex(half.values[k])
    if abs(mu.imag) > 1e-6:
        return "period_doubling" if abs(mu.real) < 1e-3 else "neimark_sacker"
    return "pitchfork" if mu.real > 0 else "fold"


def gamma_c(params, branch="backward", guess=None, floor=GAMMA_FLOOR, ceiling=GAMMA_CEILING):
    """The loss of stability in gamma of the symmetric orbit of ``branch`` at
    (params.beta, params.omega): from the bracket around ``guess`` when given (doubling
    out from it), else the first from gamma = ``floor`` up in half decades to ``ceiling``.

    Returns a dict: "gamma_c" (None where none is found), "status" ("found",
    "stable throughout", "unstable at the floor", "not converged", "unresolved"), the
    crossing ("type", "multiplier", "multipliers", the criticality), "unresolved" (the
    guard's reason or None), "evaluations"."""
    params = as_params(params)
    validate.choice("branch", branch, tuple(CENTERS))
    floor = validate.positive("floor", floor)
    ceiling = validate.positive("ceiling", ceiling)
    memo = {"z": None, "n": 0}

    def log_rho(g):
        memo["n"] += 1
        o = _orbit(params.replace(gamma=float(g)), branch, memo["z"])
        if not o.converged:
            o = _orbit(params.replace(gamma=float(g)), branch)
        if not o.converged:
            raise _NoOrbit(o.message)
        memo["z"] = o.z0
        return o.log_spectral_radius, o

    out = {
        "beta": params.beta,
        "omega": params.omega,
        "gamma_c": None,
        "type": None,
        "multiplier": None,
        "unresolved": None,
    }
    try:
        bracket = _bracket(log_rho, guess, floor, ceiling)
    except _NoOrbit as exc:
        return {**out, "status": "not converged", "message": str(exc), "evaluations": memo["n"]}
    if isinstance(bracket, str):
        return {**out, "status": bracket, "evaluations": memo["n"]}
    (a, fa), (b, fb) = bracket
    # the bracket's own values at its ends: re-evaluated from another warm start, an end
    # within rounding of the root (a guess that is the root) can change sign
    known = {math.log(a): fa, math.log(b): fb}

    def f(lg):
        return known[lg] if lg in known else log_rho(math.exp(lg))[0]

    try:
        root = math.exp(brentq(f, math.log(a), math.log(b), xtol=ROOT_RTOL, rtol=ROOT_RTOL))
        _, o = log_rho(root)
    except _NoOrbit as exc:
        return {**out, "status": "not converged", "message": str(exc), "evaluations": memo["n"]}
    res = o.shooting
    seg = shooting.evaluate(o.params, res.nodes, "symmetric", res.mesh)
    sp = {
        "nodes": res.nodes.ravel().tolist(),
        "mesh": list(res.mesh.fractions),
        "type": _kind(multipliers(seg.log_monodromy())),
    }
    cr = crossing(o.params, sp, branch)
    out.update(
        {
            "gamma_c": root,
            "type": sp["type"],
            **cr,
            **_criticality(o.params, sp["type"], cr, branch),
            "unresolved": o.unresolved,
            "status": "unresolved" if o.unresolved else "found",
            "evaluations": memo["n"],
        }
    )
    return out


def _criticality(params, kind, cr, branch):
    """A pitchfork's criticality and the method that decided it (the normal form, else the
    flow beside the transition in gamma: normal_form.decided_criticality); a crossing
    other than a pitchfork has none."""
    if kind != "pitchfork":
        return {"criticality": None, "criticality_method": None}
    return decided_criticality(params, "gamma", params.gamma, cr["normal_form_criticality"], branch)


class _NoOrbit(RuntimeError):
    """find_orbit did not converge at a gamma of the search."""


def _bracket(log_rho, guess, floor, ceiling):
    """((a, ln rho(a)), (b, ln rho(b))) with ln rho < 0 at a < b and > 0 at b, or the
    reason there is none."""
    if guess is not None and floor < guess < ceiling:
        g = float(guess)
        f = log_rho(g)[0]
        step = 2.0
        lo, hi = (g, f), (g, f)
        while lo[1] >= 0 and lo[0] > floor:  # down until stable
            hi, x = lo, max(lo[0] / step, floor)
            lo = (x, log_rho(x)[0])
        while hi[1] <= 0 and hi[0] < ceiling:  # up until unstable
            lo, x = hi, min(hi[0] * step, ceiling)
            hi = (x, log_rho(x)[0])
        if lo[1] < 0 < hi[1]:
            return lo, hi
    prev = (floor, log_rho(floor)[0])
    if prev[1] >= 0:
        return "unstable at the floor"
    for x in np.geomspace(floor, ceiling, int(round(2 * math.log10(ceiling / floor))) + 1)[1:]:
        cur = (float(x), log_rho(float(x))[0])
        if cur[1] > 0:
            return prev, cur
        prev = cur
    return "stable throughout"


def surface_line(fixed, over, values, branch="backward"):
    """gamma_c along a line of the family: ``fixed`` = {the other of beta, omega: value},
    ``over`` = "beta" or "omega" stepping through ``values`` in the order given (the
    first from the floor up, each next from the secant predictor in (ln x, ln gamma_c)).
    Returns the list of gamma_c dicts (with ``over``'s value); it ends at the first value
    without a root (stepping on, omega down or beta up, gamma_c falls below the floor and
    the orbits get harder: ln rho ~ 1e3, hundreds of shooting segments)."""
    validate.choice("over", over, ("beta", "omega"))
    other = "omega" if over == "beta" else "beta"
    base = as_params({"beta": 1.0, "gamma": 0.0, "omega": 1.0, other: fixed[other]})
    out = []
    for x in values:
        found = [r for r in out if r["gamma_c"] is not None]
        guess = None
        if len(found) >= 2:
            (x1, g1), (x2, g2) = ((r[over], r["gamma_c"]) for r in found[-2:])
            s = (math.log(g2) - math.log(g1)) / (math.log(x2) - math.log(x1))
            guess = math.exp(math.log(g2) + s * (math.log(x) - math.log(x2)))
        elif found:
            guess = found[-1]["gamma_c"]
        out.append(gamma_c(base.replace(**{over: float(x)}), branch, guess))
        if out[-1]["gamma_c"] is None:
            break
    return out


def scaling_fit(
    x,
    y,
    law="power",
    window=SCALING_WINDOW,
    tolerance=SCALING_TOLERANCE,
    min_points=SCALING_MIN_POINTS,
    min_decades=SCALING_MIN_DECADES,
):
    """Fit y ~ x^p ("power") or y ~ exp(p x) ("exponential") where it holds (the criterion
    above SCALING_WINDOW).  Returns {"law", "holds", "slope", "slope_error" (standard
    error), "local_slopes" ([min, max]), "range" ([x_lo, x_hi]), "gamma_range", "points"};
    slope etc. None where it holds nowhere."""
    validate.choice("law", law, ("power", "exponential"))
    x, y = np.asarray(x, float), np.asarray(y, float)
    keep = np.isfinite(x) & np.isfinite(y) & (y >= window[0]) & (y <= window[1]) & (x > 0)
    order = np.argsort(x[keep])
    xs, ys = x[keep][order], y[keep][order]
    u, v = (np.log(xs) if law == "power" else xs), np.log(ys)
    best = None
    n = len(u)
    for i in range(n):
        for j in range(i + min_points, n + 1):
            uu, vv = u[i:j], v[i:j]
            if abs(vv[-1] - vv[0]) / math.log(10) < min_decades or np.ptp(uu) == 0:
                continue
            fit = _line(uu, vv)
            local = np.diff(vv) / np.diff(uu)
            if np.all(np.abs(local - fit[0]) <= tolerance * abs(fit[0])):
                key = (j - i, uu[-1] - uu[0])
                if best is None or key > best[0]:
                    best = (key, i, j, fit, local)
    out = {
        "law": law,
        "holds": best is not None,
        "window": list(window),
        "tolerance": tolerance,
        "points": int(n),
    }
    if best is None:
        return {
            **out,
            "slope": None,
            "slope_error": None,
            "local_slopes": None,
            "range": None,
            "gamma_range": None,
        }
    _, i, j, (p, err), local = best
    return {
        **out,
        "slope": float(p),
        "slope_error": float(err),
        "local_slopes": [float(local.min()), float(local.max())],
        "range": [float(xs[i]), float(xs[j - 1])],
        "gamma_range": [float(min(ys[i], ys[j - 1])), float(max(ys[i], ys[j - 1]))],
        "points": int(j - i),
    }


def elasticities(line, over):
    """d ln x / d ln gamma_c between successive resolved roots of a line of the family (x
    = ``over``: the transition's sensitivity to gamma, |e| > 1 where a relative change of
    gamma moves the transition by more): {"gamma_c" (the pairs' geometric means),
    "elasticity"}."""
    pts = [r for r in line if r["gamma_c"] is not None and not r["unresolved"]]
    x = np.log([r[over] for r in pts])
    g = np.log([r["gamma_c"] for r in pts])
    with np.errstate(divide="ignore", invalid="ignore"):
        e = np.diff(x) / np.diff(g)
    return {"gamma_c": np.exp((g[1:] + g[:-1]) / 2).tolist(), "elasticity": e.tolist()}


def _line(u, v):
    """Least-squares slope of v against u and its standard error."""
    A = np.vstack([u, np.ones_like(u)]).T
    coef, *_ = np.linalg.lstsq(A, v, rcond=None)
    r = v - A @ coef
    dof = max(len(u) - 2, 1)
    s2 = float(r @ r) / dof
    err = math.sqrt(s2 / float(np.sum((u - u.mean()) ** 2)))
    return float(coef[0]), err


def codim2(line, over):
    """The codimension-2 points along a line of the family (a list of gamma_c dicts in
    order of ``over``): criticality changes (the decided criticality, by the normal form or
    the flow beside the transition (``_criticality``), differs between two decided roots,
    undecided roots between skipped), changes of the crossing multiplier, and
    extrema of gamma_c along the line (where d gamma_c / d over = 0: the fixed-gamma
    stability boundary turns there, a nose of it).  Each located between two roots."""
    pts = [r for r in line if r["gamma_c"] is not None and not r["unresolved"]]
    out = []

    decided = [r for r in pts if r.get("criticality") in ("subcritical", "supercritical")]
    for a, b in itertools.pairwise(decided):
        if a["criticality"] != b["criticality"]:
            out.append(
                {
                    "type": "criticality change",
                    "between": [a[over], b[over]],
                    "from": a["criticality"],
                    "to": b["criticality"],
                }
            )
    for a, b in itertools.pairwise(pts):
        if a["multiplier"] != b["multiplier"]:
            out.append(
                {
                    "type": "crossing change",
                    "between": [a[over], b[over]],
                    "from": a["multiplier"],
                    "to": b["multiplier"],
                }
            )
    for a, b, c in zip(pts, pts[1:], pts[2:]):
        d1, d2 = b["gamma_c"] - a["gamma_c"], c["gamma_c"] - b["gamma_c"]
        if d1 * d2 < 0:
            out.append(
                {
                    "type": "nose (extremum of gamma_c)",
                    "between": [a[over], c[over]],
                    "gamma_c": b["gamma_c"],
                    "kind": "maximum" if d1 > 0 else "minimum",
                }
            )
    return out
