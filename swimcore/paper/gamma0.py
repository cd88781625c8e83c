"""The reproduction's gamma -> 0 step (the paper's closing question, "the dynamics
at gamma -> 0 needs further investigation"): the stability atlas of the backward orbit on
log axes at gamma = 0 and on a log grid of gamma down to 1e-4, with ln rho as a continuous
colour beside the stable/unstable classes; the backward basin's share beside its
stability; the stability surface gamma_c(beta, omega) along lines of fixed beta and of
fixed omega into gamma -> 0 (swimcore.maps.gamma0), the crossing and its criticality
along them, the codimension-2 points, and the scaling laws fitted where they hold.
Writes gamma0.png/.pdf and data["gamma0"]; ``section`` gives the report's "gamma -> 0"
section from that data."""

import time
from typing import Any

import numpy as np

from ..bifurcations import normal_form as NF
from ..bifurcations.curves import transition_curve
from ..dynamics.orbits import find_orbit
from ..maps import gamma0 as G
from ..maps.atlas import atlas
from ..maps.atlas_plot import readable_log_ticks
from ..maps.basins import basins
from ..model.params import Params
from .claims.rules import record_choice as _choice
from .claims.speed import gamma0_sensitivity

#: the atlas's gammas: 0 and a log grid down to 1e-4 (the paper's smallest nonzero gamma
#: is 0.06); its window on log axes
GAMMAS = (0.0, 1e-4, 1e-3, 1e-2, 1e-1)
#: (the paper's beta window, omega down to 0.3: beyond beta / omega ~ 20 the backward
#: orbit at gamma >= 1e-4 has ln rho ~ 1e2 to 1e3, 40 to 200 shooting segments and up to
#: seconds a point; at gamma = 0 and beta / omega above ~30 it sits on theta = +-pi/2,
#: the guard's region)
BETA, OMEGA = (0.5, 6.0), (0.3, 20.0)
#: the lines of the surface: beta fixed (omega stepping down) and omega fixed (beta up);
#: the quick run takes the first of each
BETA_LINES, OMEGA_LINES = (6.0, 1.0), (0.5, 2.0)
#: the basin point: the issue's (beta, omega), at gammas up to its gamma_c
BASIN_POINT = (6.0, 0.5)
#: the surface continued as a two-parameter curve (curves.transition_curve, vary gamma):
#: along beta = 6 from the issue's point (omega 0.5, gamma_c ~ 2e-3) down in omega; the
#: full run to omega 0.2 (gamma_c ~ 3e-7, where the curve's step floor stops it:
#: docs/gamma0_curve.py), the quick run to 0.3 (gamma_c ~ 2e-5); each checked by the root
#: in ln gamma at every CURVE_CHECK_EVERY-th point
CURVE_BETA, CURVE_FROM, CURVE_STEP = 6.0, 0.5, 0.02

#: (the quick atlas runs in this process: spawning workers costs more than its 80 points)
SETTINGS: dict[str, dict[str, Any]] = {
    "quick": {
        "atlas_grid": (4, 4),
        "atlas_workers": 1,
        "line_points": 14,
        "lines": 1,
        "basin_grid": 12,
        "basin_gammas": 4,
    },
    "full": {
        "atlas_grid": (12, 12),
        "atlas_workers": None,
        "line_points": 28,
        "lines": 2,
        "basin_grid": 40,
        "basin_gammas": 8,
    },
}
for _mode, _to, _every in (("quick", 0.3, 6), ("full", 0.2, 4)):
    SETTINGS[_mode].update(curve_to=_to, curve_check_every=_every)


def _line_values(over, n):
    """The stepping values of a line: omega from 5 down to 0.2, beta from 0.5 up to 12,
    log-spaced (each root bracketed from the ones before it)."""
    return np.geomspace(5.0, 0.2, n) if over == "omega" else np.geomspace(0.5, 12.0, n)


def _compact(r):
    keep = (
        "beta",
        "omega",
        "gamma_c",
        "status",
        "type",
        "multiplier",
        "normal_form_criticality",
        "criticality_coefficient",
        "criticality_coefficient_error",
        "criticality",
        "criticality_method",
        "unresolved",
    )
    return {k: r.get(k) for k in keep}


def surface(n, k):
    """The first k lines of fixed beta and of fixed omega (n roots each), with their fits
    and codimension-2 points."""
    lines = []
    for fixed, over, values in [
        ({"beta": b}, "omega", _line_values("omega", n)) for b in BETA_LINES[:k]
    ] + [({"omega": w}, "beta", _line_values("beta", n)) for w in OMEGA_LINES[:k]]:
        pts = G.surface_line(fixed, over, values)
        x = np.array([p[over] for p in pts])
        g = np.array(
            [
                p["gamma_c"] if p["gamma_c"] is not None and not p["unresolved"] else np.nan
                for p in pts
            ],
            dtype=float,
        )
        ratio = np.array([p["beta"] / p["omega"] for p in pts])
        lines.append(
            {
                "fixed": fixed,
                "over": over,
                "points": [_compact(p) for p in pts],
                "fits": {
                    "power": G.scaling_fit(x, g, "power"),
                    "exponential": G.scaling_fit(ratio, g, "exponential"),
                },
                "codim2": G.codim2(pts, over),
            }
        )
    return lines


def continued_curve(to, every):
    """gamma_c(omega) at beta = CURVE_BETA continued as a two-parameter curve from omega =
    CURVE_FROM down to ``to``, its exponential law fitted by the same criterion as the
    lines', and the root in ln gamma (maps.gamma0.gamma_c, a second method) at every
    ``every``-th point and the last."""
    start = Params(CURVE_BETA, 0.0, CURVE_FROM)
    t0 = time.perf_counter()
    c = transition_curve(
        start,
        "gamma",
        "omega",
        to,
        near=2e-3,
        step=CURVE_STEP,
        max_points=300,
        criticality=False,
        vary_range=(1e-9, 1.0),
    )
    omega, g = c.arrays()
    seconds = time.perf_counter() - t0
    checks = []
    for i in sorted({*range(0, len(omega), every), len(omega) - 1}):
        r = G.gamma_c(Params(CURVE_BETA, 0.0, float(omega[i])), guess=float(g[i]))
        root = r["gamma_c"] if r["status"] == "found" else None
        checks.append(
            {
                "omega": float(omega[i]),
                "curve": float(g[i]),
                "root": root,
                "relative": None if root is None else float(abs(root - g[i]) / g[i]),
            }
        )
    return {
        "beta": CURVE_BETA,
        "omega": omega.tolist(),
        "gamma_c": g.tolist(),
        "stop_reason": c.stop_reason,
        "seconds": seconds,
        "checks": checks,
        "fit": G.scaling_fit(CURVE_BETA / omega, g, "exponential"),
    }


def basin_shares(grid, n):
    """The backward orbit's basin share and ln rho at BASIN_POINT for gammas from 0 to just
    below its gamma_c (a grid x grid of initial conditions in [-pi, pi)^2)."""
    beta, omega = BASIN_POINT
    gc = G.gamma_c(Params(beta, 0.0, omega))["gamma_c"]
    gammas = [0.0, *np.geomspace(0.0001, 0.99 * gc, n - 1)]
    out = []
    for g in gammas:
        p = Params(beta, float(g), omega)
        o = find_orbit(p, "backward")
        share = basins(p, grid, progress=False).fractions()["backward"]
        out.append(
            {
                "gamma": float(g),
                "share": float(share),
                "log_spectral_radius": float(o.log_spectral_radius),
                "stability": o.stability,
            }
        )
    return {"beta": beta, "omega": omega, "gamma_c": gc, "grid": grid, "points": out}


def gamma0(out, cfg, data):
    """The reproduction's step (quick: coarse)."""
    mode = data.get("mode", "full")
    s = SETTINGS[mode]
    t0 = time.perf_counter()
    ds = atlas(
        list(GAMMAS),
        beta=BETA,
        omega=OMEGA,
        grid=s["atlas_grid"],
        log=("beta", "omega"),
        workers=s["atlas_workers"],
        progress=False,
    )
    t_atlas = time.perf_counter() - t0
    lines = surface(s["line_points"], s["lines"])
    t_lines = time.perf_counter() - t0 - t_atlas
    curve = continued_curve(s["curve_to"], s["curve_check_every"])
    shares = basin_shares(s["basin_grid"], s["basin_gammas"])
    issue = G.gamma_c(Params(6.0, 0.0, 0.5))
    seconds = time.perf_counter() - t0
    figure(out, ds, lines, shares, curve)
    maps = []
    for i, g in enumerate(GAMMAS):
        sub = ds.isel(gamma=i)
        lr = np.asarray(sub["backward_log_spectral_radius"].values, float)
        conv = np.asarray(sub["backward_converged"].values, bool)
        maps.append(
            {
                "gamma": g,
                "stable_fraction": float(np.mean(conv & (lr < 0))),
                "converged_fraction": float(conv.mean()),
                "log_rho_range": [float(np.nanmin(lr)), float(np.nanmax(lr))],
            }
        )
    data["gamma0"] = {
        "issue_point": _compact(issue),
        "atlas": {
            "gammas": list(GAMMAS),
            "beta": list(BETA),
            "omega": list(OMEGA),
            "grid": list(s["atlas_grid"]),
            "log": ["beta", "omega"],
            "maps": maps,
        },
        "lines": lines,
        "curve": curve,
        "basins": shares,
        "settings": {k: list(v) if isinstance(v, tuple) else v for k, v in s.items()},
        "seconds": {"atlas": t_atlas, "lines": t_lines, "all": seconds},
    }
    _choice(
        data,
        "gamma -> 0: the surface",
        "gamma_c as the root of ln rho = 0 in ln gamma (Brent), along lines of fixed beta "
        f"{BETA_LINES} and fixed omega {OMEGA_LINES}, the first loss of stability from "
        f"gamma = {G.GAMMA_FLOOR:g}",
        "the surface falls by decades as omega falls; in ln gamma it is smooth, and the "
        "two-parameter curve (curves.py) continues it along beta = 6, checked by those "
        "roots",
    )
    _choice(
        data,
        "gamma -> 0: scaling laws",
        f"power gamma_c ~ x^p and exponential gamma_c ~ exp(p beta/omega), fitted on "
        f"gamma_c in {G.SCALING_WINDOW}; 'holds' = at least {G.SCALING_MIN_POINTS} roots "
        f"over {G.SCALING_MIN_DECADES:g} decade with every local slope within "
        f"{100 * G.SCALING_TOLERANCE:g} % of the fitted one",
        "fixed in swimcore/maps/gamma0.py before the curves were computed",
    )


def figure(out, ds, lines, shares, curve):
    """gamma0.png/.pdf: top, ln rho of the backward orbit over (omega, beta) at each gamma
    (log axes, the ln rho = 0 contour between the classes, grey where not converged);
    bottom, gamma_c along the lines (roots) and the continued curve, and the basin share
    beside ln rho."""
    import matplotlib.pyplot as plt
    from matplotlib.colors import TwoSlopeNorm

    from . import figures as F

    n = len(GAMMAS)
    fig = plt.figure(figsize=(15.0, 7.2))
    outer = fig.add_gridspec(2, 1, height_ratios=(1, 1.05), hspace=0.45)
    top = outer[0].subgridspec(1, n, wspace=0.35)
    bottom = outer[1].subgridspec(1, 5, wspace=0.5)
    beta = ds["beta"].values
    omega = ds["omega"].values
    norm = TwoSlopeNorm(vcenter=0.0, vmin=-8.0, vmax=8.0)
    mesh = None
    for i, g in enumerate(GAMMAS):
        ax = fig.add_subplot(top[0, i])
        sub = ds.isel(gamma=i)
        lr = np.asarray(sub["backward_log_spectral_radius"].values, float).T
        conv = np.asarray(sub["backward_converged"].values, bool).T
        shown = np.where(conv, np.clip(lr, -8.0, 8.0), np.nan)
        mesh = ax.pcolormesh(beta, omega, shown, cmap="RdBu_r", norm=norm, shading="nearest")
        ax.pcolormesh(
            beta,
            omega,
            np.where(conv, np.nan, 1.0),
            cmap="Greys",
            vmin=0,
            vmax=2,
            shading="nearest",
        )
        if np.nanmin(shown) < 0 < np.nanmax(shown):
            ax.contour(beta, omega, shown, levels=[0.0], colors="k", linewidths=1.0)
        ax.set_xscale("log")
        ax.set_yscale("log")
        readable_log_ticks(ax.xaxis)
        readable_log_ticks(ax.yaxis)
        ax.set_title(rf"$\gamma = {g:g}$", fontsize=10)
        ax.set_xlabel(r"$\beta$")
        if i == 0:
            ax.set_ylabel(r"$\omega$")
    cb = fig.colorbar(mesh, ax=fig.axes[:n], shrink=0.85, pad=0.01)
    cb.set_label(r"$\ln\rho$ backward (clipped to $\pm 8$; black: $\ln\rho = 0$)")
    colours = [F.BLUE, F.RED, F.PURPLE, "0.3"]
    for col, over in enumerate(("omega", "beta")):
        ax = fig.add_subplot(bottom[0, 2 * col : 2 * col + 2])
        k = 0
        for ln in lines:
            if ln["over"] != over:
                continue
            x = np.array([p[over] for p in ln["points"]], float)
            y = np.array(
                [
                    p["gamma_c"] if p["gamma_c"] is not None and not p["unresolved"] else np.nan
                    for p in ln["points"]
                ],
                float,
            )
            name, value = next(iter(ln["fixed"].items()))
            ax.plot(x, y, "o-", ms=3, color=colours[k], label=rf"$\{name} = {value:g}$")
            ratio = np.array([p["beta"] / p["omega"] for p in ln["points"]])
            for law, on, style in (("power", x, "-"), ("exponential", ratio, ":")):
                fit = ln["fits"][law]
                if fit["holds"]:  # thick over the roots where it holds
                    inside = (on >= fit["range"][0]) & (on <= fit["range"][1])
                    ax.plot(
                        x[inside],
                        y[inside],
                        style,
                        lw=5,
                        alpha=0.35,
                        color=colours[k],
                        label=f"{law} law holds (p = {fit['slope']:.3g})",
                    )
            k += 1
        if over == "omega":
            ax.plot(
                curve["omega"],
                curve["gamma_c"],
                "-",
                color="k",
                lw=1.0,
                label=rf"continued curve, $\beta = {curve['beta']:g}$",
            )
        ax.axhspan(*G.SCALING_WINDOW, color="0.9", zorder=0)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(rf"$\{over}$")
        ax.set_ylabel(r"$\gamma_c$")
        readable_log_ticks(ax.xaxis)
        ax.set_title(rf"$\gamma_c$ vs $\{over}$ (grey band: the fit window)", fontsize=9)
        ax.legend(fontsize=8)
    ax = fig.add_subplot(bottom[0, 4])
    g = np.array([p["gamma"] for p in shares["points"]])
    gplot = np.where(g > 0, g, 0.3 * np.min(g[g > 0]))
    ax.plot(
        gplot,
        [100 * p["share"] for p in shares["points"]],
        "o-",
        color=F.BLUE,
        label="backward basin share (%)",
    )
    ax.set_xscale("log")
    ax.set_ylabel("basin share (%)")
    ax.set_xlabel(r"$\gamma$ (leftmost point: $\gamma = 0$)")
    ax2 = ax.twinx()
    ax2.plot(
        gplot,
        [p["log_spectral_radius"] for p in shares["points"]],
        "s--",
        color=F.RED,
        ms=3,
        label=r"$\ln\rho$",
    )
    ax2.axhline(0, color="k", lw=0.6)
    ax2.set_ylabel(r"$\ln\rho$ backward", color=F.RED)
    ax.axvline(shares["gamma_c"], color="k", ls=":", lw=1)
    ax.set_title(
        rf"$\beta={shares['beta']:g}, \omega={shares['omega']:g}$, "
        rf"{shares['grid']}$^2$ grid; dotted: $\gamma_c$",
        fontsize=9,
    )
    fig.suptitle(
        r"$\gamma \to 0$: backward orbit's stability, $\gamma_c(\beta, \omega)$ "
        "and basin share",
        fontsize=11,
    )
    F.save(fig, out, "gamma0")


def _num(v, f=".4g"):
    return "-" if v is None else format(v, f)


def _criticality(r):
    """A root's criticality as the report states it: the decided one and its method, and
    the normal-form coefficient with its error (it decides only beyond DECIDED errors)."""
    c = (
        f"normal-form c = {_num(r['criticality_coefficient'])} +- "
        f"{_num(r['criticality_coefficient_error'], '.2g')}"
    )
    if r["criticality_method"] == "normal form":
        return f"{r['criticality']} by the normal form, {c}"
    if r["criticality_method"] == "simulation":
        how = (
            "withdraw from it"
            if r["criticality"] == "subcritical"
            else "settle on an asymmetric orbit beside it"
        )
        return (
            f"{r['criticality']} by the flow beside the transition (the iterates started "
            f"beside the unstable orbit {how}); the normal form undecided, {c}, "
            f"|c| within {NF.DECIDED:g} errors of 0"
        )
    return f"criticality undecided (normal form: {c}; the flow beside it: undecided)"


def section(data):
    """The report's "gamma -> 0" section, (title, markdown), from data["gamma0"]."""
    d = data["gamma0"]
    ip = d["issue_point"]
    lines = [
        "The paper's closing question (\"the dynamics at gamma -> 0 needs further "
        'investigation"), answered for the backward orbit (`gamma0.png`).',
        "",
        f"- At beta = 6, omega = 0.5 the backward orbit loses stability at gamma_c = "
        f"{_num(ip['gamma_c'], '.10g')} ({ip['type']}: multiplier {ip['multiplier']} "
        f"of M; {_criticality(ip)}).",
        f"- Atlas: beta {d['atlas']['beta']}, omega {d['atlas']['omega']} on log axes, "
        f"{d['atlas']['grid'][0]} x {d['atlas']['grid'][1]} points, at gamma "
        + ", ".join(
            f"{m['gamma']:g} (stable {100 * m['stable_fraction']:.0f} %, "
            f"converged {100 * m['converged_fraction']:.0f} %)"
            for m in d["atlas"]["maps"]
        )
        + ".",
        "",
    ]
    b = d["basins"]
    lines += [
        f"Backward basin share at beta = {b['beta']:g}, omega = {b['omega']:g} "
        f"({b['grid']} x {b['grid']} initial conditions in [-pi, pi)^2), beside ln rho:",
        "",
        "| gamma | basin share | ln rho | stability |",
        "|---|---|---|---|",
    ]
    lines += [
        f"| {p['gamma']:.3g} | {100 * p['share']:.1f} % | {p['log_spectral_radius']:.3g} "
        f"| {p['stability']} |"
        for p in b["points"]
    ]
    lines += [
        "",
        "Stability surface gamma_c along lines (root of ln rho = 0 in ln gamma); "
        "scaling laws fitted on gamma_c in "
        f"{G.SCALING_WINDOW} where they hold (criterion fixed in "
        "`swimcore/maps/gamma0.py`):",
        "",
        "| line | roots | crossings | power law p (+- s.e.) | exponential law "
        "gamma_c ~ exp(p beta/omega) (+- s.e.) | held over | codim-2 points |",
        "|---|---|---|---|---|---|---|",
    ]
    for ln in d["lines"]:
        name, value = next(iter(ln["fixed"].items()))
        found = [p for p in ln["points"] if p["gamma_c"] is not None and not p["unresolved"]]
        kinds = sorted(
            {
                f"{p['type']} ({p['multiplier']}, {p['criticality']}"
                f"{'' if p['criticality_method'] is None else ' by ' + p['criticality_method']})"
                for p in found
            }
        )
        fp, fe = ln["fits"]["power"], ln["fits"]["exponential"]

        def fit(f):
            return (
                f"{f['slope']:.3f} +- {f['slope_error']:.2g} (local "
                f"{f['local_slopes'][0]:.3f} to {f['local_slopes'][1]:.3f})"
                if f["holds"]
                else "does not hold"
            )

        held = (
            f"beta/omega {fe['range'][0]:.3g} to {fe['range'][1]:.3g} (gamma_c "
            f"{fe['gamma_range'][0]:.2g} to {fe['gamma_range'][1]:.2g})"
            if fe["holds"]
            else "-"
        )
        c2 = (
            "; ".join(
                f"{c['type']} between {ln['over']} = {c['between'][0]:.4g} and "
                f"{c['between'][1]:.4g}" + (f" ({c['from']} to {c['to']})" if "from" in c else "")
                for c in ln["codim2"]
            )
            or "none"
        )
        lines.append(
            f"| {name} = {value:g}, {ln['over']} stepping | {len(found)} of "
            f"{len(ln['points'])} | {'; '.join(kinds)} | {fit(fp)} | {fit(fe)} | "
            f"{held} | {c2} |"
        )
    c = d["curve"]
    checked = [k for k in c["checks"] if k["relative"] is not None]
    fe = c["fit"]
    lines += [
        "",
        f"The surface continued as a two-parameter curve (`curves.transition_curve`"
        f", vary gamma, over omega) along beta = {c['beta']:g}: {len(c['omega'])} "
        f"points from omega = {c['omega'][0]:.4g} (gamma_c = {c['gamma_c'][0]:.3g}) to "
        f"{c['omega'][-1]:.4g} (gamma_c = {c['gamma_c'][-1]:.3g}), {c['seconds']:.0f} s; "
        f"stopped: {c['stop_reason']}. Against the root in ln gamma at "
        f"{len(checked)} of its points (of {len(c['checks'])} tried): largest relative "
        "difference "
        + (f"{max(k['relative'] for k in checked):.1e}" if checked else "-")
        + ". Exponential law gamma_c ~ exp(p beta/omega) on it: "
        + (
            f"p = {fe['slope']:.4f} +- {fe['slope_error']:.2g} over beta/omega "
            f"{fe['range'][0]:.3g} to {fe['range'][1]:.3g}"
            if fe["holds"]
            else "does not hold by the criterion"
        )
        + ".",
    ]
    lines += [
        "",
        "The transition's sensitivity to gamma along the lines (Sec. 4: 'gamma is a very "
        "sensitive parameter'; convention 'sensitive', |e| > 1; row "
        "gamma_sensitive_transition cites the same numbers): "
        f"{gamma0_sensitivity(data)}. Where the exponential law gamma_c ~ exp(p beta / "
        "omega) holds, |d ln omega_c / d ln gamma| = omega / (|p| beta): below 1 for beta "
        "/ omega > 1 / |p|.",
        "",
        "Roots not found or flagged are listed by status in data.json "
        "(`gamma0.lines`): 'unstable at the floor' (gamma_c below "
        f"{G.GAMMA_FLOOR:g}), 'not converged', 'unresolved' (the orbit passes within "
        "1e-8 of theta = +-pi/2, where rounding decides it).",
        "",
    ]
    return "gamma -> 0", "\n".join(lines)
