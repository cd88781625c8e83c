"""The claims on the bifurcation conditions: Eq. 15 and 20 against the numerical
transition, harmonic balance against the branches, the small-phi reduction (Sec. 3.2).
"""

import math

import numpy as np

from .rules import (
    _agreement,
    _boundary,
    _count,
    _distinct,
    _nanmax,
    _pct,
    _show,
    _stability,
    _value,
    claim,
    finding,
    graded,
    intervals,
    rel,
    threshold,
    vacuous,
)


@claim(
    "eq20_agrees",
    "Sec. 3.2.2, Fig. 3; Sec. 4",
    "Bifurcation condition calculated from the approximate Eq. (20) ... showing excellent "
    "agreement with the numerical results.",
    "|Eq. 20 - numeric| / numeric <= 5 % at every point (convention 'agree'); a point where "
    "Eq. 20 has no root fails",
    "every point of the continued boundary in both Fig. 3 panels (the plotted window, both "
    "sides of the nose)",
)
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
        out.append(
            f"3({tag}): holds at {int(ok.sum())} of {len(ok)} points in the window "
            f"({outside} beyond it not counted), "
            f"{intervals(b['omega'][part], ok[part], 'lower-boundary omega')}; upper "
            f"boundary {int(ok[~part].sum())} of {int((~part).sum())}; largest "
            f"difference {_pct(_nanmax(r))}, {int(np.isnan(r).sum())} points without "
            "a root"
        )
    return graded(np.concatenate(holds)), "; ".join(out)


@finding(
    "linear_response_transition",
    "The linear-response transition R1 (docs/derivation.md, Section 11)",
    "not in the paper: the linear response of the symmetric backward orbit gives its "
    "stability transition at gamma (omega^2 + 144) = 18 beta^2, the leading order of "
    "Eq. 20; drawn dash-dot in Fig. 3",
)
def _linear_finding(data):
    return "on the Fig. 3 boundaries, by the 'agree' convention: " + _linear_transition(data)[1]


def _linear_transition(data):
    """(grade, text) of R1 on the Fig. 3 boundaries by the 'agree' convention, as Eq. 20's
    row (the grade is not a verdict: R1 is not the paper's)."""
    return _on_boundary(data, "linear")


@claim(
    "eq15_indistinguishable",
    "Sec. 3.2.2, Fig. 3",
    "We also calculated the exact bifurcation condition from Eq. (15), and its curves are "
    "not visually distinguishable in Fig. 3.",
    "|Eq. 15 - Eq. 20| <= 1 % of the plotted axis span (the main panel's) at every "
    "point (convention 'visual'); a point where only one of them has a root fails, one "
    "where neither has is undecided",
    "every point of the continued boundary in both Fig. 3 panels",
)
def _eq15(data):
    out, holds = [], []
    for tag in "ab":
        b, _ = _boundary(data, tag)
        lo, hi = data["fig3"][tag]["plot_window"]["value"]
        d = np.abs(b["hb"] - b["asymptotic"]) / (hi - lo)
        neither = np.isnan(b["hb"]) & np.isnan(b["asymptotic"])
        ok = d <= threshold("visual")
        holds.append((ok, ~neither))
        out.append(
            f"3({tag}): {_count(ok)} points within 1 % of the main panel's "
            f"{data['fig3'][tag]['vary']} span {hi - lo:.4g}, largest difference "
            f"{_pct(_nanmax(d))}, {int(neither.sum())} points where neither has a "
            f"root (undecided), {intervals(b['omega'], ok, 'omega')}"
        )
    return graded(
        np.concatenate([h for h, _ in holds]), np.concatenate([d for _, d in holds])
    ), "; ".join(out)


@claim(
    "hb_transitions",
    "Sec. 3.2, Fig. 4",
    "Solutions of (12) give nice plot of the pitchfork bifurcation (see Fig. 4) and the "
    "result is compared with numerical simulation.",
    "|Eq. 15 - numeric| / numeric <= 5 % at every pitchfork (convention 'agree')",
    "every pitchfork of the backward orbit in the Fig. 4 windows inside the regime the "
    "harmonic balance speaks of (omega > 1, convention 'scaling'; the others vacuous, not "
    "counted)",
    reading="the pitchfork of Fig. 4 is where the branches of Eq. 12 meet: its place "
    "(Eq. 15) is what the sentence compares with the numerics; the branches "
    "themselves are rows hb_symmetric_branch and hb_asymmetric_branch. The Fig. 4(c) "
    "window here starts at omega = 0.4 to hold the second pitchfork (omega 0.579), "
    "which the paper's panel may not show and which lies outside the harmonic "
    "balance's regime (omega > 1, Sec. 3.2.2): the sentence does not speak of it, so it "
    "is named, with its numbers, and not counted (convention 'vacuous')",
)
def _hb_transitions(data):
    rows = [
        (t, p["value"], _value(p["hb"]), f["fixed"].get("omega", p["value"]))
        for t, f in data["fig4"].items()
        for p in f["pitchfork_list"]
    ]
    r = np.array([rel(h, v) for _, v, h, _ in rows], float)
    inside = np.array([w > threshold("scaling") for *_, w in rows], bool)
    ok = r <= threshold("agree")
    h, d = vacuous(ok, np.ones(len(rows), bool), inside)
    asym = [_value(p["asymptotic"]) for f in data["fig4"].values() for p in f["pitchfork_list"]]
    return graded(h, d), "; ".join(
        f"4({t}): {v:.6g} vs Eq. 15 {_show(hb, '.6g')}"
        f" ({'-' if math.isnan(x) else _pct(x)}; Eq. 20 "
        f"{_show(a, '.6g')})" + ("" if i else " (omega < 1: outside the regime, not counted)")
        for (t, v, hb, _), x, a, i in zip(rows, r, asym, inside)
    )


@claim(
    "hb_symmetric_branch",
    "Sec. 3.2, Fig. 4; Sec. 4",
    "The harmonic balance approach together with the small-angle approximation ... very "
    "well predicts the symmetric ... branches.",
    "at every point the first-harmonic symmetric solution (Eq. 12 with a0 = 0) exists, and "
    "so its theta_mean = pi + a0 = pi, and the numerical orbit's theta_mean is pi within "
    "1e-8 (convention 'equal')",
    "the backward symmetric branch at the points in the choices across each Fig. 4 window",
    reading="the symmetric branch of Fig. 4 is what Fig. 4 plots: theta_mean against the "
    "parameter, pi throughout; harmonic balance gets it exactly wherever its "
    "symmetric solution exists. The first-harmonic amplitude, which the paper "
    "neither plots nor claims, is reported beyond the paper",
)
def _hb_symmetric(data):
    out, holds = [], []
    for tag, v in data["hb_symmetric"].items():
        exists = np.isfinite(np.array(v["hb_amplitude"], float))
        err = np.abs(np.array(v["numeric_theta_mean"], float) - math.pi)
        ok = exists & (err <= threshold("equal"))
        holds.append(ok)
        out.append(
            f"4({tag}): {_count(ok)} points, |theta_mean - pi| <= {_nanmax(err):.2g}, "
            f"first-harmonic solution at {_count(exists)}"
        )
    return graded(np.concatenate(holds)), "; ".join(out)


@finding(
    "hb_first_harmonic",
    "The first-harmonic amplitude on the symmetric branch",
    "the paper neither plots nor claims theta's amplitude on the symmetric branch (Fig. 4 "
    "plots theta_mean); compared by the 'agree' convention",
)
def _hb_amplitude(data):
    return _agreement(
        [
            (f"4({tag})", v["values"], rel(v["hb_amplitude"], v["numeric_amplitude"]), v["vary"])
            for tag, v in data["hb_symmetric"].items()
        ]
    )[1]


@claim(
    "hb_asymmetric_branch",
    "Sec. 3.2, Fig. 4; Sec. 4",
    "Solutions of (12) give nice plot of the pitchfork bifurcation (Fig. 4) ... very well "
    "predicts the ... asymmetric branches.",
    "|a0 (first harmonic) - a0 (numeric)| <= 5 % of the numerical branch's largest |a0| in "
    "the window, at each numerical point where a first-harmonic solution exists at the "
    "same parameter (convention 'agree'); a numerical point without one fails",
    "every asymmetric branch in the Fig. 4 windows (a0 = theta_mean - pi)",
)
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
            out.append(
                f"4({tag}) {br['label']}: within 5 % at {_count(ok)} points, largest "
                f"difference {_pct(_nanmax(err))} of max |a0| = {_nanmax(a):.4g}, "
                f"{intervals(x, ok, f['vary'])}"
            )
    return graded(np.concatenate(holds)), "; ".join(out)


@claim(
    "small_phi_reduction",
    "Sec. 3.2",
    "Small-angle linear approximation in the joint angle phi results in a second-order "
    "nonlinear equation in theta only, which accurately captures (numerically) the "
    "dynamic.",
    "max over the period of |theta (Eq. 8) - theta (Eq. 4)| <= 5 % of theta's amplitude "
    "(half its peak-to-peak) (convention 'agree'); Eq. 8 solved by N-harmonic balance "
    "converged in N",
    "forward and backward orbits at the paper's parameter points (Fig. 2(a), 2(b), the "
    "Fig. 4 starting points and transitions) where phi is small (convention "
    "'small_angle'; the others vacuous, not counted)",
    reading="the sentence speaks of the small-angle regime it assumes: an orbit whose phi "
    "leaves it (Fig. 2(b): max |phi| ~ 1.8 rad) is outside what the "
    "approximation claims, vacuous (not counted), not a failure",
)
def _small_phi(data):
    s = data["small_phi"]
    r = np.array([math.nan if v is None else v for v in s["error"]], float)
    phi = np.array(s["phi_max"], float)
    small = phi <= threshold("small_angle")
    h, d = vacuous(r <= threshold("agree"), np.array(s["converged"], bool), small)
    return (
        graded(h, d),
        f"within 5 % at {int(h.sum())} of {int(d.sum())} small-angle orbits, "
        f"{int((~small).sum())} orbits with max |phi| > {threshold('small_angle'):.3g} "
        "(vacuous: the claim does not apply there, not counted): "
        + "; ".join(
            f"{lab}: {'-' if math.isnan(x) else _pct(x)} (max |phi| {f:.3g}"
            f"{'' if sm else ', not small'})"
            for lab, x, f, sm in zip(s["labels"], r, phi, small)
        ),
    )


@claim(
    "kapitza_eq8",
    "Sec. 3.2 (after Eq. 8)",
    "For zero excitation beta = 0 and gamma > 0, the system has a stable equilibrium point "
    "at theta = 0 and an unstable one at the inverted position theta = pi. For nonzero "
    "excitation beta > 0, there is a periodic solution oscillating around theta_mean = 0 "
    "which is always stable, while stability of the solution with theta_mean = pi may "
    "transition depending on system parameter values.",
    "Eq. 8 itself: at beta = 0 the linearisation at theta = 0 has only eigenvalues with "
    "negative real part and at pi one with positive real part; for beta > 0 its forward "
    "periodic orbit has rho < 1 at every point and its backward orbit has rho < 1 at some "
    "and rho > 1 at others (stability margin; the statement itself)",
    "beta = 0: the gammas of static_instability; beta > 0: Eq. 8's orbits along Fig. "
    "4(c)'s line (beta = 1, gamma = 0.06) at the omegas in the choices",
    reading="the statements are about the reduced Eq. 8 ('the system in (8)'), so they are "
    "decided on Eq. 8's own equilibria and periodic orbits, not on Eq. 4's (rows "
    "static_instability, forward_always_stable)",
)
def _kapitza(data):
    k = data["kapitza"]
    eq = [(f < 0) and (b > 0) for f, b in zip(k["forward_max_real"], k["backward_max_real"])]
    hf, df = _stability(k["forward_rho"], True)
    hb, db = _stability(k["backward_rho"], True)
    ub, _ = _stability(k["backward_rho"], False)
    transition = bool(hb.any() and ub.any())
    holds = list(eq) + list(hf) + [transition]
    decided = [True] * len(eq) + list(df) + [bool(db.any())]
    om = np.array(k["omega"], float)
    return graded(holds, decided), (
        f"beta = 0: theta = 0 stable and pi unstable at {sum(eq)} of {len(eq)} gammas; "
        f"beta > 0: forward rho {_nanmax(k['forward_rho']):.4g} at most, stable at "
        f"{_count(hf)} omegas; backward stable {intervals(om, hb, 'omega')}, unstable "
        f"{intervals(om, ub, 'omega')}"
    )
