"""Beyond the paper: the best stable backward and forward speed against
the field amplitude beta, with gamma and omega free, and the ratio of the two; one
reproduce step (``optimum_beyond``: the figure ``optimum`` and ``data["optimum_beyond"]``)
and its section of the report's 'Findings beyond the paper' (``optimum_section``).

The paper reads its optima off one-parameter branches (Fig. 5) and optimises 'with respect
to both b and Omega' (Sec. 1); here swimcore.optimize maximises |V| over (gamma, omega) in a
box at each beta, each optimum continued from the one before (``optimize_along``), with
and without the stability constraint (log rho <= -margin).
"""

import math

import matplotlib.pyplot as plt
import numpy as np

from ..bifurcations.optimize import optimize_along
from . import figures as F
from .claims.rules import record_choice as _choice
from .claims.rules import threshold

#: the box of the free parameters: gamma from near 0 to Fig. 2's 1, omega from below every
#: optimum of Fig. 5 to 20 (docs/optimize.md's box)
BOUNDS = {"gamma": (0.005, 1.0), "omega": (0.7, 20.0)}
#: the beta range traced: the atlas's
BETA = (0.5, 6.0)


def _trace(branch, stable, betas):
    res, changes = optimize_along(
        "beta",
        betas,
        "speed",
        over=tuple(BOUNDS),
        bounds=tuple(BOUNDS.values()),
        branch=branch,
        stable=stable,
        margin=threshold("stability_margin"),
        check_boundary=False,
    )
    fin = lambda v: float(v) if v is not None and math.isfinite(v) else math.nan  # noqa: E731
    return {
        "V": [fin(r.value) if r.converged else math.nan for r in res],
        "gamma": [fin(r.params["gamma"]) for r in res],
        "omega": [fin(r.params["omega"]) for r in res],
        "active": [list(r.active) for r in res],
        "converged": [bool(r.converged) for r in res],
        "stability_changes": changes,
    }


def optimum_beyond(out, cfg, data):
    """The reproduce step: the four traces (backward and forward, constrained and not) at
    ``cfg["optimum_points"]`` values of beta, the figure, and the data."""
    betas = np.linspace(*BETA, cfg["optimum_points"]).tolist()
    res = {"beta": betas, "bounds": {k: list(v) for k, v in BOUNDS.items()}}
    for branch in ("backward", "forward"):
        res[branch] = _trace(branch, True, betas)
        res[f"{branch}_unconstrained"] = _trace(branch, False, betas)
    with np.errstate(invalid="ignore", divide="ignore"):
        for key, suffix in (("ratio_stable", ""), ("ratio_unconstrained", "_unconstrained")):
            res[key] = (
                np.array(res["backward" + suffix]["V"]) / np.array(res["forward" + suffix]["V"])
            ).tolist()
    F.save(_figure(res), out, "optimum")
    data["optimum_beyond"] = res
    _choice(
        data,
        "beyond the paper: best speed against beta",
        f"beta from {BETA[0]:g} to {BETA[1]:g}, {len(betas)} values; gamma in "
        f"{list(BOUNDS['gamma'])}, omega in {list(BOUNDS['omega'])} free; stable: log rho "
        "<= -1e-6 (the claims' stability margin)",
        "the atlas's beta range; the box of docs/optimize.md (gamma from near 0 to "
        "Fig. 2's 1, omega from below every optimum of Fig. 5 to 20); the quick run traces "
        "fewer beta",
    )


def _figure(res):
    b = np.array(res["beta"])
    fig, (ax, axr, axp) = plt.subplots(1, 3, figsize=(13.5, 3.9))
    for key, colour, label in (("backward", F.BLUE, "backward"), ("forward", F.RED, "forward")):
        ax.plot(
            b,
            res[key]["V"],
            "-o",
            color=colour,
            ms=4,
            lw=1.8,
            label=f"{label}, stable (constrained)",
        )
        ax.plot(
            b,
            res[f"{key}_unconstrained"]["V"],
            "--s",
            color=colour,
            ms=4,
            lw=1.2,
            mfc="none",
            label=f"{label}, unconstrained",
        )
    on = np.array(["stability" in a for a in res["backward"]["active"]])
    ax.plot(
        b[on], np.array(res["backward"]["V"])[on], "k*", ms=8, label="on the stability boundary"
    )
    ax.set_title("(a) the best speed", fontsize=9)
    ax.set_xlabel(r"$\beta$")
    ax.set_ylabel(r"best $|V|$ [$l/t_k$]")
    ax.legend(fontsize=7, loc="upper left")
    axr.plot(b, res["ratio_stable"], "-o", color="k", ms=4, label="best stable")
    axr.plot(
        b, res["ratio_unconstrained"], "--s", color="0.45", ms=4, mfc="none", label="unconstrained"
    )
    axr.axhline(1.0, color="0.7", lw=0.8)
    axr.set_title("(b) backward over forward", fontsize=9)
    axr.set_xlabel(r"$\beta$")
    axr.set_ylabel(r"backward / forward best $|V|$")
    axr.legend(fontsize=7)
    for key, colour, ls in (
        ("backward", F.BLUE, "-"),
        ("forward", F.RED, "-"),
        ("backward_unconstrained", F.BLUE, "--"),
    ):
        axp.plot(
            b,
            res[key]["gamma"],
            ls,
            color=colour,
            lw=1.5,
            label=rf"$\gamma^*$ {key.replace('_', ', ')}",
        )
    axp.set_title("(c) where: the optimum's gamma and omega", fontsize=9)
    axp.set_xlabel(r"$\beta$")
    axp.set_ylabel(r"$\gamma^*$")
    axp.set_yscale("log")
    axw = axp.twinx()
    for key, colour in (("backward", F.BLUE), ("forward", F.RED)):
        axw.plot(
            b, res[key]["omega"], ":", color=colour, lw=1.5, label=rf"$\omega^*$ {key}, stable"
        )
    axw.set_ylabel(r"$\omega^*$ (dotted)")
    h1, l1 = axp.get_legend_handles_labels()
    h2, l2 = axw.get_legend_handles_labels()
    axp.legend(h1 + h2, l1 + l2, fontsize=6.5, loc="center right")
    g, w = res["bounds"]["gamma"], res["bounds"]["omega"]
    fig.suptitle(
        f"Beyond the paper: the fastest gait at each field amplitude, "
        f"$\\gamma\\in[{g[0]:g}, {g[1]:g}]$, $\\omega\\in[{w[0]:g}, {w[1]:g}]$ free "
        "(swimcore.optimize)",
        fontsize=10,
    )
    for a in (ax, axr, axp):
        a.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def optimum_section(data):
    """(title, markdown) of the report: the table of the traces and what they show."""
    r = data["optimum_beyond"]
    rows = [
        "| beta | backward stable \\|V\\| | gamma | omega | active | backward unconstrained "
        "\\|V\\| | forward stable \\|V\\| | ratio stable | ratio unconstrained |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for i, b in enumerate(r["beta"]):
        bk = r["backward"]
        rows.append(
            f"| {b:.4g} | {bk['V'][i]:.6g} | {bk['gamma'][i]:.5g} | "
            f"{bk['omega'][i]:.5g} | {', '.join(bk['active'][i]) or '-'} | "
            f"{r['backward_unconstrained']['V'][i]:.6g} | {r['forward']['V'][i]:.6g} | "
            f"{r['ratio_stable'][i]:.4f} | {r['ratio_unconstrained'][i]:.4f} |"
        )
    ch = "; ".join(
        f"{c['stability']} between beta = {c['between'][0]:.3g} and {c['between'][1]:.3g}"
        for c in r["backward"]["stability_changes"]
    )
    rs = np.array(r["ratio_stable"], float)
    text = (
        f"`optimum.png`: the best backward and forward |V| at each beta with gamma in "
        f"{r['bounds']['gamma']} and omega in {r['bounds']['omega']} free "
        "(swimcore.optimize_along, each optimum continued from the one before), stable "
        "(log rho <= -1e-6) and unconstrained, and their ratio. The best stable backward "
        f"gait is faster than the best stable forward one by {100 * (np.nanmin(rs) - 1):.1f} "
        f"to {100 * (np.nanmax(rs) - 1):.1f} % over the traced beta; the stability "
        "constraint " + (f"changes: {ch}" if ch else "does not change") + " along beta "
        "(active: the optimum is on the stability boundary, gamma = gamma_c)."
    )
    return "The fastest stable gait against the field amplitude", text + "\n\n" + "\n".join(rows)
