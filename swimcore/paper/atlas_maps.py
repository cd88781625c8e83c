"""The paper's regime maps: the stability atlas at the gammas of Fig. 3 and 4 over Fig. 3's
window, with the marks of Fig. 3 (the zoom window of (a), its whole window where that does
not hold the panel, the cut of (b)) on the library's regime map."""

import numpy as np

from ..maps.atlas_plot import regime_map
from .claims.rules import record_choice as _choice
from .windows import PAPER_GAMMAS, fig3_windows, fig3a_marks


def fig3_marks(gamma, omega, beta):
    """What a regime-map panel at ``gamma`` spanning ``omega``, ``beta`` shows of Fig. 3
    (``regime_map``'s ``marks``): Fig. 3(a)'s boxes in its plane gamma = 0.1, Fig. 3(b)'s
    cut beta = 1 where the panel's gamma is in its range, and a note on the title."""
    fig3a, fig3b = fig3_windows()
    in_fig3a = abs(gamma - fig3a["gamma"]) < 1e-12
    boxes = fig3a_marks(fig3a, omega, beta) if in_fig3a else []
    holds = in_fig3a and (
        fig3a["omega"][0] <= omega[0]
        and omega[1] <= fig3a["omega"][1]
        and fig3a["beta"][0] <= beta[0]
        and beta[1] <= fig3a["beta"][1]
    )
    cuts = (
        [(fig3b["omega"], fig3b["beta"], r"Fig. 3(b) cut, $\beta = 1$")]
        if fig3b["gamma"][0] <= gamma <= fig3b["gamma"][1]
        else []
    )
    note = ("\nthe plane of Fig. 3(a)" if in_fig3a else "") + (
        "; its window holds this whole panel" if holds else ""
    )
    return boxes, cuts, note


def paper_regime_maps(out_dir, grid=(100, 100), workers=None, progress=False):
    """The atlas at gamma = 0, 0.06, 0.1, 1 over beta in [0.5, 6], omega in [0.5, 20] and
    its regime map, as ``atlas.nc``, ``atlas.png`` and ``atlas.pdf`` in out_dir (for
    ``reproduce``, on a ``grid`` of (beta, omega) points).  Returns a summary dict."""
    from pathlib import Path

    import matplotlib.pyplot as plt  # (after atlas_plot, which sets the Agg backend)

    from ..maps.atlas import atlas

    out_dir = Path(out_dir)
    grid = tuple(grid)
    # omega log-spaced and on a log axis, as Fig. 3 (the window spans a factor 40)
    ds = atlas(
        PAPER_GAMMAS,
        beta=(0.5, 6.0),
        omega=(0.5, 20.0),
        grid=grid,
        log=("omega",),
        out=out_dir / "atlas.nc",
        workers=workers,
        progress=progress,
    )
    fig, curves = regime_map(
        ds,
        out_dir / "atlas.png",
        marks=fig3_marks,
        title=f"Stability atlas, {grid[0]} x {grid[1]} (beta, omega) per gamma",
    )
    fig.savefig(
        out_dir / "atlas.pdf", dpi=130, bbox_inches="tight", metadata={"CreationDate": None}
    )
    plt.close(fig)
    from .figures import save

    save(log_rho_map(ds, curves), out_dir, "atlas_rho")
    return {
        "grid": list(grid),
        "gammas": list(PAPER_GAMMAS),
        "seconds": ds.attrs["seconds"],
        "forward_converged_fraction": ds.attrs["forward_converged_fraction"],
        "backward_converged_fraction": ds.attrs["backward_converged_fraction"],
        "curves": {str(g): [[w.tolist(), b.tolist()] for w, b in c] for g, c in curves.items()},
    }


def log_rho_map(ds, curves):
    """The atlas's backward orbit on a continuous scale: ln rho (rho its spectral radius) per
    gamma, diverging about ln rho = 0 (blue stable, red unstable), symmetric-logarithmic
    (linear within |ln rho| <= 0.05, logarithmic beyond, up to the largest |ln rho| drawn:
    the stable values, of order 0.1 - 1, and the unstable ones, up to ~100, both show),
    omega on a log axis, the continued pitchfork curves (ln rho = 0) in black; points
    without a converged orbit grey."""
    import matplotlib.pyplot as plt
    from matplotlib.colors import SymLogNorm

    from .figures import _log_axis

    gammas = [float(g) for g in ds.gamma.values]
    lr = ds["backward_log_spectral_radius"].where(ds["backward_converged"])
    top = float(np.nanmax(np.abs(lr.values))) if np.isfinite(lr.values).any() else 1.0
    norm = SymLogNorm(linthresh=0.05, vmin=-top, vmax=top, base=10)
    ncols = 2 if len(gammas) > 3 else len(gammas)
    nrows = -(-len(gammas) // ncols)
    fig, axes = plt.subplots(
        nrows, ncols, figsize=(5.4 * ncols, 4.3 * nrows), squeeze=False, layout="constrained"
    )
    for ax in axes.ravel()[len(gammas) :]:
        ax.set_visible(False)
    for ax, g in zip(axes.ravel(), gammas):
        sl = lr.sel(gamma=g)
        ax.set_facecolor("#bdbdbd")
        mesh = ax.pcolormesh(
            sl.omega.values,
            sl.beta.values,
            sl.values,
            cmap="RdBu_r",
            norm=norm,
            shading="nearest",
            rasterized=True,
        )
        for i, (w, b) in enumerate(curves.get(g) or []):
            ax.plot(
                w,
                b,
                "k-",
                lw=1.4,
                label=r"pitchfork, continued ($\ln\rho = 0$)" if i == 0 else None,
            )
        _log_axis(ax.xaxis, [float(sl.omega[0]), float(sl.omega[-1])])
        ax.set_xlim(float(sl.omega[0]), float(sl.omega[-1]))
        ax.set_ylim(float(sl.beta[0]), float(sl.beta[-1]))
        ax.set_xlabel(r"$\omega$")
        ax.set_ylabel(r"$\beta$")
        ax.set_title(rf"$\gamma = {g:g}$: backward orbit", fontsize=9)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="upper right", framealpha=0.85)
    fig.colorbar(
        mesh,
        ax=axes.ravel().tolist(),
        shrink=0.8,
        label=r"$\ln\rho$ of the backward orbit (grey: not converged)",
    )
    fig.suptitle(r"Stability atlas, continuous: $\ln\rho$ of the backward orbit", fontsize=11)
    return fig


def atlas_maps(out, cfg, data):
    """The reproduction's step: the stability atlas and its regime map (PAPER_GAMMAS)."""
    summary = paper_regime_maps(out, grid=cfg["atlas_grid"])
    data["atlas"] = {k: v for k, v in summary.items() if k != "curves"}
    _choice(
        data,
        "atlas: axes and scales",
        "omega log-spaced and on a log axis; beside the regime classes (atlas.png), the "
        "backward orbit's ln rho on a continuous diverging colour scale about 0 "
        "(atlas_rho.png)",
        "Fig. 3 draws omega on a log axis (the window spans a factor 40); two colour "
        "classes say where the orbit is stable, the scale how far from the transition",
    )
    _choice(
        data,
        "atlas: Fig. 3 marks",
        "at gamma = 0.1 the box of Fig. 3(a)'s zoom window (beta 0.85 to 1.9, the lower "
        "boundary and the nose); Fig. 3(a)'s whole window is not boxed; the Fig. 3(b) cut "
        "(beta = 1) dotted at each gamma in its range",
        "Fig. 3(a)'s window (omega 0.4 to 20, beta 0.5 to 6) holds the whole atlas "
        "(omega 0.5 to 20, beta 0.5 to 6): its box would be the frame, so the panel's "
        "title says it instead",
    )
