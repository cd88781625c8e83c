"""The claims on the bifurcation conditions: Eq. 15 and 20 against the numerical
transition, harmonic balance against the branches, the small-phi reduction (Sec. 3.2).
"""
import math

import numpy as np

from .rules import (_agreement, _boundary, _count, _distinct, _nanmax, _pct, _show, _value, claim,
                    graded, intervals, rel, threshold)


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
