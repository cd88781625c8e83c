"""The headline effect (backward faster than forward) to first order in gamma, beyond the
paper (docs/derivation.md, Section 15; derive/paper/speed_difference.py): the prediction,
and its comparison with shooting and Eq. 27 as a "findings beyond the paper" row."""

import math

from generated import asymptotic as gen_asym

from ..dynamics.orbits import find_orbit
from ..model.params import Params, as_params
from .harmonic import asymptotic_speed

#: where the comparison is made: (beta -> 0, gamma / beta = 1/2) at omega = 10, the paper's
#: regime (gamma << beta << 1 < omega), and points of Fig. 5(a), (b), (c)
POINTS = (
    ("scaling gamma/beta = 1/2", Params(0.4, 0.2, 10.0)),
    ("scaling gamma/beta = 1/2", Params(0.2, 0.1, 10.0)),
    ("scaling gamma/beta = 1/2", Params(0.1, 0.05, 10.0)),
    ("paper's regime", Params(0.1, 0.001, 10.0)),
    ("paper's regime", Params(0.1, 0.001, 20.0)),
    ("Fig. 5(a)", Params(1.0, 0.06, 2.0)),
    ("Fig. 5(a)", Params(1.0, 0.06, 5.0)),
    ("Fig. 5(a)", Params(1.0, 0.06, 10.0)),
    ("Fig. 5(a)", Params(1.0, 0.06, 30.0)),
    ("Fig. 5(b)", Params(2.0, 0.3, 3.0)),
    ("Fig. 5(b)", Params(2.0, 0.3, 10.0)),
    ("Fig. 5(b)", Params(2.0, 0.3, 30.0)),
    ("Fig. 5(c)", Params(0.5, 0.1, 2.0)),
    ("Fig. 5(c)", Params(1.0, 0.1, 2.0)),
    ("Fig. 5(c)", Params(2.0, 0.1, 2.0)),
)


def first_order_speed(params):
    """The mean speeds to first order in gamma: {"V0", "V1", "forward", "backward",
    "difference"} with V_forward = V0 + gamma V1, V_backward = -V0 + gamma V1 (V0, V1 to
    beta^4) and "difference" D = (|V_b| - |V_f|) / (2 V0) = -gamma V1 / V0."""
    p = as_params(params)
    V0, V1, Vf, Vb, D = (float(x) for x in gen_asym.speed_first_order_gamma(*p.as_tuple()))
    return {"V0": V0, "V1": V1, "forward": Vf, "backward": Vb, "difference": D}


def eq27_difference(params):
    """D of Eq. 27 (both orbits', over the forward one at gamma = 0), as the paper would
    predict the headline effect."""
    p = as_params(params)
    V0 = asymptotic_speed(p.replace(gamma=0.0), "forward")
    return (abs(asymptotic_speed(p, "backward")) - abs(asymptotic_speed(p, "forward"))) / (2 * V0)


def numeric_difference(params, rtol=1e-13, atol=1e-15, tol=1e-12):
    """D = (|V_b| - |V_f|) / (2 V_0) by shooting (swimcore.find_orbit), V_0 the forward V at
    gamma = 0; raises RuntimeError where an orbit is not found."""
    p = as_params(params)
    V = []
    for branch, q in (("backward", p), ("forward", p), ("forward", p.replace(gamma=0.0))):
        o = find_orbit(q, branch, rtol=rtol, atol=atol, tol=tol)
        if not o.converged:
            raise RuntimeError(f"no {branch} orbit at {q}: {o.message}")
        V.append(o.V)
    return (abs(V[0]) - abs(V[1])) / (2 * V[2])


def comparison(points=POINTS):
    """Rows {"where", "beta", "gamma", "omega", "numeric", "eq27", "first_order",
    "err_eq27", "err_first_order"} (relative errors of D against shooting)."""
    rows = []
    for where, p in points:
        D = numeric_difference(p)
        e27, e1 = eq27_difference(p), first_order_speed(p)["difference"]
        rows.append(
            {
                "where": where,
                "beta": p.beta,
                "gamma": p.gamma,
                "omega": p.omega,
                "numeric": D,
                "eq27": e27,
                "first_order": e1,
                "err_eq27": abs(e27 / D - 1),
                "err_first_order": abs(e1 / D - 1),
            }
        )
    return rows


def _within(rows, key, bound):
    return sum(r[key] <= bound for r in rows)


def findings(points=POINTS):
    """The "findings beyond the paper" row of the headline effect's asymptotics:
    {"markdown": a table and a summary, "rows": comparison(points), "within": {form:
    {"5 %": n, "20 %": n}}, "points": len(points)}."""
    rows = comparison(points)
    lines = [
        "| where | beta | gamma | omega | D numeric | Eq. 27 (error) | first order in "
        "gamma (error) |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['where']} | {r['beta']:g} | {r['gamma']:g} | {r['omega']:g} | "
            f"{r['numeric']:.5g} | {r['eq27']:.4g} ({100 * r['err_eq27']:.3g} %) | "
            f"{r['first_order']:.5g} ({100 * r['err_first_order']:.3g} %) |"
        )
    within = {
        k: {"5 %": _within(rows, k, 0.05), "20 %": _within(rows, k, 0.2)}
        for k in ("err_eq27", "err_first_order")
    }
    n = len(rows)
    worst = max(r["err_first_order"] for r in rows)
    summary = (
        f"The backward/forward difference D = (|V_b| - |V_f|) / (2 V_0): Eq. 27 is within "
        f"5 % at {within['err_eq27']['5 %']} and within 20 % at "
        f"{within['err_eq27']['20 %']} of {n} points; the expansion to first order in "
        f"gamma (V0 + gamma V1 to beta^4) at {within['err_first_order']['5 %']} and "
        f"{within['err_first_order']['20 %']} (largest error {100 * worst:.3g} %)."
    )
    md = summary + "\n\n" + "\n".join(lines) + "\n"
    if not math.isfinite(worst):
        raise RuntimeError("a prediction of D is not finite")
    return {
        "markdown": md,
        "rows": rows,
        "points": n,
        "within": {"eq27": within["err_eq27"], "first_order": within["err_first_order"]},
    }
