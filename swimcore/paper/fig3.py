"""Fig. 3: the boundary of the backward orbit's stable region, continued as a pitchfork curve,
with Eq. 15 and Eq. 20 solved along it and the linear-response transition R1 (not in the
paper) beside them.
"""

import math

import numpy as np

from generated.asymptotic import transition_linear_response

from ..approximations.harmonic import transition_asymptotic, transition_hb
from ..bifurcations.curves import transition_curve
from ..bifurcations.normal_form import criticality, decided_criticality
from ..dynamics.orbits import find_orbit
from . import figures as F
from .claims.rules import record_choice as _choice
from .windows import FIG3


def _closed_form_roots(solver, params, vary, omegas, values, window):
    """Eq. 20 or Eq. 15 (``solver``: transition_asymptotic or transition_hb) solved by Newton
    for ``vary`` from the numeric value at each boundary point: (roots, statuses,
    messages).  Every Solution's flag is kept; a root that did not converge, or that
    converged outside the window (Eq. 20 has spurious zeros as beta -> infinity, where its
    1/(25 beta) factor vanishes, and mirror roots at beta < 0), is nan and says why."""
    roots, status, messages = [], [], []
    lo, hi = window
    for w, v in zip(omegas, values):
        sol = solver(params.replace(omega=float(w)), vary, float(v))
        if sol.converged and not lo <= sol.value <= hi:
            roots.append(math.nan)
            status.append("outside_window")
            messages.append(
                f"converged to {vary} = {sol.value:.6g}, outside the window [{lo:g}, {hi:g}]"
            )
        else:
            roots.append(sol.value if sol.converged else math.nan)
            status.append(sol.status)
            messages.append(sol.message)
    return roots, status, messages


def _linear_response(params, vary, omegas):
    """The linear-response transition R1 (not in the paper; docs/derivation.md, Section 11),
    a closed form: the critical ``vary`` (beta or gamma) at each omega, the other parameter
    as in ``params``."""
    k = {"beta": 1, "gamma": 2}[vary]
    return np.array(
        [transition_linear_response(params.beta, params.gamma, float(w))[k] for w in omegas]
    )


def fig3(out, cfg, data):
    res = {}
    for tag, start, vary, window, zoom in FIG3:
        (w_lo, w_hi), value_range = window["omega"], window["value"]
        # the boundary continued from omega = 20 through the nose (a turning point in
        # omega, curves.py) until it leaves the window; steps so that quick and full draw
        # the same curve, finer or coarser
        margin = 0.1 * (value_range[1] - value_range[0])  # to run past the window's edge
        curve = transition_curve(
            start,
            vary,
            "omega",
            w_lo,
            vary_range=(value_range[0] - margin, value_range[1] + margin),
            step_max=(w_hi - w_lo) / cfg["curve_points"],
        )
        omega, value = curve.arrays()
        noses = [
            {**sp, "value": sp[vary]}
            for sp in curve.special_points
            if sp["type"] == "turning point" and sp["in"] == "omega"
        ]
        part = [
            "lower" if not noses or i <= noses[0]["index"] - 1 else "upper"
            for i in range(len(omega))
        ]
        asym, asym_status, asym_msg = _closed_form_roots(
            transition_asymptotic, start, vary, omega, value, value_range
        )
        hb, hb_status, hb_msg = _closed_form_roots(
            transition_hb, start, vary, omega, value, value_range
        )
        linear = _linear_response(start, vary, omega)
        w_grid = np.geomspace(w_lo, w_hi, 200)
        stable_side = _stable_side(start, vary, float(value[0]))
        other = "gamma = 0.1" if vary == "beta" else "beta = 1"
        label = r"$\beta$" if vary == "beta" else r"$\gamma$"
        F.save(
            F.stability_boundary(
                omega,
                value,
                np.array(asym),
                np.array(hb),
                np.array(part),
                noses,
                stable_side,
                label,
                [window] + ([zoom] if zoom else []),
                f"Fig. 3({tag}): stability boundary of the backward orbit, {other}",
                linear=(w_grid, _linear_response(start, vary, w_grid)),
            ),
            out,
            f"fig3{tag}",
        )
        res[tag] = {
            "vary": vary,
            "fixed": curve.fixed,
            "boundary": {
                "omega": omega.tolist(),
                "value": value.tolist(),
                "asymptotic": asym,
                "hb": hb,
                "linear": linear.tolist(),
                "asymptotic_messages": asym_msg,
                "hb_messages": hb_msg,
                "part": part,
                "criticality_coefficient": [pt["criticality_coefficient"] for pt in curve.points],
                "criticality_error": [pt["criticality_coefficient_error"] for pt in curve.points],
                **_criticality(curve, vary),
            },
            "turning_points": [
                {"omega": sp["omega"], "value": sp[vary], "in": sp["in"]}
                for sp in curve.special_points
                if sp["type"] == "turning point"
            ],
            "special_points": [
                {k: v for k, v in sp.items() if k != "z0"} for sp in curve.special_points
            ],
            # per boundary point: converged, no_root_in_domain, not_converged or
            # outside_window (a root that converged outside the plot window)
            "boundary_status": {"asymptotic": asym_status, "hb": hb_status},
            "stop_reason": curve.stop_reason,
            "stable_side": stable_side,
            "plot_window": {"omega": list(window["omega"]), "value": list(window["value"])},
        }
        _choice(
            data,
            f"Fig. 3({tag}) window",
            f"omega in [{w_lo:g}, {w_hi:g}] (log axis), {vary} in "
            f"[{value_range[0]:g}, {value_range[1]:g}]"
            + (f"; zoom {vary} in [{zoom['value'][0]:g}, {zoom['value'][1]:g}]" if zoom else ""),
            "the whole boundary of the stable region in the atlas's range: "
            + (
                "the lower boundary, the nose at omega ~ 0.7275 and the upper boundary "
                "until it leaves beta = 6 (the atlas's largest beta; it rises on to beta "
                "30 at omega ~ 1.69); the zoom shows the lower boundary, where Eq. 20 and "
                "Eq. 15 apply"
                if tag == "a"
                else "gamma >= 0 (the paper's c >= 0), omega from 0.4 (as Fig. 4(c), 5(a)); the "
                "curve has a maximum in gamma at omega ~ 2.56 and no nose in the window"
            ),
        )
    _choice(
        data,
        "Fig. 3 closed forms on the boundary",
        "Eq. 20 and Eq. 15 solved by Newton for the varied parameter from the numeric "
        "value at every boundary point; nan where Newton fails, finds no root in the "
        "closed form's domain, or converges outside the window (status per point)",
        "one value per boundary point, nose and upper boundary included; Eq. 20 has "
        "spurious zeros as beta -> infinity (its 1/(25 beta) factor) and mirror roots at "
        "beta < 0, which are not transitions",
    )
    _choice(
        data,
        "Fig. 3 linear response (not in the paper)",
        "R1, gamma (omega^2 + 144) = 18 beta^2 (docs/derivation.md, Section 11), dash-dot "
        "over the window (200 log-spaced omega), and its critical value at every boundary "
        "point's omega for the claim 'linear_response_transition'",
        "the leading order of Eq. 20, drawn beside Eq. 15 and 20 to show what their "
        "nonlinear terms add; a closed form, so no Newton and no status per point",
    )
    _choice(
        data,
        "Fig. 3 step",
        f"curve step at most (20 - 0.4) / {cfg['curve_points']} in arclength",
        "curve_points of the run's settings: quick and full draw the same curve, coarser or finer",
    )
    data["fig3"] = res


def _criticality(curve, vary):
    """Each boundary point's criticality and its method: the normal form where it
    decides, else the flow beside the transition (normal_form.decided_criticality)."""
    got = [
        decided_criticality(
            curve.problem.at(pt[vary], pt["omega"]),
            vary,
            pt[vary],
            criticality(pt["criticality_coefficient"], pt["criticality_coefficient_error"]),
        )
        for pt in curve.points
    ]
    return {
        "criticality": [g["criticality"] for g in got],
        "criticality_method": [g["criticality_method"] for g in got],
    }


def _stable_side(params, vary, value, rel=0.05):
    """Which side of the boundary point (params with ``vary`` = value) the backward orbit
    is stable on: "above" or "below" in ``vary`` (find_orbit at value (1 -+ rel))."""
    side = {}
    for name, v in (("above", value * (1 + rel)), ("below", value * (1 - rel))):
        o = find_orbit(params.replace(**{vary: v}), "backward")
        side[name] = bool(o.converged and o.stable)
    if side["above"] == side["below"]:
        raise RuntimeError(
            f"the backward orbit is {'stable' if side['above'] else 'unstable'} "
            f"on both sides of {vary} = {value:g} at {params}"
        )
    return "above" if side["above"] else "below"
