"""Fig. 5: the mean speed (a, b) and displacement (c) along omega and beta, the optima, and
Eq. 27 beside them.
"""

import math

import numpy as np

from generated.asymptotic import small_amplitude_speed_backward, small_amplitude_speed_forward

from ..approximations.harmonic import asymptotic_speed
from ..bifurcations.branches import continue_branch
from ..bifurcations.speed import optimum
from . import figures as F
from .claims.rules import record_choice as _choice
from .windows import FIG5, FIG5_LARGER_GAMMA, SMALL_BETA_MAX, SMALL_BETA_PANELS


def _step_max(window, steps, log):
    """The largest continuation step for ``steps`` points over the window, a quarter of
    it where the window is drawn on a log axis (Fig. 4(c), 5(a)): its low end, below
    omega = 1, spans half the figure."""
    return (window[1] - window[0]) / steps / (4 if log else 1)


def _speed_branches(params, vary, to, steps, log):
    """The forward and backward branches at params and the forward one at gamma = 0 (Fig. 5),
    each with Eq. 27 (as printed) and the whole mean of Eq. 26 (with the gamma terms that
    Eq. 27 drops) and the exact small-beta law R2 (not in the paper) at its points:
    {key: (Branch, eq27, eq27_full, small_beta)}, speeds V."""
    step_max = _step_max((getattr(params, vary), to), steps, log)
    out = {}
    for key, p, branch in (
        ("forward", params, "forward"),
        ("backward", params, "backward"),
        ("forward_gamma0", params.replace(gamma=0.0), "forward"),
    ):
        br = continue_branch(p, vary, to, branch, step_max=step_max, max_points=2000)
        eq27 = [
            np.array([asymptotic_speed(p.replace(**{vary: x}), branch, form) for x in br.values])
            for form in ("eq27", "full")
        ]
        law = (
            small_amplitude_speed_backward
            if branch == "backward"
            else small_amplitude_speed_forward
        )
        small = np.array([law(*p.replace(**{vary: x}).as_tuple())[0] for x in br.values])
        out[key] = (br, *eq27, small)
    return out


def _small_beta_inset(branches, quantity, transitions):
    """Fig. 5(c)'s inset: from the window's start to 1.5 times the backward orbit's first
    transition (beta ~ 0.92), where the backward branch is unstable (dotted) and X ~ beta^2
    is small beside the rest of the figure; y from the numerical branches there, padded.
    ((x0, x1), (y0, y1), bounds in axes fraction), or None without a transition."""
    if not transitions:
        return None
    x0 = min(float(br.values[0]) for br in branches.values())
    x1 = 1.5 * min(transitions)
    ys = np.concatenate(
        [np.asarray(getattr(br, quantity))[np.asarray(br.values) <= x1] for br in branches.values()]
    )
    lo, hi = float(np.min(ys)), float(np.max(ys))
    pad = 0.15 * (hi - lo)
    return (x0, x1), (lo - pad, hi + pad), (0.07, 0.56, 0.36, 0.4)


def fig5(out, cfg, data):
    res = {}
    for tag, params, vary, to, quantity in FIG5:
        log_x = vary == "omega"  # (a) and (b): omega on a log axis
        curves = _speed_branches(params, vary, to, cfg["steps"], log=log_x)
        brs = {k: c[0] for k, c in curves.items()}
        opts = {k: optimum(b, quantity) for k, b in brs.items()}
        asym = []
        # Eq. 27 as printed (dashed); the whole mean of Eq. 26 (not in the paper) is in the
        # data only: drawn dash-dot beside Eq. 27 it added a curve per branch that the paper
        # does not draw and hid the numerical ones
        for key, colour in (("forward", F.RED), ("backward", F.BLUE)):
            br, eq27, _full, small = curves[key]
            scale = 2 * math.pi / br.values if vary == "omega" else 2 * math.pi / params.omega
            drawn = (
                np.where(br.values <= SMALL_BETA_MAX, small, np.nan) if vary == "beta" else small
            )
            forms = ((eq27, "eq27"),) + (
                ((drawn, "small_beta"),) if tag in SMALL_BETA_PANELS else ()
            )
            for vals, style in forms:
                asym.append((br.values, vals * (scale if quantity == "X" else 1.0), colour, style))
        transitions = [
            s["value"] for s in brs["backward"].special_points if s["type"] == "pitchfork"
        ]
        fixed = ", ".join(f"{k} = {v:g}" for k, v in brs["backward"].fixed.items())
        ylabel = r"$V$ [$l/t_k$]" if quantity == "V" else r"$X$ [$l$]"
        inset = _small_beta_inset(brs, quantity, transitions) if tag == "c" else None
        xlabel = r"$\omega$" if vary == "omega" else r"$\beta$"
        larger = None
        if tag in FIG5_LARGER_GAMMA:
            g = FIG5_LARGER_GAMMA[tag]
            br_g = continue_branch(
                params.replace(gamma=g),
                vary,
                to,
                "backward",
                step_max=_step_max((getattr(params, vary), to), cfg["steps"], log_x),
                max_points=2000,
            )
            larger = (br_g, optimum(br_g, quantity), g, opts["backward"])
        F.save(
            F.speed_figure(
                [
                    (brs["forward"], F.RED, r"forward, $\gamma\neq0$"),
                    (brs["backward"], F.BLUE, r"backward, $\gamma\neq0$"),
                    (brs["forward_gamma0"], F.GREEN, r"forward, $\gamma=0$"),
                ],
                asym,
                transitions,
                quantity,
                xlabel,
                ylabel,
                f"Fig. 5({tag}): {fixed}",
                [
                    (opts["forward"], F.RED),
                    (opts["backward"], F.BLUE),
                    (opts["forward_gamma0"], F.GREEN),
                ],
                log_x=log_x,
                inset=inset,
                clip=tag == "c",
                larger_gamma=larger,
            ),
            out,
            f"fig5{tag}",
        )
        start = getattr(params, vary)
        res[tag] = {
            "vary": vary,
            "quantity": quantity,
            "fixed": brs["backward"].fixed,
            "window": [start, to],
            "optima": opts,
            "transitions": transitions,
            "curves": {
                k: {
                    "values": b.values.tolist(),
                    "V": b.V.tolist(),
                    "X": b.X.tolist(),
                    "stable": b.stable.tolist(),
                    "spectral_radius": b.spectral_radius.tolist(),
                    "eq27": eq27.tolist(),
                    "eq27_full": full.tolist(),
                    "small_beta": small.tolist(),
                }
                for k, (b, eq27, full, small) in curves.items()
            },
            "forward_max_radius": float(
                max(
                    brs["forward"].spectral_radius.max(),
                    brs["forward_gamma0"].spectral_radius.max(),
                )
            ),
        }
        if larger is not None:
            res[tag]["larger_gamma"] = {"gamma": larger[2], "optimum": larger[1]}
        _choice(
            data,
            f"Fig. 5({tag}) parameters",
            f"{vary} in [{start:g}, {to:g}], {fixed}",
            {
                "a": "the paper prints none; beta = 1, gamma = 0.06 are Fig. 4(c)'s, and the "
                "window starts at omega = 0.4, below the backward orbit's second "
                "pitchfork (omega ~ 0.579), so that both transitions are drawn (on a log "
                "omega axis: the window spans a factor 75)",
                "b": "the paper prints none; 'larger beta and gamma' than (a) (Section 3.1); "
                "omega on a log axis, as (a)",
                "c": "the paper prints none; omega = 2, gamma = 0.1 are Fig. 4(a)'s, beta from "
                "0.05 (the small-beta scaling of Eq. 27) to 6 (past the optimum of X)",
            }[tag],
        )
    _choice(
        data,
        "Fig. 5 whole mean of Eq. 26 (data only)",
        "the whole time mean of Eq. 26, i.e. Eq. 27 plus the four gamma terms "
        "(3/16) gamma (a1^2 + b1^2 + a1 c1 + b1 d1) that Eq. 27 drops as higher order, "
        "on the same a1, b1, c1, d1 (Eq. 21, 24; harmonic.asymptotic_speed(form='full')), "
        "in the data as curves[key]['eq27_full'], not drawn",
        "not in the paper, which draws Eq. 27 alone (dashed); drawn dash-dot it added a "
        "curve per branch and cluttered the figure",
    )
    _choice(
        data,
        "Fig. 5(a), (b): the optimum tuned into the stable region",
        "the backward branch at the larger gamma "
        + ", ".join(f"{g:g} ({t})" for t, g in FIG5_LARGER_GAMMA.items())
        + " drawn thin (light "
        "blue), its optimum a square (open: unstable), an arrow to the panel's optimum",
        "Sec. 3.1: 'the optimum values can be tuned into stable region by setting "
        "gamma -> 0': each larger gamma is past the backward transition at its optimum, "
        "so the figure shows an unstable optimum made stable by lowering gamma",
    )
    _choice(
        data,
        "Fig. 5(c) y range",
        "the numerical branches' range, padded 8 %; Eq. 27 is "
        "clipped where it leaves it, and where is written on the axes",
        "Eq. 27 grows to |X| ~ 2.4 at beta = 6 while the numerical |X| stays below 0.44: "
        "drawn to its range it squashed the numerical curves (the paper itself does not "
        "show it for higher beta)",
    )
    _choice(
        data,
        "Fig. 5 small-beta law (not in the paper)",
        "V = beta^2 V2(gamma, omega) forward and -beta^2 V2(-gamma, omega) backward "
        "(docs/derivation.md, Section 14), dash-dot-dot beside Eq. 27 in Fig. 5(a) and 5(c) "
        f"(there up to beta = {SMALL_BETA_MAX:g}); in the data of every panel, at every "
        "branch point, as curves[key]['small_beta'] (speeds V)",
        "the exact leading order in beta, which Eq. 27 misses by 6-12 % even at small beta; "
        "drawn where beta is the paper's (a) or the axis (c), not in (b), whose beta = 2 "
        "is far outside it",
    )
    _choice(
        data,
        "Fig. 5(c) inset",
        "an inset magnifies beta from 0.05 to 1.5 times the backward orbit's transition "
        "(beta ~ 0.92), y from the numerical branches there",
        "there X ~ beta^2 is small beside the window's range, and the unstable (dotted) "
        "part of the backward branch, below the transition, would lie on the Eq. 27 "
        "curves and the forward branches at X ~ 0; the numerical branches are drawn above "
        "the Eq. 27 curves in both",
    )
    _choice(
        data,
        "Fig. 5 omega axis",
        "omega on a log axis in (a) and (b)",
        "the windows span a factor 75 and 20 (0.4 to 30, 1.5 to 30); on a log axis both "
        "show the low-omega pitchfork and the optimum, and (a) and (b) read alike",
    )
    _choice(
        data,
        "Fig. 5 Eq. 27 data",
        "curves[key]['eq27'] and ['eq27_full'] are speeds V "
        "(X = V T, T = 2 pi / omega, in the X figure); at gamma = 0 in the data, not drawn",
        "the paper draws Eq. 27 for the forward (red) and backward (blue) orbits only; at "
        "gamma = 0 its curve would lie on the red one",
    )
    data["fig5"] = res
