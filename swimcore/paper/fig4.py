"""Fig. 4: the bifurcation diagrams of the backward orbit in beta, gamma and omega, the
asymmetric branches and their pitchforks, with harmonic balance beside them.
"""

import math

import numpy as np

from ..approximations.harmonic import (
    HarmonicBalanceProblem,
    criticality_hb,
    hb1_asymmetric,
    hb1_symmetric,
    transition_asymptotic,
    transition_hb,
)
from ..bifurcations.asymmetric import switch_branches
from ..bifurcations.branches import continue_branch
from ..bifurcations.normal_form import null_vector
from ..common import validate
from ..model.params import Params
from ..numerics.continuation import continuation
from . import figures as F
from .claims.rules import record_choice as _choice
from .fig5 import _step_max
from .windows import FIG4


class _StopWhereClosed:
    """A continuation problem (delegated to) that also ends where its curve closes: back
    within ``near`` of its start after having gone ``far`` from it (in Fig. 4(c) the
    first-harmonic asymmetric solutions join the two pitchforks in one loop, +a0 one way
    and -a0 back)."""

    def __init__(self, problem, u0, lam0, near, far):
        self.problem, self.start, self.near, self.far = problem, np.append(u0, lam0), near, far
        self.left = False

    def __getattr__(self, name):
        return getattr(self.problem, name)

    def stop(self, u, lam, info):
        d = float(np.linalg.norm(np.append(u, lam) - self.start))
        self.left = self.left or d > self.far
        return "the curve closed (back at its start)" if self.left and d < self.near else None


def _hb_asymmetric_curve(params, vary, rng, asym_branch, steps):
    """The first-harmonic asymmetric solutions (Eq. 12 with Q = 0, theta_mean = pi + a0,
    Section 3.2) along ``vary``, continued from a point of the shooting branch (its a0 as
    the guess) both ways until they leave the window ``rng`` or close; through the
    first-harmonic pitchfork the curve passes onto the mirror solution (-a0), so one
    curve holds both.  Returns (values, a0, stop): ``stop`` says why each direction ended
    (at the window, where the curve closed, at the step floor or at validate.MAX_POINTS,
    never silently)."""
    u = None
    for i in range(len(asym_branch) // 4, len(asym_branch)):
        lam0 = float(asym_branch.values[i])
        p0 = params.replace(**{vary: lam0})
        (a1_sym, _), ok_sym = hb1_symmetric(p0)
        if not ok_sym:
            continue
        guess = [asym_branch.theta_mean[i] - math.pi, a1_sym, -2 * p0.gamma / p0.beta]
        u, ok = hb1_asymmetric(p0, guess)
        if ok:
            break
    else:
        return (
            np.zeros(0),
            np.zeros(0),
            ("no first-harmonic asymmetric solution near the shooting branch to start from"),
        )
    h = (rng[1] - rng[0]) / steps
    lam, a0, stops = [], [], []
    for k, end in enumerate(rng):
        prob = _StopWhereClosed(
            HarmonicBalanceProblem(params, vary, "asymmetric"), u, lam0, near=h, far=4 * h
        )
        res = continuation(
            prob,
            u,
            lam0,
            end,
            step=min(0.01, h),
            step_max=h,
            max_points=validate.MAX_POINTS,
            bounds=rng,
        )
        pts = res.points[::-1] if k == 0 else res.points[1:]
        lam += [pt.lam for pt in pts]
        a0 += [pt.u[0] for pt in pts]
        stops.append(
            f"towards {vary} = {end:g}: {res.stop_reason} at {vary} = {res.points[-1].lam:.6g}"
        )
        if res.stop_reason.startswith("the curve closed"):
            break  # the whole loop, from one side
    return np.array(lam), np.array(a0), "; ".join(stops)


def _rejoins(branch):
    """The value where an asymmetric branch rejoins the symmetric orbit, or None."""
    return next((sp["value"] for sp in branch.special_points if sp.get("rejoins")), None)


def _same_branch(a, b):
    """Whether two asymmetric branches are one, met from its two ends: each born where the
    other rejoins the symmetric orbit, on the same side of theta_mean = pi."""
    ea, eb = _rejoins(a), _rejoins(b)
    if ea is None or eb is None:
        return False
    close = lambda x, y: abs(x - y) <= 1e-6 * max(1.0, abs(x))  # noqa: E731
    side = lambda br: np.sign(np.median(br.theta_mean) - math.pi)  # noqa: E731
    return close(a.values[0], eb) and close(b.values[0], ea) and side(a) == side(b)


def _hb_criticality(params, vary, pf, sym):
    """The first harmonic's criticality in closed form at the pitchfork ``pf``
    (harmonic.criticality_hb: its cubic coefficient c = g T / (2 D)) beside the normal
    form's coefficient in the same coordinate (along theta: c / q_theta^2)."""
    hb = criticality_hb(params, vary, pf["value"])
    c = pf.get("criticality_coefficient")
    at = Params(**{**sym.fixed, vary: pf["value"]})
    q = null_vector(at, pf)
    return {**hb, "normal_form_c_theta": None if c is None else c / q[0] ** 2}


def _pitchforks(sym, window, params, vary):
    """Every pitchfork of the symmetric backward branch ``sym`` in the window (Fig. 4): its
    criticality (from switch_branches: the side of the asymmetric orbits against the
    stable side; and the normal-form coefficient, normal_form.py), Eq. 15 and Eq. 20
    solved from it, and the asymmetric branches born there.  A pair born at one pitchfork
    that rejoins at another is the pair born there too: it is kept once, the second copy
    marked ``duplicate_of``.  Returns (list of pitchforks, list of (label, Branch, entry))."""
    pfs = [s for s in sym.special_points if s["type"] == "pitchfork"]
    listed, branches = [], []
    for pf in pfs:
        plus, minus, crit = switch_branches(sym, pf, to=window, step=0.01)
        sol_hb, sol_as = (
            transition_hb(params, vary, pf["value"]),
            transition_asymptotic(params, vary, pf["value"]),
        )
        labels = []
        for br in (plus, minus):
            label = f"{br.label} from {vary} = {pf['value']:.6g}"
            end = _rejoins(br)
            dup = next((lab for lab, other, _ in branches if _same_branch(br, other)), None)
            labels.append(label)
            branches.append(
                (
                    label,
                    br,
                    {
                        "label": label,
                        "born": pf["value"],
                        "rejoins": end,
                        "stop": br.stop_reason,
                        "duplicate_of": dup,
                        "values": br.values.tolist(),
                        "theta_mean": br.theta_mean.tolist(),
                        "spectral_radius": br.spectral_radius.tolist(),
                        "stable": br.stable.tolist(),
                    },
                )
            )
        listed.append(
            {
                "value": pf["value"],
                "criticality": crit,
                "coefficient": pf.get("criticality_coefficient"),
                "coefficient_error": pf.get("criticality_coefficient_error"),
                "normal_form_criticality": pf.get("normal_form_criticality"),
                "stable_side": pf.get("stable_side"),
                "hb": sol_hb.value if sol_hb.converged else math.nan,
                "hb_criticality": _hb_criticality(params, vary, pf, sym),
                "hb_message": sol_hb.message,
                "asymptotic": sol_as.value if sol_as.converged else math.nan,
                "asymptotic_message": sol_as.message,
                "branches": labels,
            }
        )
    return listed, branches


def fig4(out, cfg, data):
    res = {}
    for tag, params, vary, rng, label in FIG4:
        step_max = _step_max(rng, cfg["steps"], log=vary == "omega")
        sym = continue_branch(params, vary, rng[1], "backward", step_max=step_max)
        fwd = continue_branch(params, vary, rng[1], "forward", step_max=step_max)
        pf_list, branches = _pitchforks(sym, rng, params, vary)
        drawn = [br for _, br, e in branches if e["duplicate_of"] is None]
        hb_lam, hb_a0, hb_stop = _hb_asymmetric_curve(params, vary, rng, drawn[0], cfg["steps"])
        hb_sym = (np.array(rng), np.array([math.pi, math.pi]))
        hb_asym = [(hb_lam, math.pi + hb_a0), (hb_lam, math.pi - hb_a0)]
        fixed = ", ".join(f"{k} = {v:g}" for k, v in sym.fixed.items())
        # omega over [0.4, 20] on a log axis: both pitchforks, 0.579 and 12.4, visible
        F.save(
            F.bifurcation_diagram(
                sym,
                drawn,
                fwd,
                hb_sym,
                hb_asym,
                label,
                f"Fig. 4({tag}) / 4({'def'['abc'.index(tag)]}): {fixed}",
                log_x=vary == "omega",
            ),
            out,
            f"fig4{tag}",
        )
        res[tag] = {
            "vary": vary,
            "fixed": sym.fixed,
            "window": list(rng),
            "pitchfork_list": pf_list,
            "asymmetric": [e for _, _, e in branches],
            "hb_asymmetric": {"values": hb_lam.tolist(), "a0": hb_a0.tolist()},
            "hb_stop": hb_stop,
            "forward_max_radius": float(fwd.spectral_radius.max()),
            "other_special_points": [
                s["type"] for s in sym.special_points if s["type"] != "pitchfork"
            ],
        }
        _choice(
            data,
            f"Fig. 4({tag}) window",
            f"{vary} in [{rng[0]:g}, {rng[1]:g}], {fixed}",
            "the fixed values are the caption's; the paper prints no range: this one "
            "holds every pitchfork of the backward orbit found in it ("
            + ", ".join(f"{p['value']:.6g}" for p in pf_list)
            + ")"
            + (
                " down to omega = 0.4, below the second pitchfork at omega ~ 0.579"
                if tag == "c"
                else ""
            ),
        )
    _choice(
        data,
        "Fig. 4(c) axis",
        "omega on a log axis",
        "the window spans a factor 50 (0.4 to 20); on a linear axis the pitchfork at "
        "omega ~ 0.579 and the first-harmonic one at 0.43 merge into the axis",
    )
    data["fig4"] = res
