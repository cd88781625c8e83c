"""The claims on the speed: backward faster, amplified, propulsion at gamma = 0, the optima,
Eq. 27 against the numerical speed, gamma's sensitivity (Sec. 3.1, 3.2.3, 4).
"""

import math

import numpy as np

from .rules import (
    _agreement,
    _count,
    _nanmax,
    _nanmin,
    _pct,
    claim,
    finding,
    graded,
    intervals,
    rel,
    threshold,
    vacuous,
)


@claim(
    "backward_faster",
    "Sec. 3.1 (Fig. 5); Sec. 4; abstract",
    "The swimmer goes faster in the backward direction compared to forward direction, for "
    "gamma != 0 ... there exists a faster, backward motion.",
    "the fastest backward orbit over the omega window, stable or not, is faster (|V|) than "
    "the fastest forward orbit (the statement itself)",
    "the (beta, gamma) grid in the choices, omega in the window there",
    reading="the orbits Fig. 5 draws, which the sentence cites: the backward curve, its "
    "dotted (unstable) part included, above the forward one; the sentence does not say "
    "the faster backward motion is stable. The fastest stable backward orbit (where the "
    "optimum is unstable, located exactly on the stability boundary by swimcore.optimize "
    "over omega) is cited beside it, not counted, as is the abstract's and Sec. 1's "
    "'the optimal backward motion is faster' with gamma and omega free (Findings beyond "
    "the paper)",
)
def _faster(data):
    g = data["speed_grid"]
    ratio = np.array(g["ratio_any"], float)
    stable = np.array(g["ratio_stable"], float)
    ok = np.isfinite(ratio) & (ratio > 1)
    cells = [
        f"({b:g}, {c:g}): {r:.5f}" + (f" (stable {s:.5f})" if s > 0 else " (none stable)")
        for b, c, r, s in zip(g["beta"], g["gamma"], ratio, stable)
    ]
    return graded(ok, np.isfinite(ratio)), (
        f"faster at {_count(ok)} cells, ratio {_nanmin(ratio):.4f} .. {_nanmax(ratio):.4f}; "
        f"cited, not counted: the fastest stable backward orbit faster at "
        f"{int((stable > 1).sum())} of {int((stable > 0).sum())} cells with one "
        f"({int((stable <= 0).sum())} without); |V_b| / |V_f| at (beta, gamma): "
        + ", ".join(cells)
        + _optimum_cited(data)
    )


def _optimum_cited(data):
    """The best stable speeds with gamma and omega free (Findings beyond the paper), as a
    cited sentence ('' where the run did not compute them)."""
    o = data.get("optimum_beyond")
    if not o:
        return ""
    r = [f"{b:g}: {x:.4f}" for b, x in zip(o["beta"], o["ratio_stable"])]
    return (
        "; cited, not counted (Findings beyond the paper): with gamma in "
        f"[{o['bounds']['gamma'][0]:g}, {o['bounds']['gamma'][1]:g}] and omega in "
        f"[{o['bounds']['omega'][0]:g}, {o['bounds']['omega'][1]:g}] free, best stable "
        "backward / best stable forward |V| at beta = " + ", ".join(r)
    )


def _amplified(data):
    """(verdict, text): the stable speed ratio between every two cells of the (beta, gamma)
    grid of which the second has both the larger beta and the larger gamma; a pair with a
    cell where no backward orbit is stable (ratio 0) is vacuous."""
    g = data["speed_grid"]
    cells = list(zip(g["beta"], g["gamma"], g["ratio_stable"]))
    holds, present, bad = [], [], []
    for b1, c1, r1 in cells:
        for b2, c2, r2 in cells:
            if b2 > b1 and c2 > c1:
                holds.append(r2 > r1)
                present.append(r1 > 0 and r2 > 0)
                if present[-1] and not holds[-1]:
                    bad.append(f"({b1:g}, {c1:g}) -> ({b2:g}, {c2:g}): {r1:.4f} -> {r2:.4f}")
    h, d = vacuous(holds, np.ones(len(holds), bool), present)
    f5 = data["fig5"]
    ra, rb = (abs(f5[t]["optima"]["backward"]["V"] / f5[t]["optima"]["forward"]["V"]) for t in "ab")
    return graded(h, d), (
        f"the ratio grows on {int(h.sum())} of {int(d.sum())} comparable pairs "
        f"({len(holds) - int(d.sum())} pairs have a cell without a stable backward orbit: "
        "vacuous: not counted)"
        + (
            "; it falls: " + "; ".join(bad[:4]) + (f"; {len(bad) - 4} more" if len(bad) > 4 else "")
            if bad
            else ""
        )
        + f"; Fig. 5(a) -> 5(b) (this reproduction's settings (1, 0.06) -> (2, 0.3), a pair "
        f"of the grid): optima {ra:.4f} -> {rb:.4f}"
    )


@claim(
    "faster_amplified",
    "Sec. 3.1, Fig. 5(b)",
    "This effect is even amplified for larger beta and gamma, see Fig. 5(b).",
    "the speed ratio |V_b| / |V_f| (fastest stable orbits) is larger at the cell with the "
    "larger beta and the larger gamma (the statement itself)",
    "every pair of cells of the (beta, gamma) grid in the choices of which one has both "
    "the larger beta and the larger gamma",
    reading="one joint change, as from Fig. 5(a) to 5(b), which the sentence cites: both "
    "beta and gamma larger. Not beta alone (the ratio tends to 1 as gamma / beta "
    "-> 0, so it falls with beta at fixed gamma: the sentence does not say it "
    "grows there) and not gamma alone; a pair with a cell without a stable "
    "backward orbit is vacuous (not counted)",
)
def _faster_amplified(data):
    return _amplified(data)


@claim(
    "propulsion_gamma0",
    "Sec. 3.1; Sec. 4",
    "There is nonzero net propulsion in the case of gamma = 0.",
    "|V| > 1e-8 on the forward orbit at gamma = 0 (convention 'nonzero')",
    "the gamma = 0 forward branch of Fig. 5(a), all its points",
)
def _propulsion(data):
    v = np.abs(np.array(data["fig5"]["a"]["curves"]["forward_gamma0"]["V"], float))
    ok = v > threshold("nonzero")
    x = data["fig5"]["a"]["curves"]["forward_gamma0"]["values"]
    return graded(ok), f"|V| from {v.min():.4g} to {v.max():.4g}; {intervals(x, ok, 'omega')}"


@claim(
    "optima",
    "Sec. 3.1, Fig. 5; abstract",
    "There exist optimum mean speed V and net displacement X with respect to beta and omega.",
    "|V| over omega and |X| over beta have an interior maximum, converged (the statement itself)",
    "the forward and backward branches (gamma != 0) of Fig. 5(a), (b) (V over omega) and "
    "(c) (X over beta) in their windows; V over beta and X over omega, which the paper "
    "does not plot, are not decided",
)
def _optima(data):
    f5 = data["fig5"]
    rows = [(t, k, o) for t in "abc" for k, o in f5[t]["optima"].items() if k != "forward_gamma0"]
    ok = [o["interior"] and o["converged"] for _, _, o in rows]
    ob = data.get("optimum_beyond")
    cited = ""
    if ob:
        w, (w0, w1) = np.array(ob["backward"]["omega"], float), ob["bounds"]["omega"]
        inner = (w > w0) & (w < w1)
        grows = bool(np.all(np.diff(ob["backward"]["V"]) > 0))
        cited = (
            "; cited, not counted (Findings beyond the paper): with gamma and omega "
            "free, the best stable backward |V| is interior in omega at "
            f"{_count(inner)} beta traced (omega {_nanmin(w):.4g} .. {_nanmax(w):.4g}) "
            f"and {'grows' if grows else 'does not grow everywhere'} with beta"
        )
    return graded(ok), "; ".join(
        f"5({t}) {k}: {f5[t]['quantity']} = {o[f5[t]['quantity']]:.6g} at {f5[t]['vary']} = "
        f"{o['value']:.6g}{'' if o['interior'] else ' (edge)'}"
        for t, k, o in rows
    ) + cited


@claim(
    "optimum_into_stable",
    "Sec. 3.1; Sec. 4",
    "The optimum values can be tuned into stable region by setting gamma -> 0 ... The "
    "parameter gamma can be tuned to obtain the optimum mean speed or displacement in the "
    "stable region.",
    "the backward optimum (V over omega at beta = 1, Fig. 3(b)'s setting; X over beta at "
    "omega = 2) is stable for every gamma of the grid below some gamma_0 > 0, the smallest "
    "included (the statement itself; rho at the margin)",
    "the gamma grid in the choices",
)
def _into_stable(data):
    s = data["gamma_optimum"]
    holds, out = [], []
    for key in ("V", "X"):
        v = s[key]
        g = np.array(v["gamma"], float)
        st = np.array(v["stable"], bool)
        if key == "V":  # decided on Fig. 3(b)'s boundary, the branch's own rho beside it
            gc = np.array(v["fig3b_gamma_c"], float)
            st, own = g < gc, st
            out.append(
                f"V: Fig. 3(b)'s gamma_c at the optima {_nanmin(gc):.4g} .. "
                f"{_nanmax(gc):.4g}; the optimum orbit's own stability agrees at "
                f"{int((own == st).sum())} of {len(g)} gamma"
            )
        holds.append(bool(st[0]))  # every gamma below the first unstable one is stable
        out.append(
            f"{key}: optimum stable {intervals(g, st, 'gamma')} (optimum at "
            + ", ".join(f"{gi:g}: {xi:.4g}" for gi, xi in zip(g, v["at"]))
            + ")"
        )
    o = data.get("optimum_beyond")
    if o:
        act = [b for b, a in zip(o["beta"], o["backward"]["active"]) if "stability" in a]
        at = ", ".join(f"{b:g}" for b in act) or "none"
        out.append(
            "cited, not counted (Findings beyond the paper): with gamma and omega "
            "free, the best stable backward gait sits on the stability boundary (the "
            f"constraint active, gamma = gamma_c) at beta = {at}"
            "; unconstrained it runs to the largest gamma allowed, unstable"
        )
    return graded(holds), "; ".join(out)


def _speed_agreement(data, tag, quantity, form="eq27"):
    """(branch, values, |approximation - numeric| / |numeric|) along Fig. 5(tag)'s branches,
    for quantity V, or X = V T (T = 2 pi / omega); the approximation ``form`` is Eq. 27, or
    'small_beta', the exact small-beta law R2."""
    f = data["fig5"][tag]
    scale = 2 * math.pi / f["fixed"]["omega"] if quantity == "X" else 1.0
    c = f["curves"]
    return [
        (
            key,
            np.array(c[key]["values"], float),
            rel(np.array(c[key][form], float) * scale, c[key][quantity]),
        )
        for key in ("forward", "backward")
    ]


@claim(
    "eq27_speed",
    "Sec. 3.2.3, Fig. 5(a); Sec. 4",
    "There is good agreement between the analytic approximation and the numeric "
    "calculation of V as a function of omega in Fig. 5(a) ... very well predicts ... the "
    "mean speed with respect to the actuation frequency.",
    "|Eq. 27 - numeric| / |numeric| <= 5 % at every point (convention 'agree')",
    "the forward and backward branches of Fig. 5(a) over its omega window",
)
def _eq27_speed(data):
    return _agreement([(key, x, r, "omega") for key, x, r in _speed_agreement(data, "a", "V")])


@claim(
    "eq27_optimum",
    "Sec. 3.2.3, Fig. 5(a)",
    "... which also qualitatively captures the optimum point with some deviation.",
    "Eq. 27's |V| has an interior maximum over the window on each branch (the statement "
    "itself: 'qualitatively'; the deviation of its place is reported, not judged)",
    "the forward and backward branches of Fig. 5(a)",
)
def _eq27_optimum(data):
    c = data["fig5"]["a"]["curves"]
    holds, out = [], []
    for key in ("forward", "backward"):
        x, v = np.array(c[key]["values"], float), np.abs(np.array(c[key]["eq27"], float))
        k = int(np.nanargmax(v))
        interior = 0 < k < len(v) - 1
        holds.append(interior)
        at = _vertex(np.log(x[k - 1 : k + 2]), v[k - 1 : k + 2]) if interior else math.log(x[k])
        num = data["fig5"]["a"]["optima"][key]["value"]
        out.append(
            f"{key}: Eq. 27 maximum at omega = {math.exp(at):.4g}"
            f"{'' if interior else ' (edge)'} (parabola through the three branch points "
            f"around it), numerical optimum {num:.4g} ({_pct(abs(math.exp(at) / num - 1))} "
            "apart)"
        )
    return graded(holds), "; ".join(out)


def _vertex(x, y):
    """The abscissa of the parabola's vertex through three points."""
    (x0, x1, x2), (y0, y1, y2) = x, y
    d = (x0 - x1) * (x0 - x2) * (x1 - x2)
    a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d
    b = (x2**2 * (y0 - y1) + x1**2 * (y2 - y0) + x0**2 * (y1 - y2)) / d
    return -b / (2 * a)


@claim(
    "eq27_displacement",
    "Sec. 3.2.3, Fig. 5(c)",
    "A good agreement between approximate and numeric calculation only up to beta ~ 1.5 "
    "for the backward motion, and larger deviation beyond this range.",
    "|X (Eq. 27) - X| / |X| <= 5 % at every beta <= 1.5 inside the scaling (convention "
    "'agree', 'scaling'); the agreement, followed up in beta from where it first holds, "
    "ends between beta = 1.0 and 2.0 (convention 'about')",
    "the backward branch of Fig. 5(c) over its beta window",
    reading="the agreement the sentence means is that of the asymptotic regime it names "
    "('due to violation of the scaling assumptions'): points with beta <= gamma "
    "(= 0.1 in Fig. 5(c)) are outside gamma << beta and vacuous (not counted, "
    "convention 'vacuous'); 'up to beta ~ 1.5' is where the agreement ends going "
    "up in beta, not the smallest beta where it fails",
)
def _eq27_x(data):
    f = data["fig5"]["c"]
    _, x, r = _speed_agreement(data, "c", "X")[1]
    order = np.argsort(x)
    x, r = x[order], r[order]
    ok = r <= threshold("agree")
    inside = f["fixed"]["gamma"] / x < threshold("scaling")
    low = x <= 1.5
    h, d = vacuous(ok[low], np.ones(int(low.sum()), bool), inside[low])
    began = np.flatnonzero(ok & inside)
    after = np.flatnonzero(~ok & (np.arange(len(x)) > began[0])) if began.size else []
    end = float(x[after[0]]) if len(after) else math.nan
    t = threshold("about")
    return graded([*h, math.isfinite(end) and abs(end - 1.5) <= t], [*d, True]), (
        f"{intervals(x, ok, 'beta')}; outside the scaling (beta <= gamma, not counted): "
        f"{int((~inside[low]).sum())} points; the agreement from beta = "
        f"{x[began[0]] if began.size else math.nan:.4g} ends at beta = {end:.4g}; largest "
        f"difference for gamma < beta <= 1.5: {_pct(_nanmax(r[low & inside]))}"
    )


@finding(
    "small_beta_speed",
    "The exact small-beta speed R2 (docs/derivation.md, Section 14)",
    "not in the paper: V = beta^2 V2(gamma, omega) forward and -beta^2 V2(-gamma, omega) "
    "backward, exact at O(beta^2); drawn beside Eq. 27 in Fig. 5(a), (c)",
)
def _small_beta_finding(data):
    return "along Fig. 5(c), by the 'agree' convention: " + _small_beta(data)[1]


def _small_beta(data):
    """(grade, text) of R2 along Fig. 5(c) by the 'agree' convention (the grade is not a
    verdict: R2 is not the paper's)."""
    return _agreement(
        [(key, x, r, "beta") for key, x, r in _speed_agreement(data, "c", "X", "small_beta")]
    )


@claim(
    "eq27_diverges",
    "Fig. 5 caption (c)",
    "Here, the analytical calculation (dashed curves) diverges with beta.",
    "|X (Eq. 27) - X| / |X| grows with beta beyond beta = 1.5 on each branch (convention "
    "'grows': at each beta from twice the first one on, it exceeds every value at beta / 2 "
    "or less, down to 1.5; "
    "1.5 is where Sec. 3.2.3 says the agreement ends)",
    "the forward and backward branches of Fig. 5(c), beta from 1.5 to the window's end",
    reading="'diverges with beta' is a trend on the figure's scale: the dashed curve runs "
    "away from the numerical one as beta grows, not at every continuation step "
    "(whose size is a numerical choice)",
)
def _eq27_diverges(data):
    holds, out = [], []
    factor = threshold("grows")
    for key, x, r in _speed_agreement(data, "c", "X"):
        order = np.argsort(x)
        x, r = x[order], r[order]
        far = x >= 1.5
        x, r = x[far], r[far]
        judged = x / factor >= x[0]  # a point at half its beta or less exists
        grows = np.array(
            [r[i] > np.max(r[x <= x[i] / factor]) for i in np.flatnonzero(judged)], bool
        )
        holds.append(grows)
        out.append(
            f"{key}: deviation {_pct(r[0])} at beta = {x[0]:.3g} -> {_pct(r[-1])} at "
            f"{x[-1]:.3g}; above every value at half the beta at {_count(grows)} points "
            f"(beta >= {factor * x[0]:.3g}), "
            f"{intervals(x[judged], grows, 'beta')}"
        )
    return graded(np.concatenate(holds)), "; ".join(out)


@claim(
    "eq27_very_large",
    "Sec. 3.2.3, Fig. 5(c)",
    "In Fig. 5(c), for large beta, the deviation between approximate and numeric "
    "calculation is very large since beta and gamma are large, and violate the scaling "
    "assumptions ... and it is not shown for higher values of beta.",
    "|X (Eq. 27) - X| / |X| >= 50 % (convention 'very_large')",
    "the forward and backward branches of Fig. 5(c) beyond beta = 1.5 (where Sec. 3.2.3 "
    "says the agreement ends)",
    reading="the sentence names Fig. 5(c) and large beta; 'large' is read as beyond the "
    "agreement the next sentence places at beta ~ 1.5; each point is judged "
    "(where it holds is named)",
)
def _eq27_very_large(data):
    holds, out = [], []
    for key, x, r in _speed_agreement(data, "c", "X"):
        far = x > 1.5
        ok = r[far] >= threshold("very_large")
        holds.append(ok)
        out.append(f"{key}: >= 50 % at {_count(ok)} points, {intervals(x[far], ok, 'beta')}")
    return graded(np.concatenate(holds)), "; ".join(out)


@claim(
    "eq27_backward_faster",
    "Sec. 3.2.3, Fig. 5(a); Sec. 3.1",
    "Eq. (27) gives the asymptotic approximation of V for the backward solution ... and "
    "the expression for the forward solution can be obtained in a similar way ... "
    "the swimmer goes faster in the backward direction (Fig. 5).",
    "Eq. 27's |V| of the backward orbit above that of the forward orbit at the same omega "
    "(the statement itself: the effect Fig. 5 shows, as Eq. 27 draws it)",
    "Fig. 5(a)'s omega window inside the scaling (omega > 1, convention 'scaling'; the "
    "points below are vacuous, not counted)",
    reading="what the paper draws Eq. 27 for: the two dashed curves of Fig. 5(a) and the "
    "effect the figure is cited for, the backward one above the forward one; the "
    "size of |V_b| / |V_f| that Eq. 27 gives is not claimed (the paper says only "
    "'good agreement' of V, row eq27_speed) and is reported beyond the paper",
)
def _eq27_backward_faster(data):
    c = data["fig5"]["a"]["curves"]
    x = np.array(c["backward"]["values"], float)
    vb = np.abs(np.array(c["backward"]["eq27"], float))
    xf = np.array(c["forward"]["values"], float)
    order = np.argsort(xf)
    vf = np.abs(np.interp(x, xf[order], np.array(c["forward"]["eq27"], float)[order]))
    ok = vb > vf
    h, d = vacuous(ok, np.isfinite(vb / vf), x > threshold("scaling"))
    return graded(h, d), (
        f"|V_b| > |V_f| (Eq. 27) at {int(h.sum())} of {int(d.sum())} points "
        f"with omega > 1, where the claim applies ({int((~(x > 1)).sum())} below, not "
        "counted; over "
        f"all points {intervals(x, ok, 'omega')}); Eq. 27's ratio at omega > 1 "
        f"{_nanmin((vb / vf)[x > 1]):.4g} .. {_nanmax((vb / vf)[x > 1]):.4g}"
    )


@claim(
    "optimum_displacement_omega",
    "Sec. 3.1; abstract",
    "There exist optimum mean speed V and net displacement X with respect to beta and omega.",
    "|X| over omega has an interior maximum, converged, on the forward and the backward "
    "branch (the statement itself; the stability of the optimum is reported, not judged)",
    "the forward and backward branches at Fig. 5(a)'s beta = 1, gamma = 0.06, omega from "
    "the window in the choices (it holds the optimum of X, below every Fig. 5 window)",
    reading="the half of the sentence no figure plots (X with respect to omega); the "
    "statement is existence, not stability, so the optimum's stability is stated "
    "beside it",
)
def _optimum_x_omega(data):
    s = data["displacement_omega"]
    ok = [o["interior"] and o["converged"] for o in s.values()]
    return graded(ok), "; ".join(
        f"{k}: |X| = {abs(o['X']):.6g} at omega = {o['value']:.5g}"
        f"{'' if o['interior'] else ' (edge)'}, {'stable' if o['stable'] else 'unstable'} "
        "there"
        for k, o in s.items()
    )


@claim(
    "realistic_parameters",
    "Sec. 3.1",
    "The optimum values can be tuned into stable region by setting gamma -> 0 for "
    "realistic parameter values.",
    "the physical field and frequency that the stable optima need (through "
    "swimcore.from_physical) lie inside a physical range that the paper states",
    "the stable backward optima of optimum_into_stable",
    reading="'realistic' needs a physical range of l, c_t, k, h, b, c, Omega; the paper "
    "states none (nor does its ref. [18] as quoted), so the sentence cannot be "
    "decided here: undecided, with what the optima need in physical terms "
    "(c / b = gamma / beta, Omega t_k = omega, checked through from_physical)",
)
def _realistic(data):
    from ...model.params import from_physical

    s = data["gamma_optimum"]["V"]
    g = [gi for gi, st in zip(s["gamma"], s["stable"]) if st]
    w = [wi for wi, st in zip(s["at"], s["stable"]) if st]
    if not g:
        return "undecided", "no stable optimum"
    # a swimmer in the units of the model (l = c_t = k = h = 1): then b = beta, c = gamma,
    # Omega = omega, and from_physical must give the parameters back
    p, _ = from_physical(1.0, 1.0, 1.0, 1.0, 1.0, max(g), w[int(np.argmax(g))])
    return "undecided", (
        f"the stable backward speed optima at beta = 1 need c / b = gamma / beta <= "
        f"{max(g):.3g} and Omega t_k = {min(w):.3g} .. {max(w):.3g} (t_k = c_t l^3 / k); "
        f"from_physical gives back gamma = {p.gamma:.3g}, omega = {p.omega:.4g}; no physical "
        "range is stated in the paper to decide 'realistic' against"
    )


@claim(
    "gamma_sensitive_transition",
    "Sec. 4",
    "Gamma is a very sensitive parameter in the system.",
    "|d ln omega_c / d ln gamma| > 1 (convention 'sensitive') for the transition frequency omega_c",
    "every interior point of Fig. 3(b)'s lower boundary (central differences along it)",
    reading="the sentence closes the paper's discussion of the stability transition, which "
    "Fig. 3(b) draws against gamma: it is decided there, on the transition the paper "
    "computes. The same elasticity along the gamma -> 0 lines (the report's gamma -> 0 "
    "section, beyond the paper's figures) is cited with the same numbers the section "
    "states, not counted",
)
def _sensitive_transition(data):
    s = data["sensitivity"]
    e = np.abs(np.array(s["transition_elasticity"], float))
    ok = e > threshold("sensitive")
    f = e[np.isfinite(e)]
    beyond = gamma0_sensitivity(data)
    return graded(ok, np.isfinite(e)), (
        f"|e| {_nanmin(f):.3g} .. {_nanmax(f):.3g}, > 1 at {_count(ok)} boundary points "
        f"({intervals(s['transition_omega'], ok, 'omega')})"
        + (f"; cited, not counted (the gamma -> 0 section): {beyond}" if beyond else "")
    )


def gamma0_sensitivity(data):
    """The transition's sensitivity to gamma along the gamma -> 0 lines (the report's
    gamma -> 0 section and row gamma_sensitive_transition state the same numbers): |d ln x
    / d ln gamma_c| between successive roots at the 'sensitive' threshold, and at the
    smallest gamma_c; '' where the run has no such lines."""
    from ...maps.gamma0 import elasticities

    out = []
    for ln in data.get("gamma0", {}).get("lines", []):
        (name, value), over = next(iter(ln["fixed"].items())), ln["over"]
        el = elasticities(ln["points"], over)
        e = np.abs(np.array(el["elasticity"], float))
        if not e.size:
            continue
        last = int(np.argmin(el["gamma_c"]))
        out.append(
            f"{name} = {value:g}, d ln {over} / d ln gamma_c: |e| {_nanmin(e):.3g} .. "
            f"{_nanmax(e):.3g}, > 1 at {int((e > threshold('sensitive')).sum())} of {e.size} "
            f"root pairs, {e[last]:.3g} at the smallest gamma_c ({el['gamma_c'][last]:.2g})"
        )
    return "; ".join(out)


@finding(
    "gamma_sensitive_speed",
    "The mean speed is not sensitive to gamma",
    "the paper calls gamma 'a very sensitive parameter' (Sec. 4) but never says the speed "
    "is sensitive to it (its Fig. 5 shows it is not); row gamma_sensitive_transition "
    "decides the sentence on the transition, which the paper computes",
)
def _sensitive_speed(data):
    v = data["sensitivity"]["speed"]
    return (
        f"|d ln |V| / d ln gamma| between the atlas's gamma = 0.06 and 0.1: "
        f"{v['min']:.3g} .. {v['max']:.3g} (median {v['median']:.3g}), above 1 "
        f"(convention 'sensitive') at {v['elastic']} of {v['n']} atlas points "
        f"({_pct(v['elastic'] / max(v['n'], 1))}); {v['undecided']} points without both "
        "orbits converged"
    )


@finding(
    "eq27_ratio",
    "The size of the headline effect in Eq. 27",
    "the paper draws Eq. 27 for both orbits but claims only agreement of V (row "
    "eq27_speed) and the sign of the effect (row eq27_backward_faster), not the size of "
    "|V_b| / |V_f|",
)
def _eq27_ratio(data):
    c = data["fig5"]["a"]["curves"]
    x = np.array(c["backward"]["values"], float)
    xf = np.array(c["forward"]["values"], float)
    order = np.argsort(xf)

    def ratio(key):
        f = np.interp(x, xf[order], np.array(c["forward"][key], float)[order])
        return np.abs(np.array(c["backward"][key], float) / f)

    num, e27 = ratio("V"), ratio("eq27")
    inside = x > 1
    over = (e27 - 1) / (num - 1)
    return (
        f"along Fig. 5(a) (omega > 1): numerical |V_b| / |V_f| {_nanmin(num[inside]):.4f} "
        f".. {_nanmax(num[inside]):.4f}, Eq. 27's {_nanmin(e27[inside]):.4f} .. "
        f"{_nanmax(e27[inside]):.4f}: Eq. 27 gives the excess |V_b| / |V_f| - 1 "
        f"{_nanmin(over[inside]):.3g} .. {_nanmax(over[inside]):.3g} times the numerical "
        "one"
    )
