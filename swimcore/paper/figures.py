"""The paper's figures (Fig. 2-5), drawn from computed data with matplotlib.

Styles follow the captions: stable solid, unstable dashed (dotted for speeds), forward
red, backward blue, asymmetric purple (Fig. 2) or green/blue (Fig. 4), harmonic balance
black dotted, asymptotic dashed.  Every colour and style drawn is in a legend (Fig. 4 and
5: a branch legend and a style legend); where two curves coincide both are made to show
(thin harmonic balance over the wider branch, alternating dashes for equal multipliers,
the numerical branches above the asymptotic curves).  Each figure is written as PNG and
PDF.
"""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib import patheffects

RED, BLUE, GREEN, PURPLE = "#d62728", "#1f77b4", "#2ca02c", "#9467bd"
LIGHT_BLUE = "#9ecae1"


def save(fig, out_dir, name):
    paths = []
    for ext in ("png", "pdf"):
        p = out_dir / f"{name}.{ext}"
        # no creation date in the PDF: the same data give the same file
        fig.savefig(
            p,
            dpi=130,
            bbox_inches="tight",
            metadata={"CreationDate": None} if ext == "pdf" else None,
        )
        paths.append(p)
    plt.close(fig)
    return paths


def _unwrap_about(theta, center):
    return (theta - center + math.pi) % (2 * math.pi) - math.pi + center


def orbit_plane(trajectories, title):
    """Fig. 2(a), 2(b): one period of each orbit in the (theta, phi) plane.

    trajectories: list of (Trajectory, center, colour, linestyle, label)."""
    fig, ax = plt.subplots(figsize=(5.2, 4.0))
    for tr, center, colour, ls, label in trajectories:
        ax.plot(_unwrap_about(tr.theta, center), tr.phi, color=colour, ls=ls, lw=1.8, label=label)
    ax.set_xlabel(r"$\theta$ [rad]")
    ax.set_ylabel(r"$\phi$ [rad]")
    ax.set_title(title, fontsize=10)
    ax.set_xticks([-math.pi / 2, 0, math.pi / 2, math.pi, 3 * math.pi / 2])
    ax.set_xticklabels([r"$-\pi/2$", "0", r"$\pi/2$", r"$\pi$", r"$3\pi/2$"])
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    return fig


def _wrapped(theta, phi, lo):
    """(theta, phi) with theta wrapped into [lo, lo + 2 pi) and nan where the wrap jumps,
    so that a line drawn through them does not cross the window."""
    th = (np.asarray(theta) - lo) % (2 * math.pi) + lo
    ph = np.asarray(phi, float)
    jumps = np.nonzero(np.abs(np.diff(th)) > math.pi)[0] + 1
    return np.insert(th, jumps, np.nan), np.insert(ph, jumps, np.nan)


def basin_map(b, attractors, title, saddles=(), manifolds=()):
    """Fig. 2(c): the grid of initial conditions coloured by the attractor it converges to
    (forward red, backward blue, as the caption), with a key; the attractors (z(0), filled
    circles, and one period of each, solid) and the saddle orbits (z(0), crosses, one
    period dashed) with their stable manifolds (black), the basin boundaries.  The key
    names what is drawn (``basins --out`` draws the basins alone).

    attractors: list of (name, z0, Trajectory); saddles: list of (z0, Trajectory);
    manifolds: list of (N, 2) arrays of (theta, phi)."""
    from matplotlib.colors import ListedColormap
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    colours = {"forward": RED, "backward": BLUE}
    img = np.full(b.labels.shape, np.nan)
    cmap_list = []
    for i, name in enumerate(b.attractor_names):
        img[b.labels == i] = i
        cmap_list.append(colours.get(name, "grey"))
    fig, ax = plt.subplots(figsize=(5.4, 4.4))
    # each pixel centred on its grid node (the nodes include both ends of the window)
    dth, dph = (b.theta[1] - b.theta[0]) / 2, (b.phi[1] - b.phi[0]) / 2
    extent = (b.theta[0] - dth, b.theta[-1] + dth, b.phi[0] - dph, b.phi[-1] + dph)
    ax.imshow(
        img,
        origin="lower",
        aspect="auto",
        interpolation="nearest",
        extent=extent,
        cmap=ListedColormap(cmap_list or ["grey"]),
        vmin=-0.5,
        vmax=max(len(cmap_list) - 0.5, 0.5),
        alpha=0.45,
    )
    lo = b.theta[0]
    for points in manifolds:
        ax.plot(*_wrapped(points[:, 0], points[:, 1], lo), "-", color="k", lw=1.3)
    for name, z0, tr in attractors:
        c = colours.get(name, "grey")
        ax.plot(*_wrapped(tr.theta, tr.phi, lo), "-", color=c, lw=1.8)
        ax.plot(*_wrapped([z0[0]], [z0[1]], lo), "o", color=c, mec="k", ms=7)
    for z0, tr in saddles:
        ax.plot(*_wrapped(tr.theta, tr.phi, lo), "--", color=PURPLE, lw=1.5)
        ax.plot(*_wrapped([z0[0]], [z0[1]], lo), "X", color=PURPLE, mec="k", ms=8)
    ax.set_xlim(b.theta[0], b.theta[-1])
    ax.set_ylim(b.phi[0], b.phi[-1])
    ax.set_xlabel(r"$\theta(0)$ [rad]")
    ax.set_ylabel(r"$\phi(0)$ [rad]")
    fr = b.fractions()
    ax.set_title(
        title + "\n" + ", ".join(f"{k} {100 * v:.1f}%" for k, v in fr.items() if v > 0), fontsize=9
    )
    key = [
        Patch(facecolor=colours.get(n, "grey"), alpha=0.45, label=f"basin of the {n} orbit")
        for n in b.attractor_names
    ]
    if (b.labels < 0).any():
        key.append(Patch(facecolor="white", edgecolor="0.5", label="other / not converged"))
    for drawn, handle in (
        (
            attractors,
            Line2D(
                [],
                [],
                color="0.3",
                marker="o",
                mec="k",
                lw=1.8,
                label="stable orbit: z(0) and one period",
            ),
        ),
        (
            saddles,
            Line2D(
                [],
                [],
                color=PURPLE,
                marker="X",
                mec="k",
                ls="--",
                lw=1.5,
                label="saddle orbit: z(0) and one period",
            ),
        ),
        (manifolds, Line2D([], [], color="k", lw=1.3, label="stable manifolds of the saddles")),
    ):
        if len(drawn):
            key.append(handle)
    ax.legend(handles=key, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig


def _perimeter(x, y, window):
    """Position of (x, y) on the boundary of the window, counter-clockwise from its
    lower-left corner, in [0, 4) (each side 1; the point is projected onto the nearest
    side, distances measured as drawn: log x, linear y)."""
    (x0, x1), (y0, y1) = window["omega"], window["value"]
    u, v = math.log(x / x0) / math.log(x1 / x0), (y - y0) / (y1 - y0)
    d = {0: v, 1: 1 - u, 2: 1 - v, 3: u}  # distance to each side
    side = min(d, key=d.get)
    return {0: u, 1: 1 + v, 2: 3 - u, 3: 4 - v}[side] % 4


def stable_polygon(x, y, stable_side, window):
    """The stable region of Fig. 3 inside ``window``: the boundary curve (x, y), in order,
    closed along the window's edge by whichever of the two ways round holds the stable
    side of the curve's first point (``stable_side`` "above" or "below" in y).  Returns the
    polygon's vertices (N x 2)."""
    from matplotlib.path import Path

    (x0, x1), (y0, y1) = window["omega"], window["value"]
    corners = {0.0: (x0, y0), 1.0: (x1, y0), 2.0: (x1, y1), 3.0: (x0, y1)}
    s_end, s_start = _perimeter(x[-1], y[-1], window), _perimeter(x[0], y[0], window)
    curve = np.column_stack([x, y])
    probe = (
        x[0] - 1e-3 * (x[0] - x[1]) if len(x) > 1 else x[0],
        y[0] + (1 if stable_side == "above" else -1) * 1e-3 * (y1 - y0),
    )
    for sense in (1, -1):  # counter-clockwise, then clockwise, from end to start
        span = (s_start - s_end) % 4 if sense == 1 else (s_end - s_start) % 4
        passed = sorted(
            (c for c in corners if 0 < (sense * (c - s_end)) % 4 < span),
            key=lambda c: (sense * (c - s_end)) % 4,
        )
        poly = np.vstack([curve] + [np.array([corners[c]]) for c in passed])
        if Path(poly).contains_point(probe):
            return poly
    raise RuntimeError("neither closure of the boundary holds its stable side")


def stability_boundary(
    omega, value, asymptotic, hb, part, noses, stable_side, ylabel, windows, title, linear=None
):
    """Fig. 3: the boundary of the backward orbit's stable region in the (omega, value)
    plane, continued through the nose (numeric, solid), the stable region shaded, and at
    every boundary point Eq. 20 (dashed) and Eq. 15 (dotted) solved from it; at the omegas
    of the upper boundary (beyond the nose) those are markers, each the root Newton finds
    from that point: the lower root, since neither closed form has an upper one (labelled
    so).  ``linear``: (omega, value) of the linear-response transition R1 (not in the
    paper; docs/derivation.md, Section 11), dash-dot.  One panel per window (the whole
    boundary; a zoom), omega on a log axis."""
    fig, axes = plt.subplots(1, len(windows), figsize=(5.4 * len(windows), 4.2), squeeze=False)
    upper = part == "upper"
    for ax, window in zip(axes[0], windows):
        ax.fill(
            *stable_polygon(omega, value, stable_side, windows[0]).T,
            color=BLUE,
            alpha=0.15,
            lw=0,
            label="backward orbit stable",
        )
        ax.plot(omega, value, "-", color=BLUE, lw=2, label="numerical (shooting)")
        for ys, ls, marker, colour, name in (
            (asymptotic, "--", "x", "k", "asymptotic, Eq. (20)"),
            (hb, ":", "+", GREEN, "first harmonic, Eq. (15)"),
        ):
            ax.plot(omega, np.where(upper, np.nan, ys), ls, color=colour, lw=1.6, label=name)
            if upper.any():
                # solved at the upper boundary's omega, Eq. 20 / 15 have only the root
                # near the lower boundary: these markers are that lower root
                ax.plot(
                    omega[upper],
                    ys[upper],
                    marker,
                    color=colour,
                    ms=5,
                    ls="none",
                    label=f"{name.split(',')[1].strip()} at the upper boundary's "
                    r"$\omega$: its lower root (no upper one)",
                )
        if linear is not None:
            ax.plot(
                *linear, "-.", color=RED, lw=1.3, label="linear response, R1 (not in the paper)"
            )
        for sp in noses:
            ax.plot(
                sp["omega"],
                sp["value"],
                "o",
                color="k",
                mfc="none",
                ms=8,
                label=rf"nose, $\omega$ = {sp['omega']:.4f}",
            )
        ax.set_xscale("log")
        ax.set_xlim(*window["omega"])
        ax.set_ylim(*window["value"])
        ax.set_xlabel(r"$\omega$")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3, which="both")
    axes[0, 0].set_title(title, fontsize=10, loc="left")
    if len(windows) > 1:
        axes[0, 1].set_title("zoom: the lower boundary and the nose", fontsize=9)
    axes[0, -1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig


def _stability_line(
    ax,
    x,
    y,
    stable,
    colour,
    label,
    unstable_ls="--",
    lw=1.8,
    stable_ls="-",
    zorder=2.5,
    unstable_kw=None,
):
    """``stable_ls`` where stable, ``unstable_ls`` where unstable (one legend entry);
    ``unstable_kw``: further keywords of the unstable part's line."""
    stable = np.asarray(stable, bool)
    first = True
    for flag, ls in ((True, stable_ls), (False, unstable_ls)):
        yy = np.where(stable == flag, y, np.nan)
        # join the segments at the stability change
        for i in range(1, len(yy)):
            if stable[i] != stable[i - 1]:
                j = i if flag == stable[i - 1] else i - 1
                yy[j] = y[j]
        if np.isfinite(yy).any():
            # the unstable part just under the stable one: where they join, the solid shows
            ax.plot(
                x,
                yy,
                ls=ls,
                color=colour,
                lw=lw,
                label=label if first else None,
                zorder=zorder if flag else zorder - 0.01,
                **({} if flag else unstable_kw or {}),
            )
            first = False


#: Fig. 4's line styles: what each means (a legend in black beside the colour legend, as
#: Fig. 5).  The harmonic-balance curves are drawn thin over the wider shooting branches:
#: on the symmetric branch (theta_mean = pi in both) the red line's solid or dashed stroke
#: shows round the black dots.
BIF_STYLES = {
    "stable": ("-", "numerical, stable"),
    "unstable": ("--", "numerical, unstable"),
    "hb": (":", "harmonic balance (Sec. 3.2.1)"),
}
BIF_LW, HB_LW = 2.6, 1.1
#: the mirror asymmetric branches have equal multipliers: in max |lambda| (+) and (-) are
#: drawn in alternating dashes, so that both show on the one curve: {stability: (pattern of
#: (+), pattern of (-))}; stable, the dashes join (a solid line in two colours), unstable,
#: gaps part them (a dashed line in two colours).  In units of the line width.
MIRROR_DASHES = {
    True: ((0.0, (3.0, 3.0)), (3.0, (3.0, 3.0))),
    False: ((0.0, (2.5, 5.0)), (3.75, (2.5, 5.0))),
}


def bifurcation_diagram(sym, asym, forward, hb_sym, hb_asym, vary_label, title, log_x=False):
    """Fig. 4(a)-(c): theta_mean against the parameter, and 4(d)-(f): max |lambda|.  Every
    colour and line style drawn is in a legend: the branches (colours) and the styles
    (stable solid, unstable dashed, harmonic balance dotted) beside the top panel, the
    mirror branches' alternating dashes and |lambda| = 1 beside the lower one."""
    from matplotlib.legend_handler import HandlerTuple
    from matplotlib.lines import Line2D

    fig, (ax, bx) = plt.subplots(2, 1, figsize=(5.2, 6.4), sharex=True)
    colours = [(RED, r"backward, $\bar\theta=\pi$")]
    _stability_line(ax, sym.values, sym.theta_mean, sym.stable, RED, None, lw=BIF_LW)
    mirror = list(zip(asym, (GREEN, BLUE) * len(asym)))
    for br, colour in mirror:
        _stability_line(ax, br.values, br.theta_mean, br.stable, colour, None, lw=BIF_LW)
    for br, colour in mirror[:2]:
        colours.append((colour, f"asymmetric ({br.label[-1]})"))
    if forward is not None:
        for offset in (0.0, 2 * math.pi):
            _stability_line(
                ax,
                forward.values,
                forward.theta_mean + offset,
                forward.stable,
                PURPLE,
                None,
                lw=BIF_LW,
            )
        colours.append((PURPLE, r"forward, $\bar\theta=0$ ($\equiv 2\pi$)"))
    for x, th in [hb_sym, *hb_asym]:
        ax.plot(x, th, BIF_STYLES["hb"][0], color="k", lw=HB_LW, zorder=3)
    ax.set_ylabel(r"$\bar\theta$ [rad]")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    # outside the axes: they hide no curve
    key = ax.legend(
        handles=[Line2D([], [], color=c, lw=BIF_LW, label=label) for c, label in colours],
        fontsize=7,
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        title="branch",
        title_fontsize=7,
    )
    ax.add_artist(key)
    ax.legend(
        handles=[
            Line2D([], [], color="k", ls=ls, lw=HB_LW if k == "hb" else 1.6, label=label)
            for k, (ls, label) in BIF_STYLES.items()
        ],
        fontsize=7,
        loc="upper left",
        bbox_to_anchor=(1.01, 0.42),
        title="line style",
        title_fontsize=7,
    )

    _stability_line(bx, sym.values, sym.spectral_radius, sym.stable, RED, None, lw=1.8)
    for i, (br, colour) in enumerate(mirror):
        _stability_line(
            bx,
            br.values,
            br.spectral_radius,
            br.stable,
            colour,
            None,
            lw=1.8,
            stable_ls=MIRROR_DASHES[True][i % 2],
            unstable_ls=MIRROR_DASHES[False][i % 2],
        )
    if forward is not None:
        _stability_line(
            bx, forward.values, forward.spectral_radius, forward.stable, PURPLE, None, lw=1.8
        )
    bx.axhline(1.0, color="grey", lw=0.8)
    _radius_axis(
        bx,
        [sym.spectral_radius]
        + [br.spectral_radius for br in asym]
        + ([forward.spectral_radius] if forward is not None else []),
    )
    if log_x:
        _log_axis(bx.xaxis, [sym.values[0], sym.values[-1]])
    bx.set_xlabel(vary_label)
    bx.set_ylabel(r"max $|\lambda|$")
    bx.grid(alpha=0.3, which="both")
    handles, labels = [], []
    if len(mirror) >= 2:
        for flag, word in ((False, "unstable"), (True, "stable")):
            if any((np.asarray(br.stable, bool) == flag).any() for br, _ in mirror):
                handles.append(
                    tuple(
                        Line2D([], [], color=c, ls=MIRROR_DASHES[flag][i], lw=1.8)
                        for i, (_, c) in enumerate(mirror[:2])
                    )
                )
                labels.append(
                    f"asymmetric (+) and (-), {word}:\nequal multipliers, one "
                    "curve\nin alternating colours"
                )
    handles.append(Line2D([], [], color="grey", lw=0.8))
    labels.append(r"$|\lambda| = 1$ (stability transition)")
    bx.legend(
        handles,
        labels,
        handler_map={tuple: HandlerTuple(ndivide=1)},
        fontsize=7,
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        handlelength=3.0,
    )
    return fig


def _radius_axis(ax, radii):
    """Fig. 4(d)-(f)'s max |lambda| axis: linear where the radii drawn span less than a
    factor 10 (a log axis there has a single decade label and unreadable minor labels such
    as 9.8 x 10^-1), else log labelled in plain numbers at 1, 2, 5 times the powers of ten."""
    r = np.concatenate([np.asarray(x, float).ravel() for x in radii])
    r = r[np.isfinite(r) & (r > 0)]
    lo, hi = (float(r.min()), float(r.max())) if r.size else (0.5, 2.0)
    if hi / lo < 10:
        ax.set_yscale("linear")
        return
    k = range(math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1)
    _log_axis(ax.yaxis, [lo, hi], ticks=[m * 10.0**e for e in k for m in (1, 2, 5)])


def _log_axis(axis, values, ticks=(0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100)):
    """A log axis labelled in plain numbers at 1, 2, 5 times the powers of ten within
    ``values``' range (the default labels 2 x 10^0, 3 x 10^0 ... of a window under a factor
    100 overlap), minor ticks unlabelled."""
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter

    if axis.axis_name == "x":
        axis.axes.set_xscale("log")
    else:
        axis.axes.set_yscale("log")
    lo, hi = min(values), max(values)
    axis.set_major_locator(FixedLocator([t for t in ticks if lo <= t <= hi]))
    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(NullFormatter())


#: Fig. 5's line styles: what each means (one legend, in black, beside the colour legend)
#: "eq27_full" is not in the paper: the whole time mean of Eq. (26), i.e. Eq. (27) with the
#: gamma terms it drops as higher order (docs/derivation.md; harmonic.asymptotic_speed)
SPEED_STYLES = {
    "stable": ("-", "numerical, stable"),
    "unstable": (":", "numerical, unstable"),
    "eq27": ("--", "Eq. (27)"),
    "eq27_full": (
        "-.",
        "whole mean of Eq. (26):\nEq. (27) + the $\\gamma$ terms\nit drops (not in the paper)",
    ),
    "small_beta": (
        (0, (6, 2, 1, 2, 1, 2)),
        "exact small-$\\beta$ law\n$\\pm\\beta^2 V_2(\\pm\\gamma)$, R2 (not in the paper)",
    ),
}
#: drawing order: the numerical branches above the asymptotic curves, so that where they
#: meet (small beta in Fig. 5(c), the unstable dotted backward branch) the numerical shows
NUMERIC_Z, ASYMPTOTIC_Z = 3.0, 2.0
#: the asymptotic curves a shade lighter than the numerical ones; the unstable (dotted)
#: numerical parts in round dots, each in a white rim, so that they show over what they cross
ASYMPTOTIC_ALPHA = 0.7
UNSTABLE_KW = {
    "dash_capstyle": "round",
    "path_effects": [patheffects.withStroke(linewidth=3.4, foreground="white")],
}


def speed_figure(
    curves,
    asymptotic,
    transitions,
    quantity,
    xlabel,
    ylabel,
    title,
    optima,
    log_x=False,
    inset=None,
    clip=False,
    larger_gamma=None,
):
    """Fig. 5: V (or X) along the branches, solid stable / dotted unstable, Eq. 27 dashed,
    the whole mean of Eq. 26 (Eq. 27 with the gamma terms it drops; not in the paper)
    dash-dot and the exact small-beta law R2 (not in the paper) dash-dot-dot, where given
    (each entry of ``asymptotic`` is (x, y, colour, style), style a key of
    SPEED_STYLES), under the numerical branches (NUMERIC_Z), vertical black lines at the
    stability transitions of the backward orbit, optima marked.  Two legends, outside the
    axes so that they hide no curve: the colours (branches) and the styles.  The branches
    are drawn widest first (forward at gamma != 0 under the thinner forward at gamma = 0,
    which lies close to it), so no curve hides another.  ``inset``: ((x0, x1), (y0, y1),
    bounds), the same curves magnified in an inset at ``bounds`` (axes fraction x, y, w, h),
    its window marked on the main axes (Fig. 5(c): the small-beta part, where the unstable
    backward branch lies near X = 0).  ``clip``: the y range is the numerical branches'
    (padded), the asymptotic curves clipped to it, and where each leaves it is written on
    the axes.  ``larger_gamma``: (Branch, optimum, gamma, optimum at the figure's gamma),
    the backward branch at a larger gamma drawn thin with its optimum (a square, open where
    unstable) and an arrow to the optimum at the figure's gamma (Sec. 3.1: the optimum
    tuned into the stable region by lowering gamma)."""
    from matplotlib.lines import Line2D

    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    widths = (3.4, 2.2, 1.3)

    def draw(a, scale=1.0):
        for (br, colour, _label), lw in zip(curves, widths):
            _stability_line(
                a,
                br.values,
                getattr(br, quantity),
                br.stable,
                colour,
                None,
                unstable_ls=SPEED_STYLES["unstable"][0],
                lw=lw * scale,
                zorder=NUMERIC_Z,
                unstable_kw=UNSTABLE_KW,
            )
        for x, y, colour, style in asymptotic:
            a.plot(
                x,
                y,
                ls=SPEED_STYLES[style][0],
                color=colour,
                lw=1.2 * scale,
                alpha=ASYMPTOTIC_ALPHA,
                zorder=ASYMPTOTIC_Z,
            )
        for xv in transitions:
            a.axvline(xv, color="k", lw=0.9)
        for o, colour in optima:
            if o.get("interior"):
                a.plot(
                    o["value"], o[quantity], "o", color=colour, ms=7, mfc="none", mew=1.5, zorder=4
                )
        a.axhline(0.0, color="grey", lw=0.6)
        if log_x:
            _log_axis(a.xaxis, [x for br, _, _ in curves for x in (br.values[0], br.values[-1])])
        a.grid(alpha=0.3)

    draw(ax)
    if larger_gamma is not None:
        br, o, _g, target = larger_gamma
        _stability_line(
            ax,
            br.values,
            getattr(br, quantity),
            br.stable,
            LIGHT_BLUE,
            None,
            unstable_ls=SPEED_STYLES["unstable"][0],
            lw=1.2,
            zorder=NUMERIC_Z,
            unstable_kw=UNSTABLE_KW,
        )
        ax.plot(
            o["value"],
            o[quantity],
            "s",
            color=BLUE,
            ms=7,
            mfc=BLUE if o["stable"] else "white",
            mew=1.4,
            zorder=5,
        )
        ax.annotate(
            "",
            xy=(target["value"], target[quantity]),
            xytext=(o["value"], o[quantity]),
            arrowprops={"arrowstyle": "->", "color": "k", "lw": 0.9},
            zorder=5,
        )
    if clip:
        ys = np.concatenate([np.asarray(getattr(br, quantity), float) for br, _, _ in curves])
        lo, hi = float(np.nanmin(ys)), float(np.nanmax(ys))
        pad = 0.08 * (hi - lo)
        ax.set_ylim(lo - pad, hi + pad)
        notes = []
        for x, y, colour, style in asymptotic:
            out = np.flatnonzero((np.asarray(y) < lo - pad) | (np.asarray(y) > hi + pad))
            if out.size:
                notes.append(
                    f"{SPEED_STYLES[style][1].splitlines()[0]} "
                    f"({'forward' if colour == RED else 'backward'}) leaves the axes "
                    f"at {xlabel} = {x[out[0]]:.2g}"
                )
        if notes:
            ax.text(
                0.98,
                0.53,
                "y range: the numerical branches'; clipped:\n" + "\n".join(notes),
                transform=ax.transAxes,
                ha="right",
                va="bottom",
                fontsize=6,
                color="0.25",
            )
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    if inset is not None:
        (x0, x1), (y0, y1), bounds = inset
        axins = ax.inset_axes(bounds)
        draw(axins, scale=0.8)
        axins.set_xlim(x0, x1)
        axins.set_ylim(y0, y1)
        axins.tick_params(labelsize=6)
        axins.set_facecolor("white")
        ax.indicate_inset_zoom(axins, edgecolor="0.3", lw=0.8)
    extra = (
        []
        if larger_gamma is None
        else [
            Line2D(
                [],
                [],
                color=LIGHT_BLUE,
                lw=1.2,
                label=rf"backward, $\gamma$ = {larger_gamma[2]:g}" + "\n(arrow: its optimum "
                "to the one at\n" + r"the panel's $\gamma$, Sec. 3.1)",
            )
        ]
    )
    colours = ax.legend(
        handles=[
            Line2D([], [], color=c, lw=lw, label=label) for (_, c, label), lw in zip(curves, widths)
        ]
        + extra,
        fontsize=7,
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        title="branch",
        title_fontsize=7,
    )
    ax.add_artist(colours)
    drawn = {"stable", "unstable"} | {style for *_, style in asymptotic}
    styles = [
        Line2D([], [], color="k", ls=ls, lw=1.4, label=label)
        for key, (ls, label) in SPEED_STYLES.items()
        if key in drawn
    ]
    styles += [
        Line2D(
            [],
            [],
            color="k",
            lw=0.9,
            marker="|",
            ms=10,
            ls="none",
            label="stability transition (backward)",
        ),
        Line2D([], [], color="k", marker="o", mfc="none", ls="none", label="optimum"),
        *(
            []
            if larger_gamma is None
            else [
                Line2D(
                    [],
                    [],
                    color=BLUE,
                    marker="s",
                    mfc=BLUE if larger_gamma[1]["stable"] else "white",
                    ls="none",
                    label=rf"optimum at $\gamma$ = {larger_gamma[2]:g} "
                    f"({'stable' if larger_gamma[1]['stable'] else 'unstable'})",
                )
            ]
        ),
        Line2D([], [], color="grey", lw=0.6, label=f"{quantity} = 0"),
    ]
    ax.legend(
        handles=styles,
        fontsize=7,
        loc="upper left",
        bbox_to_anchor=(1.01, 0.55),
        title="line style",
        title_fontsize=7,
        handlelength=3.2,
    )
    return fig
