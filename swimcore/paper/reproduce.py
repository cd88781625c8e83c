"""python -m swimcore reproduce: the paper's figures and numbers from nothing.

Writes fig2a ... fig5c (PNG and PDF), report.md (the numbers behind the figures and a
checklist of the paper's claims, each with the number that decides it), verdicts.json,
data.json and manifest.json into the output folder.  ``quick`` uses coarser grids and
steps (what CI runs); the verdicts must not depend on it.

The output is atomic: everything is written into a temporary folder beside the target,
which replaces the target only when complete, with manifest.json (mode, settings,
parameters, tolerances, version, the sha256 of every file, ``"complete": true``) written
last.  An interrupted run leaves the previous output untouched (docs/design.md).
"""
import json
import math
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from generated.asymptotic import (small_amplitude_speed_backward, small_amplitude_speed_forward,
                                  transition_linear_response)

from . import figures as F
from ..maps import manifolds
from ..common import validate
from ..maps.basins import basins
from .claims import VERDICTS, claims
from .claims import record_choice as _choice
from .claims import report as _report
from .evidence import evidence
from ..bifurcations.branches import continue_branch, switch_branches
from ..bifurcations.curves import transition_curve
from ..bifurcations.continuation import continuation
from ..approximations.harmonic import (HarmonicBalanceProblem, asymptotic_speed, hb1_asymmetric,
                                       hb1_symmetric, transition_asymptotic, transition_hb)
from ..dynamics.orbits import find_orbit
from ..model.params import Params
from ..dynamics.simulate import simulate
from ..bifurcations.speed import optimum

SETTINGS = {"full": {"basin_grid": 256, "curve_points": 96, "steps": 80, "atlas_grid": (100, 100)},
            "quick": {"basin_grid": 48, "curve_points": 20, "steps": 25, "atlas_grid": (30, 30)}}

#: Fig. 4's three settings: (label, fixed params at the start, varied, window, axis label).
#: (c) starts at omega = 0.4, below the second pitchfork of the backward orbit (omega ~ 0.579,
#: where the stable interval of Fig. 4(c) begins), so that the window holds both pitchforks
FIG4 = (("a", Params(0.5, 0.1, 2.0), "beta", (0.5, 2.0), r"$\beta$"),
        ("b", Params(1.0, 0.02, 10.0), "gamma", (0.02, 0.12), r"$\gamma$"),
        ("c", Params(1.0, 0.06, 0.4), "omega", (0.4, 20.0), r"$\omega$"))
#: Fig. 5 (the paper does not print its parameters; these show what its text describes):
#: (start, varied, end of the window, quantity).  (a) starts at omega = 0.4, below the
#: second pitchfork of the backward orbit (omega ~ 0.579), as Fig. 4(c) at the same beta, gamma
#: the Fig. 5 panels that draw the small-beta law R2 beside Eq. 27 (not (b): beta = 2), and
#: the largest beta it is drawn to in (c) (beyond, it grows as beta^2 and only stretches the axis)
SMALL_BETA_PANELS = ("a", "c")
SMALL_BETA_MAX = 2.0
FIG5 = (("a", Params(1.0, 0.06, 0.4), "omega", 30.0, "V"),
        ("b", Params(2.0, 0.3, 1.5), "omega", 30.0, "V"),      # larger beta and gamma
        ("c", Params(0.05, 0.1, 2.0), "beta", 6.0, "X"))


def _orbit_track(params, z0, n=400):
    return simulate(params, z0, 1, samples_per_period=n)


def fig2(out, cfg, data):
    pa, pb = Params(1.1, 1.0, 2.5), Params(10.0, 1.0, 10.0)
    fa, ba = find_orbit(pa, "forward"), find_orbit(pa, "backward")
    fb, bb = find_orbit(pb, "forward"), find_orbit(pb, "backward")
    F.save(F.orbit_plane([(_orbit_track(pa, fa.z0), 0.0, F.RED, "-", "forward (stable)"),
                          (_orbit_track(pa, ba.z0), math.pi, F.BLUE, "--",
                           "backward (unstable)")],
                         r"Fig. 2(a): $\omega=2.5$, $\gamma=1$, $\beta=1.1$"), out, "fig2a")
    # the asymmetric orbits of Fig. 2(b): from the pitchfork of the backward branch in beta
    sym = continue_branch(pb.replace(beta=1.0), "beta", 10.0, "backward")
    pf = [s for s in sym.special_points if s["type"] == "pitchfork"][0]
    asym = switch_branches(sym, pf, to=(1.0, 10.0))[:2]
    tracks = [(_orbit_track(pb, fb.z0), 0.0, F.RED, "-", "forward (stable)"),
              (_orbit_track(pb, bb.z0), math.pi, F.BLUE, "-", "backward (stable)")]
    asym_orbits = []
    for i, br in enumerate(asym):
        o = find_orbit(pb, "backward", guess=br.z0[-1], method="periodic")
        asym_orbits.append(o)
        tracks.append((_orbit_track(pb, o.z0), math.pi, F.PURPLE, "--",
                       "asymmetric (unstable)" if i == 0 else None))
    F.save(F.orbit_plane(tracks, r"Fig. 2(b): $\omega=10$, $\gamma=1$, $\beta=10$"), out, "fig2b")
    data["fig2"] = {"a": {"forward": fa.to_dict(), "backward": ba.to_dict()},
                    "b": {"forward": fb.to_dict(), "backward": bb.to_dict(),
                          "asymmetric": [o.to_dict() for o in asym_orbits],
                          "pitchfork_beta": pf["value"]}}
    t0 = time.perf_counter()
    b = basins(pb, cfg["basin_grid"], progress=False)
    elapsed = time.perf_counter() - t0
    window = {"theta": [float(b.theta[0]), float(b.theta[-1])],
              "phi": [float(b.phi[0]), float(b.phi[-1])]}
    # every fixed point of F in the window (the two stable orbits, the saddles: the
    # asymmetric orbits of Fig. 2(b) and any other), and the saddles' stable manifolds,
    # grown to one grid cell's spacing
    fps = manifolds.fixed_points(pb, window["theta"], window["phi"],
                                 seeds=[o.z0 for o in asym_orbits])
    saddles = [o for o in fps if manifolds.is_saddle(o)]
    cell = (window["theta"][1] - window["theta"][0]) / (cfg["basin_grid"] - 1)
    sides = [side for o in saddles
             for side in manifolds.stable_manifold(pb, o, cell, window["phi"])]
    points = np.vstack([pts for pts, _ in sides] + [np.zeros((0, 2))])
    on_boundary = manifolds.manifold_on_boundary_fraction(b, points)
    near = manifolds.boundary_near_manifold_fraction(b, points)
    grid = cfg["basin_grid"]
    F.save(F.basin_map(b, [(n, z, _orbit_track(pb, z)) for n, z in zip(b.attractor_names,
                                                                         b.attractors)],
                       rf"Fig. 2(c): basins at $\beta=10$, $\gamma=1$, $\omega=10$; "
                       rf"$\theta(0), \phi(0) \in [-\pi, \pi]$, {grid} $\times$ {grid} grid",
                       [(o.z0, _orbit_track(pb, o.z0)) for o in saddles],
                       [pts for pts, _ in sides]), out, "fig2c")
    unknown = [o for o in fps if not o.stable and not manifolds.is_saddle(o)]
    data["fig2"]["saddles"] = [o.to_dict() for o in saddles]
    data["fig2"]["fixed_points"] = [o.to_dict() for o in fps]
    data["basins"] = {**b.to_dict(), "seconds": elapsed, "window": window,
                      "manifold_on_boundary_fraction": on_boundary,
                      "boundary_near_manifold_fraction": near,
                      "manifold_points": len(points),
                      "manifold_stops": [stop for _, stop in sides],
                      "other_unstable_orbits": len(unknown)}
    _choice(data, "Fig. 2(c) window and grid",
            f"theta(0), phi(0) in [-pi, pi], {grid} x {grid} grid",
            "theta is 2 pi-periodic, so [-pi, pi] holds every orientation once; phi in "
            "[-pi, pi], the joint's whole range to folding back on itself")
    _choice(data, "Fig. 2(c) capture",
            "a trajectory is labelled by the stable orbit it reaches: within 1e-3 of it, or "
            "inside its linear capture region (the Lyapunov ellipse of its monodromy, checked "
            "on rings of points at rtol 1e-10), at most 200 periods (basins.py)",
            "the labels equal those of a tight-tolerance run (basins.py) in fewer periods")
    _choice(data, "Fig. 2(c) orbits drawn",
            f"the fixed points of F found by Newton (full-period shooting) from a 16 x 12 grid "
            f"of starts in the window and from the asymmetric orbits of Fig. 2(b): "
            f"{len(fps)} ({len(fps) - len(saddles) - len(unknown)} stable, {len(saddles)} "
            f"saddles, {len(unknown)} other)", "period-1 orbits only (period-k orbits are not "
            "searched); every saddle's stable manifold is drawn")
    _choice(data, "Fig. 2(c) stable manifolds",
            "each side grown from z* + s v_s by one backward period (F^-1, scipy solve_ivp "
            "DOP853, rtol 1e-10) until it leaves the window in phi, points at most one grid "
            f"cell ({cell:.4f} rad) apart", "F^-1 stretches W^s by 1/|lambda_s| = "
            + ", ".join(f"{1 / min(abs(np.asarray(o.multipliers))):.0f}" for o in saddles)
            + " per period, so one period reaches across the window; swimcore's integrator "
            "runs forward only")
    _choice(data, "manifold_on_boundary_fraction",
            "the share of the manifold points in the window whose nearest grid node and its 8 "
            "neighbours carry the labels of both attractors; boundary_near_manifold_fraction: "
            "the share of boundary nodes (a 4-neighbour with the other label) within 1.5 "
            "cells of a manifold point", "the stable manifolds of the saddles are the basin "
            "boundaries when both are near 1, to the grid's resolution")


#: Fig. 3: (tag, start on the lower boundary at omega = 20, varied, window, zoom windows).
#: The windows hold the whole boundary of the backward orbit's stable region there: in
#: (a) the lower boundary, the nose (a turning point in omega at omega ~ 0.7275) and the
#: upper boundary up to beta = 6 (the atlas's range; it rises on, beta 30 at omega 1.69);
#: in (b) the curve, with its maximum in gamma at omega ~ 2.56, down to omega = 0.4 (no
#: nose there).  omega from 0.4, as Fig. 4(c) and 5(a); gamma >= 0 (the paper's c >= 0).
FIG3 = (("a", Params(1.0, 0.1, 20.0), "beta",
         {"omega": (0.4, 20.0), "value": (0.5, 6.0)}, {"omega": (0.4, 20.0), "value": (0.85, 1.9)}),
        ("b", Params(1.0, 0.07, 20.0), "gamma",
         {"omega": (0.4, 20.0), "value": (0.0, 0.13)}, None))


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
            messages.append(f"converged to {vary} = {sol.value:.6g}, outside the window "
                            f"[{lo:g}, {hi:g}]")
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
    return np.array([transition_linear_response(params.beta, params.gamma, float(w))[k]
                     for w in omegas])


def fig3(out, cfg, data):
    res = {}
    for tag, start, vary, window, zoom in FIG3:
        (w_lo, w_hi), value_range = window["omega"], window["value"]
        # the boundary continued from omega = 20 through the nose (a turning point in
        # omega, curves.py) until it leaves the window; steps so that quick and full draw
        # the same curve, finer or coarser
        margin = 0.1 * (value_range[1] - value_range[0])      # to run past the window's edge
        curve = transition_curve(start, vary, "omega", w_lo,
                                 vary_range=(value_range[0] - margin, value_range[1] + margin),
                                 step_max=(w_hi - w_lo) / cfg["curve_points"])
        omega, value = curve.arrays()
        noses = [{**sp, "value": sp[vary]} for sp in curve.special_points
                 if sp["type"] == "turning point" and sp["in"] == "omega"]
        part = ["lower" if not noses or i <= noses[0]["index"] - 1 else "upper"
                for i in range(len(omega))]
        asym, asym_status, asym_msg = _closed_form_roots(transition_asymptotic, start, vary,
                                                         omega, value, value_range)
        hb, hb_status, hb_msg = _closed_form_roots(transition_hb, start, vary, omega, value,
                                                   value_range)
        linear = _linear_response(start, vary, omega)
        w_grid = np.geomspace(w_lo, w_hi, 200)
        stable_side = _stable_side(start, vary, float(value[0]))
        other = "gamma = 0.1" if vary == "beta" else "beta = 1"
        label = r"$\beta$" if vary == "beta" else r"$\gamma$"
        F.save(F.stability_boundary(omega, value, np.array(asym), np.array(hb),
                                    np.array(part), noses, stable_side, label,
                                    [window] + ([zoom] if zoom else []),
                                    f"Fig. 3({tag}): stability boundary of the backward "
                                    f"orbit, {other}",
                                    linear=(w_grid, _linear_response(start, vary, w_grid))),
               out, f"fig3{tag}")
        res[tag] = {"vary": vary, "fixed": curve.fixed,
                    "boundary": {"omega": omega.tolist(), "value": value.tolist(),
                                 "asymptotic": asym, "hb": hb, "linear": linear.tolist(),
                                 "asymptotic_messages": asym_msg, "hb_messages": hb_msg,
                                 "part": part,
                                 "criticality_coefficient": [pt["criticality_coefficient"]
                                                             for pt in curve.points],
                                 "criticality_error": [pt["criticality_coefficient_error"]
                                                       for pt in curve.points]},
                    "turning_points": [{"omega": sp["omega"], "value": sp[vary], "in": sp["in"]}
                                       for sp in curve.special_points
                                       if sp["type"] == "turning point"],
                    "special_points": [{k: v for k, v in sp.items() if k != "z0"}
                                       for sp in curve.special_points],
                    # per boundary point: converged, no_root_in_domain, not_converged or
                    # outside_window (a root that converged outside the plot window)
                    "boundary_status": {"asymptotic": asym_status, "hb": hb_status},
                    "stop_reason": curve.stop_reason, "stable_side": stable_side,
                    "plot_window": {"omega": list(window["omega"]),
                                    "value": list(window["value"])}}
        _choice(data, f"Fig. 3({tag}) window",
                f"omega in [{w_lo:g}, {w_hi:g}] (log axis), {vary} in "
                f"[{value_range[0]:g}, {value_range[1]:g}]"
                + (f"; zoom {vary} in [{zoom['value'][0]:g}, {zoom['value'][1]:g}]" if zoom else ""),
                "the whole boundary of the stable region in the atlas's range: "
                + ("the lower boundary, the nose at omega ~ 0.7275 and the upper boundary "
                   "until it leaves beta = 6 (the atlas's largest beta; it rises on to beta "
                   "30 at omega ~ 1.69); the zoom shows the lower boundary, where Eq. 20 and "
                   "Eq. 15 apply" if tag == "a" else
                   "gamma >= 0 (the paper's c >= 0), omega from 0.4 (as Fig. 4(c), 5(a)); the "
                   "curve has a maximum in gamma at omega ~ 2.56 and no nose in the window"))
    _choice(data, "Fig. 3 closed forms on the boundary",
            "Eq. 20 and Eq. 15 solved by Newton for the varied parameter from the numeric "
            "value at every boundary point; nan where Newton fails, finds no root in the "
            "closed form's domain, or converges outside the window (status per point)",
            "one value per boundary point, nose and upper boundary included; Eq. 20 has "
            "spurious zeros as beta -> infinity (its 1/(25 beta) factor) and mirror roots at "
            "beta < 0, which are not transitions")
    _choice(data, "Fig. 3 linear response (not in the paper)",
            "R1, gamma (omega^2 + 144) = 18 beta^2 (docs/derivation.md, Section 11), dash-dot "
            "over the window (200 log-spaced omega), and its critical value at every boundary "
            "point's omega for the claim 'linear_response_transition'",
            "the leading order of Eq. 20, drawn beside Eq. 15 and 20 to show what their "
            "nonlinear terms add; a closed form, so no Newton and no status per point")
    _choice(data, "Fig. 3 step", f"curve step at most (20 - 0.4) / {cfg['curve_points']} "
            "in arclength", "curve_points of the run's settings: quick and full draw the "
            "same curve, coarser or finer")
    data["fig3"] = res


def _stable_side(params, vary, value, rel=0.05):
    """Which side of the boundary point (params with ``vary`` = value) the backward orbit
    is stable on: "above" or "below" in ``vary`` (find_orbit at value (1 -+ rel))."""
    side = {}
    for name, v in (("above", value * (1 + rel)), ("below", value * (1 - rel))):
        o = find_orbit(params.replace(**{vary: v}), "backward")
        side[name] = bool(o.converged and o.stable)
    if side["above"] == side["below"]:
        raise RuntimeError(f"the backward orbit is {'stable' if side['above'] else 'unstable'} "
                           f"on both sides of {vary} = {value:g} at {params}")
    return "above" if side["above"] else "below"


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
        return np.zeros(0), np.zeros(0), ("no first-harmonic asymmetric solution near the "
                                          "shooting branch to start from")
    h = (rng[1] - rng[0]) / steps
    lam, a0, stops = [], [], []
    for k, end in enumerate(rng):
        prob = _StopWhereClosed(HarmonicBalanceProblem(params, vary, "asymmetric"), u, lam0,
                                near=h, far=4 * h)
        res = continuation(prob, u, lam0, end, step=min(0.01, h), step_max=h,
                           max_points=validate.MAX_POINTS, bounds=rng)
        pts = res.points[::-1] if k == 0 else res.points[1:]
        lam += [pt.lam for pt in pts]
        a0 += [pt.u[0] for pt in pts]
        stops.append(f"towards {vary} = {end:g}: {res.stop_reason} at {vary} = "
                     f"{res.points[-1].lam:.6g}")
        if res.stop_reason.startswith("the curve closed"):
            break                                   # the whole loop, from one side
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
        sol_hb, sol_as = (transition_hb(params, vary, pf["value"]),
                          transition_asymptotic(params, vary, pf["value"]))
        labels = []
        for br in (plus, minus):
            label = f"{br.label} from {vary} = {pf['value']:.6g}"
            end = _rejoins(br)
            dup = next((lab for lab, other, _ in branches if _same_branch(br, other)), None)
            labels.append(label)
            branches.append((label, br, {
                "label": label, "born": pf["value"], "rejoins": end, "stop": br.stop_reason,
                "duplicate_of": dup, "values": br.values.tolist(),
                "theta_mean": br.theta_mean.tolist(),
                "spectral_radius": br.spectral_radius.tolist(), "stable": br.stable.tolist()}))
        listed.append({"value": pf["value"], "criticality": crit,
                       "coefficient": pf.get("criticality_coefficient"),
                       "coefficient_error": pf.get("criticality_coefficient_error"),
                       "normal_form_criticality": pf.get("normal_form_criticality"),
                       "stable_side": pf.get("stable_side"),
                       "hb": sol_hb.value if sol_hb.converged else math.nan,
                       "hb_message": sol_hb.message,
                       "asymptotic": sol_as.value if sol_as.converged else math.nan,
                       "asymptotic_message": sol_as.message, "branches": labels})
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
        F.save(F.bifurcation_diagram(sym, drawn, fwd, hb_sym, hb_asym, label,
                                     f"Fig. 4({tag}) / 4({'def'['abc'.index(tag)]}): {fixed}",
                                     log_x=vary == "omega"),
               out, f"fig4{tag}")
        res[tag] = {"vary": vary, "fixed": sym.fixed, "window": list(rng),
                    "pitchfork_list": pf_list,
                    "asymmetric": [e for _, _, e in branches],
                    "hb_asymmetric": {"values": hb_lam.tolist(), "a0": hb_a0.tolist()},
                    "hb_stop": hb_stop,
                    "forward_max_radius": float(fwd.spectral_radius.max()),
                    "other_special_points": [s["type"] for s in sym.special_points
                                             if s["type"] != "pitchfork"]}
        _choice(data, f"Fig. 4({tag}) window",
                f"{vary} in [{rng[0]:g}, {rng[1]:g}], {fixed}",
                "the fixed values are the caption's; the paper prints no range: this one "
                "holds every pitchfork of the backward orbit found in it (" + ", ".join(f"{p['value']:.6g}" for p in pf_list) + ")"
                + (" down to omega = 0.4, below the second pitchfork at omega ~ 0.579"
                   if tag == "c" else ""))
    _choice(data, "Fig. 4(c) axis", "omega on a log axis",
            "the window spans a factor 50 (0.4 to 20); on a linear axis the pitchfork at "
            "omega ~ 0.579 and the first-harmonic one at 0.43 merge into the axis")
    data["fig4"] = res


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
    for key, p, branch in (("forward", params, "forward"), ("backward", params, "backward"),
                           ("forward_gamma0", params.replace(gamma=0.0), "forward")):
        br = continue_branch(p, vary, to, branch, step_max=step_max, max_points=2000)
        eq27 = [np.array([asymptotic_speed(p.replace(**{vary: x}), branch, form)
                          for x in br.values]) for form in ("eq27", "full")]
        law = small_amplitude_speed_backward if branch == "backward" else \
            small_amplitude_speed_forward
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
    ys = np.concatenate([np.asarray(getattr(br, quantity))[np.asarray(br.values) <= x1]
                         for br in branches.values()])
    lo, hi = float(np.min(ys)), float(np.max(ys))
    pad = 0.15 * (hi - lo)
    return (x0, x1), (lo - pad, hi + pad), (0.07, 0.56, 0.36, 0.4)


def fig5(out, cfg, data):
    res = {}
    for tag, params, vary, to, quantity in FIG5:
        log_x = vary == "omega"             # (a) and (b): omega on a log axis
        curves = _speed_branches(params, vary, to, cfg["steps"], log=log_x)
        brs = {k: c[0] for k, c in curves.items()}
        opts = {k: optimum(b, quantity) for k, b in brs.items()}
        asym = []
        # Eq. 27 as printed (dashed); beside it (not in the paper) the whole mean of Eq. 26,
        # with the gamma terms that Eq. 27 drops as higher order (dash-dot; docs/derivation.md)
        for key, colour in (("forward", F.RED), ("backward", F.BLUE)):
            br, eq27, full, small = curves[key]
            scale = 2 * math.pi / br.values if vary == "omega" else 2 * math.pi / params.omega
            drawn = np.where(br.values <= SMALL_BETA_MAX, small, np.nan) if vary == "beta" \
                else small
            forms = ((eq27, "eq27"), (full, "eq27_full")) + (
                ((drawn, "small_beta"),) if tag in SMALL_BETA_PANELS else ())
            for vals, style in forms:
                asym.append((br.values, vals * (scale if quantity == "X" else 1.0), colour,
                             style))
        transitions = [s["value"] for s in brs["backward"].special_points
                       if s["type"] == "pitchfork"]
        fixed = ", ".join(f"{k} = {v:g}" for k, v in brs["backward"].fixed.items())
        ylabel = r"$V$ [$l/t_k$]" if quantity == "V" else r"$X$ [$l$]"
        inset = _small_beta_inset(brs, quantity, transitions) if tag == "c" else None
        xlabel = r"$\omega$" if vary == "omega" else r"$\beta$"
        F.save(F.speed_figure([(brs["forward"], F.RED, r"forward, $\gamma\neq0$"),
                               (brs["backward"], F.BLUE, r"backward, $\gamma\neq0$"),
                               (brs["forward_gamma0"], F.GREEN, r"forward, $\gamma=0$")],
                              asym, transitions, quantity, xlabel, ylabel,
                              f"Fig. 5({tag}): {fixed}",
                              [(opts["forward"], F.RED), (opts["backward"], F.BLUE),
                               (opts["forward_gamma0"], F.GREEN)],
                              log_x=log_x, inset=inset), out, f"fig5{tag}")
        start = getattr(params, vary)
        res[tag] = {"vary": vary, "quantity": quantity, "fixed": brs["backward"].fixed,
                    "window": [start, to], "optima": opts, "transitions": transitions,
                    "curves": {k: {"values": b.values.tolist(), "V": b.V.tolist(),
                                   "X": b.X.tolist(), "stable": b.stable.tolist(),
                                   "spectral_radius": b.spectral_radius.tolist(),
                                   "eq27": eq27.tolist(), "eq27_full": full.tolist(),
                                   "small_beta": small.tolist()}
                               for k, (b, eq27, full, small) in curves.items()},
                    "forward_max_radius": float(max(brs["forward"].spectral_radius.max(),
                                                    brs["forward_gamma0"].spectral_radius.max()))}
        _choice(data, f"Fig. 5({tag}) parameters",
                f"{vary} in [{start:g}, {to:g}], {fixed}",
                {"a": "the paper prints none; beta = 1, gamma = 0.06 are Fig. 4(c)'s, and the "
                      "window starts at omega = 0.4, below the backward orbit's second "
                      "pitchfork (omega ~ 0.579), so that both transitions are drawn (on a log "
                      "omega axis: the window spans a factor 75)",
                 "b": "the paper prints none; 'larger beta and gamma' than (a) (Section 3.1); "
                      "omega on a log axis, as (a)",
                 "c": "the paper prints none; omega = 2, gamma = 0.1 are Fig. 4(a)'s, beta from "
                      "0.05 (the small-beta scaling of Eq. 27) to 6 (past the optimum of X)"}[tag])
    _choice(data, "Fig. 5 dash-dot curves",
            "the whole time mean of Eq. 26, i.e. Eq. 27 plus the four gamma terms "
            "(3/16) gamma (a1^2 + b1^2 + a1 c1 + b1 d1) that Eq. 27 drops as higher order, "
            "on the same a1, b1, c1, d1 (Eq. 21, 24; harmonic.asymptotic_speed(form='full')); "
            "legend 'whole mean of Eq. (26): Eq. (27) + the gamma terms it drops'",
            "not in the paper, which draws Eq. 27 alone (dashed): the dropped terms are "
            "O(eps^5) against Eq. 27's O(eps^3), O(eps^4) (docs/derivation.md), and the "
            "distance between the two curves shows how large they are where the scaling "
            "assumptions fail (large gamma in (b), large beta in (c))")
    _choice(data, "Fig. 5 small-beta law (not in the paper)",
            "V = beta^2 V2(gamma, omega) forward and -beta^2 V2(-gamma, omega) backward "
            "(docs/derivation.md, Section 14), dash-dot-dot beside Eq. 27 in Fig. 5(a) and 5(c) "
            f"(there up to beta = {SMALL_BETA_MAX:g}); in the data of every panel, at every "
            "branch point, as curves[key]['small_beta'] (speeds V)",
            "the exact leading order in beta, which Eq. 27 misses by 6-12 % even at small beta; "
            "drawn where beta is the paper's (a) or the axis (c), not in (b), whose beta = 2 "
            "is far outside it")
    _choice(data, "Fig. 5(c) inset",
            "an inset magnifies beta from 0.05 to 1.5 times the backward orbit's transition "
            "(beta ~ 0.92), y from the numerical branches there",
            "there X ~ beta^2 is small beside the window's range, and the unstable (dotted) "
            "part of the backward branch, below the transition, would lie on the Eq. 27 "
            "curves and the forward branches at X ~ 0; the numerical branches are drawn above "
            "the Eq. 27 curves in both")
    _choice(data, "Fig. 5 omega axis", "omega on a log axis in (a) and (b)",
            "the windows span a factor 75 and 20 (0.4 to 30, 1.5 to 30); on a log axis both "
            "show the low-omega pitchfork and the optimum, and (a) and (b) read alike")
    _choice(data, "Fig. 5 Eq. 27 data", "curves[key]['eq27'] and ['eq27_full'] are speeds V "
            "(X = V T, T = 2 pi / omega, in the X figure); at gamma = 0 in the data, not drawn",
            "the paper draws Eq. 27 for the forward (red) and backward (blue) orbits only; at "
            "gamma = 0 its curve would lie on the red one")
    data["fig5"] = res


def atlas_maps(out, cfg, data):
    """The stability atlas and its regime map at gamma = 0, 0.06, 0.1, 1 (atlas_plot.py)."""
    from ..maps.atlas_plot import paper_regime_maps
    summary = paper_regime_maps(out, grid=cfg["atlas_grid"])
    data["atlas"] = {k: v for k, v in summary.items() if k != "curves"}
    _choice(data, "atlas: Fig. 3 marks",
            "at gamma = 0.1 the box of Fig. 3(a)'s zoom window (beta 0.85 to 1.9, the lower "
            "boundary and the nose); Fig. 3(a)'s whole window is not boxed; the Fig. 3(b) cut "
            "(beta = 1) dotted at each gamma in its range",
            "Fig. 3(a)'s window (omega 0.4 to 20, beta 0.5 to 6) holds the whole atlas "
            "(omega 0.5 to 20, beta 0.5 to 6): its box would be the frame, so the panel's "
            "title says it instead")


#: what manifest.json records of the numerical settings (the library defaults used)
TOLERANCES = {"find_orbit": {"rtol": 1e-11, "atol": 1e-13, "tol": 1e-10},
              "continuation": {"rtol": 1e-11, "atol": 1e-13, "tol": 1e-10},
              "basins": {"rtol": 1e-7, "atol": 1e-9, "capture": 1e-3}}


def _parameters():
    return {"fig2": {"a": Params(1.1, 1.0, 2.5).as_dict(), "b": Params(10.0, 1.0, 10.0).as_dict()},
            "fig3": {tag: {"start": p.as_dict(), "vary": vary, "over": "omega",
                           "window": {k: list(v) for k, v in window.items()}}
                     for tag, p, vary, window, _ in FIG3},
            "fig4": {tag: {"start": p.as_dict(), "vary": vary, "range": list(rng)}
                     for tag, p, vary, rng, _ in FIG4},
            "fig5": {tag: {"start": p.as_dict(), "vary": vary, "to": to}
                     for tag, p, vary, to, _ in FIG5}}


def reproduce(out="reproduction", quick=False, progress=True):
    """Run everything; returns (data, checklist).  ``out`` is replaced atomically."""
    final = validate.output_folder("out", out)
    with validate.atomic_folder(final) as tmp:
        data, checklist = _reproduce(tmp, quick, progress)
        validate.write_manifest(tmp, {
            "command": "python -m swimcore reproduce" + (" --quick" if quick else ""),
            "mode": data["mode"], "settings": SETTINGS[data["mode"]],
            "parameters": _parameters(), "tolerances": TOLERANCES,
            "seconds": data["seconds"],
            "verdicts": {c["id"]: c["verdict"] for c in checklist}})
    return data, checklist


def _reproduce(out, quick, progress):
    mode = "quick" if quick else "full"
    cfg = SETTINGS[mode]
    data = {"mode": mode, "choices": []}
    t0 = time.perf_counter()
    steps = [("Fig. 2 (orbits, basins)", fig2), ("Fig. 3 (transition curves)", fig3),
             ("Fig. 4 (bifurcation diagrams)", fig4), ("Fig. 5 (speed, optima)", fig5),
             ("stability atlas (regime maps)", atlas_maps),
             ("evidence for the claims", evidence)]
    bar = tqdm(steps, desc="reproduce", unit="figure", disable=not progress)
    for label, fn in bar:
        bar.set_postfix_str(label)
        fn(out, cfg, data)
    checklist = claims(data)
    seconds = time.perf_counter() - t0
    data["seconds"] = seconds
    (out / "report.md").write_text(_report(data, checklist, mode, seconds))
    (out / "verdicts.json").write_text(json.dumps({c["id"]: c["verdict"] for c in checklist},
                                                  indent=1, sort_keys=True) + "\n")
    (out / "data.json").write_text(json.dumps(data, indent=1, default=float))
    return data, checklist


FIGURES = ("fig2a", "fig2b", "fig2c", "fig3a", "fig3b", "fig4a", "fig4b", "fig4c",
           "fig5a", "fig5b", "fig5c", "atlas")




class Expectations(dict):
    """Expected verdicts, with the file they came from (``source``)."""
    source = None


def expectations(path):
    """The expected verdicts in ``path``: a non-empty JSON object {claim id: verdict};
    ValueError (one line) when the file is missing, empty, not such an object."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ValueError(f"--expect {path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"--expect {path}: cannot be read ({exc})") from None
    if not text.strip():
        raise ValueError(f"--expect {path}: the file is empty")
    try:
        want = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"--expect {path}: not JSON ({exc})") from None
    if not isinstance(want, dict) or not want:
        raise ValueError(f"--expect {path}: must be a non-empty JSON object "
                         "{claim id: verdict}")
    for k, v in want.items():
        if v not in VERDICTS:
            raise ValueError(f"--expect {path}: claim {k} has verdict {v!r}, not one of "
                             f"{', '.join(map(repr, VERDICTS))}")
    out = Expectations(want)
    out.source = path
    return out


def check(out, expected):
    """Problems (a list of strings) with a reproduction in ``out`` against expected verdicts
    (a file, or the dict that ``expectations`` read from it before the run: an expectation
    file inside ``out`` is replaced by the run).

    The output must be complete (manifest.json, every file matching its hash, every
    figure) and the expectation must hold a verdict for every claim of the run, and no
    other: a partial expectation file cannot make the check vacuous.
    """
    out = Path(out)
    want = expected if isinstance(expected, dict) else expectations(expected)
    expected = getattr(expected, "source", expected)
    problems = []
    try:
        validate.read_manifest(out)
    except ValueError as exc:
        problems.append(str(exc))
    problems += [f"missing {out / f'{n}.{e}'}" for n in FIGURES for e in ("png", "pdf")
                 if not (out / f"{n}.{e}").exists()]
    if not (out / "report.md").exists():
        problems.append(f"missing {out / 'report.md'}")
    try:
        got = json.loads((out / "verdicts.json").read_text())
    except (OSError, ValueError):
        return problems + [f"missing or unreadable {out / 'verdicts.json'}"]
    for k in sorted(set(got) | set(want)):
        if k not in want:
            problems.append(f"claim {k}: no expected verdict in {expected} (it must list "
                            "every claim)")
        elif k not in got:
            problems.append(f"claim {k}: expected in {expected} but not checked by this run")
        elif got[k] != want[k]:
            problems.append(f"claim {k}: {got[k]} here, {want[k]} in the full run")
    return problems
