"""The claims on the speed: backward faster, amplified, propulsion at gamma = 0, the optima,
Eq. 27 against the numerical speed, gamma's sensitivity (Sec. 3.1, 3.2.3, 4).
"""
import math

import numpy as np

from .rules import (_agreement, _count, _nanmax, _nanmin, _pct, claim, graded, graded_counts,
                    intervals, rel, threshold)


@claim("backward_faster", "Sec. 3.1 (Fig. 5); Sec. 4; abstract",
       "The swimmer goes faster in the backward direction compared to forward direction, for "
       "gamma != 0 ... there exists a faster, backward motion.",
       "the fastest stable backward orbit over the omega window is faster (|V|) than the "
       "fastest forward orbit (the statement itself; the swimmer moves on stable orbits)",
       "the (beta, gamma) grid in the choices, omega in the window there")
def _faster(data):
    g = data["speed_grid"]
    ratio = np.array(g["ratio_stable"], float)
    decided = np.isfinite(ratio)
    ok = decided & (ratio > 1)
    cells = [f"({b:g}, {c:g}): {r:.4f}" for b, c, r in zip(g["beta"], g["gamma"], ratio)]
    none = ratio == 0
    return graded(ok, decided), (
        f"faster at {int(ok.sum())} of {len(ok)} cells; no stable backward orbit at "
        f"{int(none.sum())} (these fail); where one exists, faster at {int(ok.sum())} of "
        f"{int((~none).sum())}, smallest ratio {_nanmin(ratio[~none]):.4f}; |V_b| / |V_f| at "
        "(beta, gamma): " + ", ".join(cells))


def _amplified(data, axis):
    """(verdict, text): the stable speed ratio along ``axis`` of the (beta, gamma) grid;
    a pair with a cell where no backward orbit is stable (ratio 0) cannot be compared."""
    g = data["speed_grid"]
    key = {(b, c): r for b, c, r in zip(g["beta"], g["gamma"], g["ratio_stable"])}
    betas, gammas = sorted(set(g["beta"])), sorted(set(g["gamma"]))
    seq, other = (betas, gammas) if axis == "beta" else (gammas, betas)
    holds, decided, bad = [], [], []
    for o in other:
        for lo, hi in zip(seq, seq[1:]):
            k1, k2 = ((lo, o), (hi, o)) if axis == "beta" else ((o, lo), (o, hi))
            r1, r2 = key[k1], key[k2]
            d = r1 > 0 and r2 > 0
            holds.append(d and r2 > r1)
            decided.append(d)
            if d and not r2 > r1:
                bad.append(f"{k1} -> {k2}: {r1:.4f} -> {r2:.4f}")
    f5 = data["fig5"]
    ra, rb = (abs(f5[t]["optima"]["backward"]["V"] / f5[t]["optima"]["forward"]["V"])
              for t in "ab")
    return graded(holds, decided), (
        f"the ratio grows on {int(np.sum(holds))} of {int(np.sum(decided))} comparable pairs "
        f"({len(holds) - int(np.sum(decided))} pairs have a cell without a stable backward "
        "orbit)" + ("; it falls: " + "; ".join(bad[:4]) +
                    (f"; {len(bad) - 4} more" if len(bad) > 4 else "") if bad else "")
        + f"; for reference, the optima of Fig. 5(a) {ra:.4f} and 5(b) {rb:.4f} (this "
        "reproduction's choice of parameters, not counted)")


for _axis in ("beta", "gamma"):
    claim(f"faster_amplified_{_axis}", "Sec. 3.1, Fig. 5(b)",
          "This effect is even amplified for larger beta and gamma, see Fig. 5(b).",
          f"the speed ratio |V_b| / |V_f| (fastest stable orbits) grows from each grid point "
          f"to the next larger {_axis}, the other parameter fixed (the statement itself)",
          f"each neighbouring pair in {_axis} of the (beta, gamma) grid in the choices, where "
          "both cells have a stable backward orbit")(
        lambda data, _a=_axis: _amplified(data, _a))


@claim("propulsion_gamma0", "Sec. 3.1; Sec. 4",
       "There is nonzero net propulsion in the case of gamma = 0.",
       "|V| > 1e-8 on the forward orbit at gamma = 0 (convention 'nonzero')",
       "the gamma = 0 forward branch of Fig. 5(a), all its points")
def _propulsion(data):
    v = np.abs(np.array(data["fig5"]["a"]["curves"]["forward_gamma0"]["V"], float))
    ok = v > threshold("nonzero")
    x = data["fig5"]["a"]["curves"]["forward_gamma0"]["values"]
    return graded(ok), f"|V| from {v.min():.4g} to {v.max():.4g}; {intervals(x, ok, 'omega')}"


@claim("optima", "Sec. 3.1, Fig. 5; abstract",
       "There exist optimum mean speed V and net displacement X with respect to beta and "
       "omega.",
       "|V| over omega and |X| over beta have an interior maximum, converged (the statement "
       "itself)",
       "the forward and backward branches (gamma != 0) of Fig. 5(a), (b) (V over omega) and "
       "(c) (X over beta) in their windows; V over beta and X over omega, which the paper "
       "does not plot, are not decided")
def _optima(data):
    f5 = data["fig5"]
    rows = [(t, k, o) for t in "abc" for k, o in f5[t]["optima"].items()
            if k != "forward_gamma0"]
    ok = [o["interior"] and o["converged"] for _, _, o in rows]
    return graded(ok), "; ".join(
        f"5({t}) {k}: {f5[t]['quantity']} = {o[f5[t]['quantity']]:.6g} at {f5[t]['vary']} = "
        f"{o['value']:.6g}{'' if o['interior'] else ' (edge)'}" for t, k, o in rows)


@claim("optimum_into_stable", "Sec. 3.1; Sec. 4",
       "The optimum values can be tuned into stable region by setting gamma -> 0 ... The "
       "parameter gamma can be tuned to obtain the optimum mean speed or displacement in the "
       "stable region.",
       "the backward optimum (V over omega at beta = 1, Fig. 3(b)'s setting; X over beta at "
       "omega = 2) is stable for every gamma of the grid below some gamma_0 > 0, the smallest "
       "included (the statement itself; rho at the margin)",
       "the gamma grid in the choices")
def _into_stable(data):
    s = data["gamma_optimum"]
    holds, out = [], []
    for key in ("V", "X"):
        v = s[key]
        g = np.array(v["gamma"], float)
        st = np.array(v["stable"], bool)
        if key == "V":      # decided on Fig. 3(b)'s boundary, the branch's own rho beside it
            gc = np.array(v["fig3b_gamma_c"], float)
            st, own = g < gc, st
            out.append(f"V: Fig. 3(b)'s gamma_c at the optima {_nanmin(gc):.4g} .. "
                       f"{_nanmax(gc):.4g}; the optimum orbit's own stability agrees at "
                       f"{int((own == st).sum())} of {len(g)} gamma")
        holds.append(bool(st[0]))      # every gamma below the first unstable one is stable
        out.append(f"{key}: optimum stable {intervals(g, st, 'gamma')} (optimum at "
                   + ", ".join(f"{gi:g}: {xi:.4g}" for gi, xi in zip(g, v["at"])) + ")")
    return graded(holds), "; ".join(out)


def _speed_agreement(data, tag, quantity, form="eq27"):
    """(branch, values, |approximation - numeric| / |numeric|) along Fig. 5(tag)'s branches,
    for quantity V, or X = V T (T = 2 pi / omega); the approximation ``form`` is Eq. 27, or
    'small_beta', the exact small-beta law R2."""
    f = data["fig5"][tag]
    scale = 2 * math.pi / f["fixed"]["omega"] if quantity == "X" else 1.0
    c = f["curves"]
    return [(key, np.array(c[key]["values"], float),
             rel(np.array(c[key][form], float) * scale, c[key][quantity]))
            for key in ("forward", "backward")]


@claim("eq27_speed", "Sec. 3.2.3, Fig. 5(a); Sec. 4",
       "There is good agreement between the analytic approximation and the numeric "
       "calculation of V as a function of omega in Fig. 5(a) ... very well predicts ... the "
       "mean speed with respect to the actuation frequency.",
       "|Eq. 27 - numeric| / |numeric| <= 5 % at every point (convention 'agree')",
       "the forward and backward branches of Fig. 5(a) over its omega window")
def _eq27_speed(data):
    return _agreement([(key, x, r, "omega") for key, x, r in _speed_agreement(data, "a", "V")])


@claim("eq27_optimum", "Sec. 3.2.3, Fig. 5(a)",
       "... which also qualitatively captures the optimum point with some deviation.",
       "Eq. 27's |V| has an interior maximum over the window on each branch (the statement "
       "itself: 'qualitatively'; the deviation of its place is reported, not judged)",
       "the forward and backward branches of Fig. 5(a)")
def _eq27_optimum(data):
    c = data["fig5"]["a"]["curves"]
    holds, out = [], []
    for key in ("forward", "backward"):
        x, v = np.array(c[key]["values"], float), np.abs(np.array(c[key]["eq27"], float))
        k = int(np.nanargmax(v))
        interior = 0 < k < len(v) - 1
        holds.append(interior)
        at = _vertex(np.log(x[k - 1:k + 2]), v[k - 1:k + 2]) if interior else math.log(x[k])
        num = data["fig5"]["a"]["optima"][key]["value"]
        out.append(f"{key}: Eq. 27 maximum at omega = {math.exp(at):.4g}"
                   f"{'' if interior else ' (edge)'} (parabola through the three branch points "
                   f"around it), numerical optimum {num:.4g} ({_pct(abs(math.exp(at) / num - 1))} "
                   "apart)")
    return graded(holds), "; ".join(out)


def _vertex(x, y):
    """The abscissa of the parabola's vertex through three points."""
    (x0, x1, x2), (y0, y1, y2) = x, y
    d = (x0 - x1) * (x0 - x2) * (x1 - x2)
    a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d
    b = (x2 ** 2 * (y0 - y1) + x1 ** 2 * (y2 - y0) + x0 ** 2 * (y1 - y2)) / d
    return -b / (2 * a)


@claim("eq27_displacement", "Sec. 3.2.3, Fig. 5(c)",
       "A good agreement between approximate and numeric calculation only up to beta ~ 1.5 "
       "for the backward motion, and larger deviation beyond this range.",
       "|X (Eq. 27) - X| / |X| <= 5 % for every beta <= 1.5 (convention 'agree'), first "
       "exceeded between beta = 1.0 and 2.0 (convention 'about')",
       "the backward branch of Fig. 5(c) over its beta window")
def _eq27_x(data):
    _, x, r = _speed_agreement(data, "c", "X")[1]
    ok = r <= threshold("agree")
    low = x <= 1.5
    lost = x[~ok]
    first = float(lost.min()) if lost.size else math.nan
    t = threshold("about")
    holds = list(ok[low]) + [math.isfinite(first) and 1.5 - t <= first <= 1.5 + t]
    return graded(holds), (f"{intervals(x, ok, 'beta')}; agreement first lost at beta = "
                           f"{first:.4g}; largest difference for beta <= 1.5: "
                           f"{_pct(_nanmax(r[low]))}")


@claim("small_beta_speed", "not in the paper: docs/derivation.md, Section 14; Fig. 5(c)",
       "(Not in the paper.) For small beta the mean speed is V = beta^2 V2(gamma, omega) on the "
       "forward orbit and -beta^2 V2(-gamma, omega) on the backward one (R2, exact at O(beta^2)).",
       "|X (R2) - X| / |X| <= 5 % at every point (convention 'agree'); where it holds is named",
       "the forward and backward branches of Fig. 5(c) over its beta window (0.05 to 6)")
def _small_beta(data):
    return _agreement([(key, x, r, "beta")
                       for key, x, r in _speed_agreement(data, "c", "X", "small_beta")])


@claim("eq27_diverges", "Fig. 5 caption (c)",
       "Here, the analytical calculation (dashed curves) diverges with beta.",
       "|X (Eq. 27) - X| / |X| grows with beta at every step beyond beta = 1.5, on each branch "
       "(the statement itself; 1.5 is where Sec. 3.2.3 says the agreement ends)",
       "the forward and backward branches of Fig. 5(c), beta from 1.5 to the window's end")
def _eq27_diverges(data):
    holds, out = [], []
    for key, x, r in _speed_agreement(data, "c", "X"):
        order = np.argsort(x)
        x, r = x[order], r[order]
        far = x >= 1.5
        grows = np.diff(r[far]) > 0
        holds.append(grows)
        out.append(f"{key}: deviation {_pct(r[far][0])} at beta = {x[far][0]:.3g} -> "
                   f"{_pct(r[far][-1])} at {x[far][-1]:.3g}, grows on {int(grows.sum())} of "
                   f"{grows.size} steps")
    return graded(np.concatenate(holds)), "; ".join(out)


@claim("gamma_sensitive_transition", "Sec. 4",
       "Gamma is a very sensitive parameter in the system.",
       "|d ln omega_c / d ln gamma| > 1 (convention 'sensitive') for the transition frequency "
       "omega_c",
       "every interior point of Fig. 3(b)'s lower boundary (central differences along it)")
def _sensitive_transition(data):
    s = data["sensitivity"]
    e = np.abs(np.array(s["transition_elasticity"], float))
    ok = e > threshold("sensitive")
    f = e[np.isfinite(e)]
    return graded(ok, np.isfinite(e)), (
        f"|e| {_nanmin(f):.3g} .. {_nanmax(f):.3g}, > 1 at {_count(ok)} boundary points "
        f"({intervals(s['transition_omega'], ok, 'omega')})")


@claim("gamma_sensitive_speed", "Sec. 4",
       "Gamma is a very sensitive parameter in the system.",
       "|d ln |V| / d ln gamma| > 1 (convention 'sensitive') for the mean speed of both orbits",
       "every (beta, omega) of the atlas where both orbits converged at gamma = 0.06 and 0.1 "
       "(finite differences between them)")
def _sensitive_speed(data):
    v = data["sensitivity"]["speed"]
    return graded_counts(v["elastic"], v["n"] - v["elastic"], v["undecided"]), (
        f"|e| {v['min']:.3g} .. {v['max']:.3g} (median {v['median']:.3g}), > 1 at "
        f"{v['elastic']} of {v['n']} atlas points ({_pct(v['elastic'] / max(v['n'], 1))})")
