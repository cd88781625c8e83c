"""The paper's claims, each decided by a threshold fixed before the results (issue 12),
and the report that states them with the numbers that decide them.

Every checkable sentence of the abstract, Sections 3-4 and the conclusions is a row of
``CLAIMS``: the paper's words and where they are, the threshold and where it comes from
(the paper's own wording, or one of the ``CONVENTIONS`` below, written down before any
result was looked at), the region over which it is decided, and a decider that reads the
numbers computed by the reproduction (``data``: the figure steps of reproduce.py and
evidence.py) and returns the verdict with the deciding numbers.

Verdicts (``VERDICTS``), over the points of the stated region:

- ``supported``: the criterion holds at every point;
- ``partly supported``: it holds on part of the region (the part is named);
- ``not supported``: it fails at every point where it could be decided;
- ``undecided``: no point could be decided (no converged result, or every value within
  its numerical error of the threshold).
"""
import math
from dataclasses import dataclass

import numpy as np

#: the only verdicts a claim can have
VERDICTS = ("supported", "partly supported", "not supported", "undecided")

#: conventions fixed before the results were computed, each with its reason
CONVENTIONS = {
    "agree": (0.05, "'agrees', 'good/excellent agreement', 'very well predicts', "
                    "'accurately captures': relative difference at most 5 % at every point of "
                    "the region (the convention named in issue 12: within 5 % over the whole "
                    "plotted range)"),
    "visual": (0.01, "'not visually distinguishable': the two curves differ by at most 1 % of "
                     "the plotted axis span (a 1.5 pt line on a 3 inch axis is 0.7 % of it)"),
    "stability_margin": (1e-6, "a spectral radius decides stability only where |rho - 1| > "
                               "1e-6 (the multipliers' error at the orbit tolerance 1e-10 with "
                               "monodromy growth up to 1e3 is below 1e-6); closer it is "
                               "undecided"),
    "visible_basin": (0.01, "'each has its own basin' (Fig. 2(c)): each basin covers at least "
                            "1 % of the grid (a region one can see), and at most 1 % of the "
                            "grid converges to neither"),
    "equal": (1e-8, "two computed values are 'equal' within 1e-8, a hundred times the orbit "
                    "tolerance 1e-10"),
    "nonzero": (1e-8, "'nonzero net propulsion': |V| above 1e-8, a hundred times the "
                      "integration error of V at rtol 1e-11"),
    "sensitive": (1.0, "'very sensitive parameter': |d ln Q / d ln gamma| > 1 (elastic "
                       "response: a relative change of gamma changes Q by more, relatively)"),
    "about": (0.5, "'up to beta ~ 1.5': the agreement holds up to beta = 1.5 and is first lost "
                   "between 1.0 and 2.0 (one significant figure: 1.5 +- 0.5)"),
}


def threshold(name):
    return CONVENTIONS[name][0]


def record_choice(data, item, choice, reason):
    """Record a choice the paper leaves open (data["choices"], stated in the report)."""
    data.setdefault("choices", []).append({"item": item, "choice": choice, "reason": reason})


@dataclass
class Claim:
    id: str
    where: str          # the place in the paper
    words: str          # the paper's words
    threshold: str      # the criterion, and where it comes from
    region: str         # what the verdict is decided over (and why)
    decide: object      # data -> (verdict, numbers)


CLAIMS = []


def claim(id, where, words, threshold, region):
    def register(fn):
        CLAIMS.append(Claim(id, where, words, threshold, region, fn))
        return fn
    return register


def graded(holds, decided=None):
    """The verdict from the points of a region: where the criterion holds, and where it
    could be decided at all (module docstring)."""
    holds = np.asarray(holds, bool).ravel()
    decided = np.ones_like(holds) if decided is None else np.asarray(decided, bool).ravel()
    ok = holds & decided
    return graded_counts(int(ok.sum()), int((decided & ~holds).sum()), int((~decided).sum()))


def graded_counts(holds, fails, undecided=0):
    """The verdict from the numbers of points where the criterion holds, fails, and could
    not be decided."""
    if holds + fails == 0:
        return "undecided"
    if fails == 0 and undecided == 0:
        return "supported"
    if holds == 0:
        return "not supported"
    return "partly supported"


def intervals(x, mask, name, fmt="{:.4g}"):
    """The sub-ranges of x (sorted as given) where mask holds, as text."""
    x, mask = np.asarray(x, float), np.asarray(mask, bool)
    if not mask.any():
        return f"nowhere in {name}"
    parts, start = [], None
    for i, m in enumerate(mask):
        if m and start is None:
            start = i
        if start is not None and (not m or i == len(mask) - 1):
            end = i if m else i - 1
            lo, hi = sorted((x[start], x[end]))
            parts.append(f"[{fmt.format(lo)}, {fmt.format(hi)}]" if lo != hi
                         else fmt.format(lo))
            start = None
    return f"{name} in " + " U ".join(parts)


def rel(a, b):
    """|a - b| / |b| (NaN where either is NaN)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.abs(a - b) / np.abs(b)


def _stability(rho, want_stable):
    """(holds, decided) for 'stable' (rho < 1) or 'unstable' at the stability margin."""
    rho = np.asarray([math.nan if r is None else r for r in np.atleast_1d(rho)], float)
    m = threshold("stability_margin")
    decided = np.isfinite(rho) & (np.abs(rho - 1) > m) | np.isinf(rho)
    holds = (rho < 1) if want_stable else (rho > 1)
    return holds & decided, decided


def _nanmax(x):
    x = np.asarray(x, float)
    return float(np.nanmax(x)) if np.isfinite(x).any() else math.nan


def _nanmin(x):
    return -_nanmax(-np.asarray(x, float))


def _value(x):
    """A computed value, NaN where there is none (None or NaN: no root, not converged)."""
    return math.nan if x is None else float(x)


def _show(x, fmt):
    x = _value(x)
    return "no root" if math.isnan(x) else format(x, fmt)


def _count(ok):
    ok = np.asarray(ok, bool)
    return f"{int(ok.sum())} of {ok.size}"


def _pct(x):
    return f"{100 * x:.2f} %"


# ---------------------------------------------------------------- Fig. 2 and the statics

@claim("fig2a_stability", "Sec. 3.1, Fig. 2(a) caption",
       "In (a), omega = 2.5, gamma = 1, beta = 1.1: red solid forward stable solution; blue "
       "dashed unstable backward solution.",
       "spectral radius < 1 (forward) and > 1 (backward) beyond the stability margin "
       "(paper: |lambda_i| < 1; convention 'stability_margin')",
       "the two orbits at the printed parameters")
def _fig2a(data):
    a = data["fig2"]["a"]
    h1, d1 = _stability(a["forward"]["spectral_radius"], True)
    h2, d2 = _stability(a["backward"]["spectral_radius"], False)
    return graded([h1[0], h2[0]], [d1[0], d2[0]]), (
        f"rho forward {a['forward']['spectral_radius']:.6g}, backward "
        f"{a['backward']['spectral_radius']:.6g}")


@claim("fig2b_stability", "Sec. 3.1, Fig. 2(b) caption; abstract ('multiplicity of periodic "
       "solutions')",
       "In (b), omega = 10, gamma = 1, beta = 10: stable solutions around (0, 0) and (pi, 0), "
       "and purple dashed asymmetric unstable periodic solutions.",
       "forward and backward rho < 1, each asymmetric orbit rho > 1, beyond the stability "
       "margin; at least two asymmetric orbits (convention 'stability_margin')",
       "the four orbits at the printed parameters")
def _fig2b(data):
    b = data["fig2"]["b"]
    asym = b["asymmetric"]
    hs, ds = zip(*[_stability(b[k]["spectral_radius"], True) for k in ("forward", "backward")],
                 *[_stability(o["spectral_radius"], False) for o in asym])
    holds = [h[0] for h in hs] + [len(asym) >= 2]
    decided = [d[0] for d in ds] + [True]
    return graded(holds, decided), (
        f"rho forward {b['forward']['spectral_radius']:.6g}, backward "
        f"{b['backward']['spectral_radius']:.6g}; {len(asym)} asymmetric orbits, rho "
        + ", ".join(f"{o['spectral_radius']:.6g}" for o in asym))


@claim("symmetric_means", "Sec. 3.1, Fig. 2",
       "Co-existing symmetric periodic solutions with mean values (theta_mean, phi_mean) = "
       "(0, 0) and (pi, 0) are observed, representing forward and backward motion.",
       "|theta_mean - 0 or pi| and |phi_mean| within 1e-8 (convention 'equal') for orbits "
       "found by F(z) = z, without the symmetry imposed",
       "the forward and backward orbits of Fig. 2(a) and 2(b), Newton from 0.05 away")
def _means(data):
    s = data["symmetric_means"]
    e = np.maximum(np.array(s["theta_mean_error"]), np.abs(np.array(s["phi_mean"])))
    ok = e <= threshold("equal")
    return graded(ok, s["converged"]), "; ".join(
        f"{lab}: {x:.2g}" for lab, x in zip(s["labels"], e)) + " (largest |mean error|)"


@claim("fig2c_basins", "Sec. 3.1, Fig. 2(c)",
       "Each of the two stable periodic solutions has its own basin of attraction; initial "
       "conditions converge to either the forward (red) or backward (blue) solution.",
       "each basin >= 1 % of the grid, at most 1 % of the grid elsewhere (convention "
       "'visible_basin')",
       "the basin grid of Fig. 2(c) (window and grid in the choices)")
def _fig2c(data):
    fr = data["basins"]["fractions"]
    t = threshold("visible_basin")
    rest = sum(v for k, v in fr.items() if k not in ("forward", "backward"))
    holds = [fr["forward"] >= t, fr["backward"] >= t, rest <= t]
    return graded(holds), (f"forward {_pct(fr['forward'])}, backward {_pct(fr['backward'])}, "
                           f"neither {_pct(rest)}; saddles' stable manifolds on the basin "
                           f"boundary: {_manifold(data)}")


def _manifold(data):
    f = data["basins"].get("manifold_on_boundary_fraction")
    return "not computed" if f is None else _pct(f)


@claim("static_instability", "Sec. 1",
       "The swimmer's orientation theta = pi is statically unstable (for b = 0, c > 0).",
       "at beta = 0 the equilibrium (pi, 0) of Eq. 4 has an eigenvalue with positive real "
       "part, and (0, 0) has none (the statement itself: 'unstable')",
       "gamma over the grid in the choices (beta = 0)")
def _static(data):
    s = data["static"]
    g = np.array(s["gamma"])
    back = np.array(s["backward_max_real"])
    fwd = np.array(s["forward_max_real"])
    holds = (back > 0) & (fwd < 0)
    return graded(holds), (f"{intervals(g, holds, 'gamma')}; max Re lambda at (pi, 0): "
                           f"{back.min():.4g} .. {back.max():.4g}, at (0, 0): "
                           f"{fwd.min():.4g} .. {fwd.max():.4g}")


# ------------------------------------------------------------------------- stability

@claim("forward_always_stable", "Sec. 3.1; Sec. 4",
       "Unlike the forward motion which is always stable ... In the forward direction, the "
       "motion is always stable.",
       "forward rho < 1 beyond the stability margin at every point (convention "
       "'stability_margin')",
       "the stability atlas (gamma = 0, 0.06, 0.1, 1; beta in [0.5, 6], omega in [0.5, 20]) "
       "and every forward branch of Fig. 4 and 5")
def _forward(data):
    a = data["atlas"]["forward_radius"]
    branch_rho = np.array(data["forward_branch_radii"], float)
    h, d = _stability(branch_rho, True)
    holds = a["stable"] + int(h.sum())
    fails = a["unstable"] + int((d & ~h).sum())
    undecided = a["undecided"] + int((~d).sum())
    return graded_counts(holds, fails, undecided), (
        f"{a['n'] + len(h)} orbits: {holds} stable, {fails} unstable, {undecided} within the "
        f"margin or not converged ({a['unconverged']} atlas points without a converged "
        f"orbit); largest rho {a['max']:.6g} in the atlas (at {a['worst']}), "
        f"{_nanmax(branch_rho):.6g} on the branches")


def _pitchforks(data):
    """Every pitchfork the run computed: on the Fig. 3 boundaries (a criticality per
    boundary point) and in the Fig. 4 windows."""
    rows = []
    for tag in "ab":
        b, _ = _boundary(data, tag)
        for w, v, c, e in zip(b["omega"], b["value"], b["criticality_coefficient"],
                              b["criticality_error"]):
            rows.append((f"3({tag})", w, v, c, e))
    for tag, f in data["fig4"].items():
        for p in f["pitchfork_list"]:
            rows.append((f"4({tag})", p["value"], p["value"], p["coefficient"],
                         p["coefficient_error"]))
    return rows


@claim("subcritical_pitchfork", "Sec. 3.1; Fig. 4 caption; Sec. 4; abstract",
       "In the backward direction the swimmer shows stability transition with subcritical "
       "pitchfork bifurcation, upon varying a single parameter out of beta, gamma, omega.",
       "normal-form coefficient c < 0 (subcritical) by more than its error estimate at "
       "every transition point (the statement itself; c's error: the difference at two "
       "successive finite-difference steps, normal_form.py)",
       "every point of the continued Fig. 3 boundaries in the plot windows (both sides of "
       "the nose) and every pitchfork in the Fig. 4 windows")
def _subcritical(data):
    rows = _pitchforks(data)
    c = np.array([math.nan if r[3] is None else r[3] for r in rows], float)
    e = np.array([math.nan if r[4] is None else r[4] for r in rows], float)
    decided = np.isfinite(c) & np.isfinite(e) & (np.abs(c) > e)
    holds = decided & (c < 0)
    sup = [(r[0], r[1], r[2]) for r, ok, d in zip(rows, holds, decided) if d and not ok]
    und = [(r[0], r[1], r[2]) for r, d in zip(rows, decided) if not d]
    sup_err = e[decided & ~holds] / np.abs(c[decided & ~holds])
    return graded(holds, decided), (
        f"{int(holds.sum())} of {len(rows)} transition points subcritical ({_beyond(data)}), "
        f"{len(sup)} "
        f"supercritical{_where(sup)}"
        + (f" with error estimates {_pct(sup_err.min())} .. {_pct(sup_err.max())} of |c|"
           if sup else "") + f", {len(und)} undetermined{_where(und)}")


def _beyond(data):
    """What the Fig. 3 boundaries hold beyond their plot windows (not counted)."""
    out = []
    for tag in "ab":
        b = data["fig3"][tag]["boundary"]
        inside, _ = _boundary(data, tag)
        n = len(b["omega"]) - len(inside["omega"])
        if n:
            c = np.array([_value(x) for x in b["criticality_coefficient"]])
            e = np.array([_value(x) for x in b["criticality_error"]])
            keep = ~np.isin(np.array(b["omega"], float), inside["omega"])
            sub = int(((c < 0) & (np.abs(c) > e))[keep].sum())
            out.append(f"Fig. 3({tag}): {n} points beyond the plot window, not counted, "
                       f"{sub} of them decided subcritical")
    return "; ".join(out) or "no point beyond the Fig. 3 plot windows"


def _where(pts, n=3):
    if not pts:
        return ""
    return " (" + "; ".join(f"Fig. {f}: omega {w:.4g}, value {v:.4g}" for f, w, v in pts[:n]) \
        + (f"; {len(pts) - n} more" if len(pts) > n else "") + ")"


def _distinct(branches):
    """The asymmetric branches of a window, each once (a branch switched onto from both of
    its pitchforks is listed twice, the second with ``duplicate_of``)."""
    return [br for br in branches if br.get("duplicate_of") is None]


@claim("asymmetric_unstable", "Sec. 3.1; Fig. 2(b), Fig. 4 captions",
       "A pair of asymmetric branches of unstable periodic solutions begins to evolve.",
       "rho > 1 beyond the stability margin at every point of every asymmetric branch (the "
       "pitchfork end points, where rho = 1, excluded)",
       "every asymmetric branch of the Fig. 4 windows and the asymmetric orbits of Fig. 2(b)")
def _asym_unstable(data):
    rho = []
    for f in data["fig4"].values():
        for br in _distinct(f["asymmetric"]):
            rho += list(br["spectral_radius"])[1:-1]
    rho += [o["spectral_radius"] for o in data["fig2"]["b"]["asymmetric"]]
    h, d = _stability(rho, False)
    r = np.array([math.nan if x is None else x for x in rho], float)
    return graded(h, d), (f"{int(h.sum())} of {len(h)} asymmetric orbits unstable; smallest "
                          f"rho {_nanmin(r):.6g}")


# ------------------------------------------------------------ bifurcation conditions

def _boundary(data, tag):
    """The points of Fig. 3(tag)'s continued boundary inside its plot window (the curve is
    continued a little past the window's edge, which the axes clip), as arrays, and the
    number of points outside."""
    f = data["fig3"][tag]
    (w0, w1), (v0, v1) = f["plot_window"]["omega"], f["plot_window"]["value"]
    b = f["boundary"]
    w, v = np.array(b["omega"], float), np.array(b["value"], float)
    inside = (w >= w0) & (w <= w1) & (v >= v0) & (v <= v1)
    out = {k: (np.array(x, float) if k not in ("part", "asymptotic_messages", "hb_messages")
               else np.array(x, object))[inside] for k, x in b.items()}
    return out, int((~inside).sum())


@claim("eq20_agrees", "Sec. 3.2.2, Fig. 3; Sec. 4",
       "Bifurcation condition calculated from the approximate Eq. (20) ... showing excellent "
       "agreement with the numerical results.",
       "|Eq. 20 - numeric| / numeric <= 5 % at every point (convention 'agree'); a point where "
       "Eq. 20 has no root fails",
       "every point of the continued boundary in both Fig. 3 panels (the plotted window, both "
       "sides of the nose)")
def _eq20(data):
    return _on_boundary(data, "asymptotic")


def _on_boundary(data, key):
    """(verdict, text) of a closed form on the Fig. 3 boundary (``key``: 'asymptotic' for
    Eq. 20, 'linear' for R1) against the numerical boundary, by the 'agree' convention."""
    out, holds = [], []
    for tag in "ab":
        b, outside = _boundary(data, tag)
        r = rel(b[key], b["value"])
        ok = r <= threshold("agree")
        holds.append(ok)
        part = np.array([p == "lower" for p in b["part"]], bool)
        out.append(f"3({tag}): holds at {int(ok.sum())} of {len(ok)} points in the window "
                   f"({outside} beyond it not counted), "
                   f"{intervals(b['omega'][part], ok[part], 'lower-boundary omega')}; upper "
                   f"boundary {int(ok[~part].sum())} of {int((~part).sum())}; largest "
                   f"difference {_pct(_nanmax(r))}, {int(np.isnan(r).sum())} points without "
                   "a root")
    return graded(np.concatenate(holds)), "; ".join(out)


@claim("linear_response_transition", "not in the paper: docs/derivation.md, Section 11; Fig. 3",
       "(Not in the paper.) The linear response of the symmetric backward orbit gives its "
       "stability transition at gamma (omega^2 + 144) = 18 beta^2 (R1, the leading order of "
       "Eq. 20).",
       "|R1 - numeric| / numeric <= 5 % at every point (convention 'agree'), as Eq. 20's row",
       "every point of the continued boundary in both Fig. 3 panels (the plotted window, both "
       "sides of the nose)")
def _linear_transition(data):
    return _on_boundary(data, "linear")


@claim("eq15_indistinguishable", "Sec. 3.2.2, Fig. 3",
       "We also calculated the exact bifurcation condition from Eq. (15), and its curves are "
       "not visually distinguishable in Fig. 3.",
       "|Eq. 15 - Eq. 20| <= 1 % of the plotted axis span (the main panel's) at every "
       "point (convention 'visual'); a point where only one of them has a root fails, one "
       "where neither has is undecided",
       "every point of the continued boundary in both Fig. 3 panels")
def _eq15(data):
    out, holds = [], []
    for tag in "ab":
        b, _ = _boundary(data, tag)
        lo, hi = data["fig3"][tag]["plot_window"]["value"]
        d = np.abs(b["hb"] - b["asymptotic"]) / (hi - lo)
        neither = np.isnan(b["hb"]) & np.isnan(b["asymptotic"])
        ok = d <= threshold("visual")
        holds.append((ok, ~neither))
        out.append(f"3({tag}): {_count(ok)} points within 1 % of the main panel's "
                   f"{data['fig3'][tag]['vary']} span {hi - lo:.4g}, largest difference "
                   f"{_pct(_nanmax(d))}, {int(neither.sum())} points where neither has a "
                   f"root (undecided), {intervals(b['omega'], ok, 'omega')}")
    return graded(np.concatenate([h for h, _ in holds]),
                  np.concatenate([d for _, d in holds])), "; ".join(out)


@claim("hb_transitions", "Sec. 3.2, Fig. 4; Sec. 4",
       "Solutions of (12) give nice plot of the pitchfork bifurcation (see Fig. 4) and the "
       "result is compared with numerical simulation ... The harmonic balance approach ... "
       "very well predicts the symmetric and asymmetric branches of the bifurcation.",
       "|Eq. 15 - numeric| / numeric <= 5 % at every pitchfork (convention 'agree')",
       "every pitchfork of the backward orbit in the Fig. 4 windows")
def _hb_transitions(data):
    rows = [(t, p["value"], _value(p["hb"])) for t, f in data["fig4"].items()
            for p in f["pitchfork_list"]]
    r = np.array([rel(h, v) for _, v, h in rows], float)
    ok = r <= threshold("agree")
    asym = [_value(p["asymptotic"]) for f in data["fig4"].values() for p in f["pitchfork_list"]]
    return graded(ok), "; ".join(f"4({t}): {v:.6g} vs Eq. 15 {_show(h, '.6g')}"
                                 f" ({'-' if math.isnan(x) else _pct(x)}; Eq. 20 "
                                 f"{_show(a, '.6g')})"
                                 for (t, v, h), x, a in zip(rows, r, asym))


@claim("hb_symmetric_branch", "Sec. 3.2, Fig. 4; Sec. 4",
       "The harmonic balance approach together with the small-angle approximation ... very "
       "well predicts the symmetric ... branches.",
       "first-harmonic amplitude of theta (Eq. 12 with a0 = 0) within 5 % of the numerical "
       "orbit's (convention 'agree'; theta_mean = pi holds by symmetry in both)",
       "the backward symmetric branch at the points in the choices across each Fig. 4 window")
def _hb_symmetric(data):
    return _agreement([(f"4({tag})", v["values"], rel(v["hb_amplitude"], v["numeric_amplitude"]),
                        v["vary"]) for tag, v in data["hb_symmetric"].items()])


def _agreement(rows):
    """(verdict, text) of the 'agree' convention over rows of (label, x, relative
    difference, name of x)."""
    holds, out = [], []
    for label, x, r, name in rows:
        ok = r <= threshold("agree")
        holds.append(ok)
        out.append(f"{label}: within 5 % at {_count(ok)} points, largest difference "
                   f"{_pct(_nanmax(r))}, {intervals(x, ok, name)}")
    return graded(np.concatenate(holds)), "; ".join(out)


@claim("hb_asymmetric_branch", "Sec. 3.2, Fig. 4; Sec. 4",
       "Solutions of (12) give nice plot of the pitchfork bifurcation (Fig. 4) ... very well "
       "predicts the ... asymmetric branches.",
       "|a0 (first harmonic) - a0 (numeric)| <= 5 % of the numerical branch's largest |a0| in "
       "the window, at each numerical point where a first-harmonic solution exists at the "
       "same parameter (convention 'agree'); a numerical point without one fails",
       "every asymmetric branch in the Fig. 4 windows (a0 = theta_mean - pi)")
def _hb_asymmetric(data):
    out, holds = [], []
    for tag, f in data["fig4"].items():
        hb = f["hb_asymmetric"]
        x_hb, a_hb = np.array(hb["values"], float), np.abs(np.array(hb["a0"], float))
        order = np.argsort(x_hb)
        x_hb, a_hb = x_hb[order], a_hb[order]
        for br in _distinct(f["asymmetric"]):
            x = np.array(br["values"], float)
            a = np.abs(np.array(br["theta_mean"], float) - math.pi)
            inside = (x >= x_hb[0]) & (x <= x_hb[-1]) if len(x_hb) else np.zeros(len(x), bool)
            pred = np.where(inside, np.interp(x, x_hb, a_hb) if len(x_hb) else np.nan, np.nan)
            err = np.abs(pred - a) / _nanmax(a)
            ok = err <= threshold("agree")
            holds.append(ok)
            out.append(f"4({tag}) {br['label']}: within 5 % at {_count(ok)} points, largest "
                       f"difference {_pct(_nanmax(err))} of max |a0| = {_nanmax(a):.4g}, "
                       f"{intervals(x, ok, f['vary'])}")
    return graded(np.concatenate(holds)), "; ".join(out)


@claim("small_phi_reduction", "Sec. 3.2",
       "Small-angle linear approximation in the joint angle phi results in a second-order "
       "nonlinear equation in theta only, which accurately captures (numerically) the "
       "dynamic.",
       "max over the period of |theta (Eq. 8) - theta (Eq. 4)| <= 5 % of theta's amplitude "
       "(half its peak-to-peak) (convention 'agree'); Eq. 8 solved by N-harmonic balance "
       "converged in N",
       "forward and backward orbits at the paper's parameter points (Fig. 2(a), 2(b), the "
       "Fig. 4 starting points and transitions)")
def _small_phi(data):
    s = data["small_phi"]
    r = np.array([math.nan if v is None else v for v in s["error"]], float)
    ok = r <= threshold("agree")
    decided = np.array(s["converged"], bool)
    return graded(ok, decided), "; ".join(
        f"{lab}: {'-' if math.isnan(x) else _pct(x)}" for lab, x in zip(s["labels"], r))


# -------------------------------------------------------------------------- speeds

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


def claims(data):
    """Every claim decided on ``data``: a list of dicts (id, where, words, threshold,
    region, verdict, evidence)."""
    out = []
    for c in CLAIMS:
        verdict, evidence = c.decide(data)
        assert verdict in VERDICTS, verdict
        out.append({"id": c.id, "where": c.where, "claim": c.words, "threshold": c.threshold,
                    "region": c.region, "verdict": verdict, "evidence": evidence})
    return out


def _cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def report(data, checklist, mode, seconds):
    """report.md: the conventions, the claims table (each row with the paper's words, the
    threshold and its source, the region, the verdict and the deciding numbers), every
    choice the paper leaves open with its reason, and the numbers behind the figures."""
    counts = {v: sum(c["verdict"] == v for c in checklist) for v in VERDICTS}
    lines = [f"# Reproduction of Paul, Or & Gendelman ({mode} run, {seconds:.0f} s)", "",
             "Generated by `python -m swimcore reproduce`; every number below is computed "
             "by this run. Each claim is decided by a threshold from the paper's own words "
             "or from a convention fixed before the results (below); a claim that holds on "
             "part of its region is 'partly supported', with the part.", "",
             "Verdicts: " + ", ".join(f"{n} {v}" for v, n in counts.items()) + ".", "",
             "## Conventions", "", "| name | value | meaning and reason |", "|---|---|---|"]
    lines += [f"| {k} | {v:g} | {_cell(why)} |" for k, (v, why) in CONVENTIONS.items()]
    lines += ["", "## Equations used", "",
              "The closed forms are the derived ones where the print differs (README.md, "
              "'Errata'; docs/derivation.md):", "",
              "- Eq. 20 with the root a1 = 2(sqrt(S) - 8 omega) / (15 beta) of Eq. 17: as "
              "printed, 32 omega (sqrt(S) + 8 omega) + 10 gamma (5 omega^2 + 144) is positive "
              "for every beta, omega > 0, gamma >= 0, so the printed Eq. 20 has no root at all "
              "and could not give a transition;",
              "- Eq. 23 (the phi equation about theta = pi) as derived; the c1, d1 of Eq. 24 "
              "that follow from it are the printed ones, and enter Eq. 27;",
              "- Eq. 27 as printed (dashed in Fig. 5); beside it, dash-dot, the whole mean of "
              "Eq. 26 with the gamma terms Eq. 27 drops as higher order; the forward orbit's "
              "Eq. 27, which the paper says 'can be obtained in a similar way', is derived the "
              "same way about theta = 0;",
              "- Eq. 15 (first harmonic, Eq. 12-14) and Eq. 8 (the small-phi reduction) as "
              "derived (they agree with the print);",
              "- not in the paper (docs/derivation.md, Sections 11 and 14): the linear-response "
              "transition R1, gamma (omega^2 + 144) = 18 beta^2, beside Eq. 15 and 20 in Fig. 3, "
              "and the exact small-beta speed R2, V = +-beta^2 V2(+-gamma, omega), beside Eq. 27 "
              "in Fig. 5(a) and (c)."]
    lines += ["", "## Claims", "",
              "| # | claim (paper's words; where) | threshold (source) | region | verdict | "
              "deciding numbers |", "|---|---|---|---|---|---|"]
    for i, c in enumerate(checklist, 1):
        lines.append(f"| {i} `{c['id']}` | {_cell(c['claim'])} ({_cell(c['where'])}) | "
                     f"{_cell(c['threshold'])} | {_cell(c['region'])} | **{c['verdict']}** | "
                     f"{_cell(c['evidence'])} |")
    lines += ["", "## Choices the paper leaves open", "", "| what | choice | reason |",
              "|---|---|---|"]
    lines += [f"| {_cell(c['item'])} | {_cell(c['choice'])} | {_cell(c['reason'])} |"
              for c in data.get("choices", [])]
    lines += ["", "## Stability transitions of the backward orbit (Fig. 4 windows)", "",
              "| figure | varied | fixed | numeric | first harmonic (Eq. 15) | asymptotic "
              "(Eq. 20) | criticality |", "|---|---|---|---|---|---|---|"]
    for tag, v in data["fig4"].items():
        fixed = ", ".join(f"{k} = {x:g}" for k, x in v["fixed"].items())
        for p in v["pitchfork_list"]:
            lines.append(f"| 4({tag}) | {v['vary']} | {fixed} | {p['value']:.8f} | "
                         f"{_show(p['hb'], '.8f')} | {_show(p['asymptotic'], '.8f')} | "
                         f"{p['criticality']} |")
    lines += ["", "## Optima (Fig. 5)", "", "| figure | branch | quantity | at | value | stable |",
              "|---|---|---|---|---|---|"]
    for t in "abc":
        f = data["fig5"][t]
        for k, o in f["optima"].items():
            lines.append(f"| 5({t}) | {k} | {f['quantity']} | {f['vary']} = {o['value']:.6f} | "
                         f"{o[f['quantity']]:.6f}{'' if o['interior'] else ' (edge)'} | "
                         f"{'yes' if o['stable'] else 'no'} |")
    lines += ["", "## Fig. 2", ""]
    for tag in "ab":
        for k in ("forward", "backward"):
            o = data["fig2"][tag][k]
            lines.append(f"- 2({tag}) {k}: V = {o['V']:.6f}, spectral radius "
                         f"{o['spectral_radius']:.4f} ({'stable' if o['stable'] else 'unstable'})")
    for o in data["fig2"]["b"]["asymmetric"]:
        lines.append(f"- 2(b) asymmetric: theta_mean = {o['theta_mean']:.6f}, spectral radius "
                     f"{o['spectral_radius']:.4f} ({'stable' if o['stable'] else 'unstable'})")
    a = data["atlas"]
    lines += ["", f"Stability atlas (`atlas.png`, `atlas.nc`): gamma = "
              f"{', '.join(f'{g:g}' for g in a['gammas'])}, beta in [0.5, 6], omega in [0.5, 20], "
              f"{a['grid'][0]} x {a['grid'][1]} grid per gamma, {a['seconds']:.1f} s; converged: "
              f"forward {100 * a['forward_converged_fraction']:.2f} %, backward "
              f"{100 * a['backward_converged_fraction']:.2f} %."]
    b = data["basins"]
    lines += ["", f"Basins (Fig. 2(c), {b['grid'][0]} x {b['grid'][1]} grid, "
              f"{b['seconds']:.1f} s): " + ", ".join(f"{k} {100 * v:.2f} %"
                                                    for k, v in b["fractions"].items()), ""]
    return "\n".join(lines) + "\n"
