"""Regime maps of a stability atlas: which symmetric orbits are stable where, the
continued pitchfork curves of the backward orbit, its mean speed as contours, and any
windows or cuts a caller marks on a panel (the paper's Fig. 3 marks are
swimcore.paper.atlas_maps').

The pitchfork curves are two-parameter continuations (``branches.transition_curve``, the
Fig. 3 machinery) seeded where the atlas's backward stability changes along beta.
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap

from ..model.params import Params

#: regime codes of :func:`regimes`, their names and colours
REGIMES = (
    "forward stable only",
    "both stable",
    "backward stable only",
    "neither stable",
    "not converged",
)
COLOURS = ("#f4b6b6", "#b9a3d9", "#9cc3e6", "#ffffff", "#bdbdbd")


def _slices(ds):
    if "gamma" in ds.dims:
        return [(float(g), ds.sel(gamma=g)) for g in ds.gamma.values]
    return [(float(ds.gamma), ds)]


def regimes(ds):
    """Regime code per point (dims beta, omega [, gamma]): index into REGIMES."""
    f, b = ds.forward_stable.values, ds.backward_stable.values
    known = ds.forward_converged.values & ds.backward_converged.values
    code = np.select([f & ~b, f & b, ~f & b], [0, 1, 2], 3)
    return np.where(known, code, 4)


def stability_flips(sl):
    """(omega index, beta between the two points) where the backward orbit turns from
    unstable to stable with increasing beta through a real multiplier +1, per row."""
    st = sl.backward_stable.values
    conv = sl.backward_converged.values
    sign = sl.backward_leading_multiplier_sign.values
    betas = sl.beta.values
    flips = []
    for io in range(st.shape[1]):
        for jb in range(st.shape[0] - 1):
            a, c = (jb, io), (jb + 1, io)
            if conv[a] and conv[c] and st[a] != st[c]:
                unstable = a if not st[a] else c
                if sign[unstable] == 1:
                    flips.append((io, 0.5 * (betas[jb] + betas[jb + 1])))
    return flips


def pitchfork_curves(sl, gamma, points=40):
    """The pitchfork curve beta(omega) of the backward orbit across the atlas slice ``sl``,
    continued both ways from the first (smallest beta) stability change of the median row
    that has one, within the omega range of the rows that have one.  Returns a list of
    (omega, beta) arrays in order along the curve (possibly empty)."""
    flips = stability_flips(sl)
    if not flips:
        return []
    first = {}
    for io, beta in flips:
        first.setdefault(io, beta)
    rows = sorted(first)
    io = rows[len(rows) // 2]
    omegas, betas = sl.omega.values, sl.beta.values
    w0, b0 = float(omegas[io]), float(first[io])
    # both ways to the ends of the atlas: the curve may turn (the nose of Fig. 3(a)); it
    # stops where beta leaves the atlas
    ends = (float(omegas[-1]), float(omegas[0]))
    pieces = []
    for end in ends:
        if end == w0:
            pieces.append((np.array([w0]), np.array([b0])))
            continue
        try:
            pieces.append(
                _continue(Params(b0, gamma, w0), end, points, (float(betas[0]), float(betas[-1])))
            )
        except Exception:
            pieces.append((np.array([]), np.array([])))
    (wu, bu), (wd, bd) = pieces
    w = np.concatenate([wd[::-1], wu[1:] if wd.size else wu])
    lam = np.concatenate([bd[::-1], bu[1:] if bd.size else bu])
    return [(w, lam)] if w.size > 1 else []


def _continue(params, to, points, beta_range):
    """(omega, beta) of the pitchfork curve from params (beta there a guess) to omega = to:
    the pseudo-arclength curve of swimcore.bifurcations.curves, stopped where beta leaves
    beta_range."""
    from ..bifurcations.curves import transition_curve

    c = transition_curve(
        params,
        "beta",
        "omega",
        to,
        near=params.beta,
        step_max=abs(to - params.omega) / max(4, points // 2),
        criticality=False,
        vary_range=beta_range,
    )
    return c.arrays()


def readable_log_ticks(axis):
    """A log axis labelled at 1, 2 and 5 per decade in plain numbers (0.5, 1, 2, 5, 10,
    20): the default labels only the powers of ten, one or two on an axis over 0.5-20."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(NullFormatter())


def regime_map(ds, path=None, curves=None, title=None, marks=None):
    """The figure: one panel per gamma.  ``curves``: {gamma: [(omega, beta), ...]} to use
    instead of continuing them here.  ``marks(gamma, omega_range, beta_range)``, when
    given, returns what to mark on a panel: (boxes, cuts, note), boxes a list of
    ((omega lo, hi), (beta lo, hi), label) drawn dashed, cuts a list of ((omega lo, hi),
    beta, label) drawn dotted, note a text added to the panel's title.  Writes ``path``
    (PNG/PDF) when given; returns (figure, curves)."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Rectangle

    slices = _slices(ds)
    if curves is None:
        curves = {g: pitchfork_curves(sl, g) for g, sl in slices}
    n = len(slices)
    ncols = n if n <= 3 else 2
    nrows = -(-n // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.6 * ncols, 4.6 * nrows), squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    cmap = ListedColormap(COLOURS)
    used = {}
    log_omega = "omega" in str(ds.attrs.get("log_axes", ""))
    log_beta = "beta" in str(ds.attrs.get("log_axes", ""))
    for ax, (g, sl) in zip(axes.ravel(), slices):
        code = regimes(sl)
        W, B = sl.omega.values, sl.beta.values
        ax.pcolormesh(
            W,
            B,
            code,
            cmap=cmap,
            vmin=-0.5,
            vmax=len(REGIMES) - 0.5,
            shading="nearest",
            rasterized=True,
        )
        for c in np.unique(code):
            used[int(c)] = True
        if "forward_unresolved" in sl:  # stability decided by rounding
            jj, ii = np.nonzero(sl.forward_unresolved.values | sl.backward_unresolved.values)
            if jj.size:
                ax.scatter(
                    W[ii], B[jj], marker="x", s=30, c="k", lw=1.2, zorder=4, clip_on=False
                )  # points on the frame too
                used["unresolved"] = True
        V = np.where(sl.backward_converged.values, sl.backward_V.values, np.nan)
        if np.isfinite(V).sum() > 4:
            cs = ax.contour(W, B, V, levels=8, colors="#1f3b73", linewidths=0.8, linestyles="solid")
            ax.clabel(cs, fontsize=7, fmt="%.3g")
        for i, (w, lam) in enumerate(curves.get(g) or []):
            ax.plot(w, lam, "k-", lw=1.8, label="pitchfork, continued" if i == 0 else None)
        boxes, cuts, note = (
            marks(g, (float(W[0]), float(W[-1])), (float(B[0]), float(B[-1])))
            if marks
            else ([], [], "")
        )
        for (w0, w1), (b0, b1), label in boxes:
            ax.add_patch(
                Rectangle(
                    (w0, b0),
                    w1 - w0,
                    b1 - b0,
                    fill=False,
                    ls="--",
                    lw=1.8,
                    ec="#d62728",
                    zorder=3,
                    label=f"{label}, " + rf"$\beta$ {b0:g}-{b1:g}",
                )
            )
        for w, b, label in cuts:
            ax.plot(w, [b] * 2, ":", color="#d62728", lw=1.6, label=label)
        if log_omega:
            ax.set_xscale("log")
            readable_log_ticks(ax.xaxis)
        if log_beta:
            ax.set_yscale("log")
            readable_log_ticks(ax.yaxis)
        ax.set_xlim(W[0], W[-1])
        ax.set_ylim(B[0], B[-1])
        ax.set_xlabel(r"$\omega$")
        ax.set_ylabel(r"$\beta$")
        fb = float(sl.backward_converged.mean()) * 100
        ax.set_title(
            rf"$\gamma = {g:g}$ (backward converged at {fb:.1f} %; contours: "
            r"backward $V$)" + note,
            fontsize=9,
        )
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="upper right", framealpha=0.85)
    handles = [
        Patch(facecolor=COLOURS[c], edgecolor="0.5", label=REGIMES[c])
        for c in sorted(k for k in used if k != "unresolved")
    ]
    if "unresolved" in used:
        handles.append(
            Line2D(
                [],
                [],
                marker="x",
                ls="none",
                c="k",
                label="unresolved (within 1e-8 of theta = +-pi/2)",
            )
        )
    fig.legend(
        handles=handles,
        loc="lower center",
        ncol=len(handles),
        fontsize=8,
        frameon=False,
        bbox_to_anchor=(0.5, 0.0),
    )
    fig.suptitle(title or "Stability atlas of the symmetric orbits", fontsize=11)
    fig.tight_layout(rect=(0, 0.06 / nrows, 1, 1 - 0.03 / nrows))
    if path is not None:
        fig.savefig(
            path,
            dpi=130,
            bbox_inches="tight",
            metadata={"CreationDate": None} if str(path).endswith(".pdf") else None,
        )
    return fig, curves
