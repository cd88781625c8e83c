"""The claims on Fig. 2, the statics and the stability of the symmetric and asymmetric
orbits (Sec. 3.1, Fig. 2-4).
"""

import math

import numpy as np

from ...bifurcations.normal_form import criticality as nf_criticality
from .rules import (
    _boundary,
    _distinct,
    _nanmax,
    _nanmin,
    _pct,
    _stability,
    _where,
    claim,
    graded,
    graded_counts,
    intervals,
    threshold,
)


@claim(
    "fig2a_stability",
    "Sec. 3.1, Fig. 2(a) caption",
    "In (a), omega = 2.5, gamma = 1, beta = 1.1: red solid forward stable solution; blue "
    "dashed unstable backward solution.",
    "spectral radius < 1 (forward) and > 1 (backward) beyond the stability margin "
    "(paper: |lambda_i| < 1; convention 'stability_margin')",
    "the two orbits at the printed parameters",
)
def _fig2a(data):
    a = data["fig2"]["a"]
    h1, d1 = _stability(a["forward"]["spectral_radius"], True)
    h2, d2 = _stability(a["backward"]["spectral_radius"], False)
    return graded([h1[0], h2[0]], [d1[0], d2[0]]), (
        f"rho forward {a['forward']['spectral_radius']:.6g}, backward "
        f"{a['backward']['spectral_radius']:.6g}"
    )


@claim(
    "fig2b_stability",
    "Sec. 3.1, Fig. 2(b) caption; abstract ('multiplicity of periodic solutions')",
    "In (b), omega = 10, gamma = 1, beta = 10: stable solutions around (0, 0) and (pi, 0), "
    "and purple dashed asymmetric unstable periodic solutions.",
    "forward and backward rho < 1, each asymmetric orbit rho > 1, beyond the stability "
    "margin; at least two asymmetric orbits (convention 'stability_margin')",
    "the four orbits at the printed parameters",
)
def _fig2b(data):
    b = data["fig2"]["b"]
    asym = b["asymmetric"]
    hs, ds = zip(
        *[_stability(b[k]["spectral_radius"], True) for k in ("forward", "backward")],
        *[_stability(o["spectral_radius"], False) for o in asym],
    )
    holds = [h[0] for h in hs] + [len(asym) >= 2]
    decided = [d[0] for d in ds] + [True]
    return graded(holds, decided), (
        f"rho forward {b['forward']['spectral_radius']:.6g}, backward "
        f"{b['backward']['spectral_radius']:.6g}; {len(asym)} asymmetric orbits, rho "
        + ", ".join(f"{o['spectral_radius']:.6g}" for o in asym)
    )


@claim(
    "symmetric_means",
    "Sec. 3.1, Fig. 2",
    "Co-existing symmetric periodic solutions with mean values (theta_mean, phi_mean) = "
    "(0, 0) and (pi, 0) are observed, representing forward and backward motion.",
    "|theta_mean - 0 or pi| and |phi_mean| within 1e-8 (convention 'equal') for orbits "
    "found by F(z) = z, without the symmetry imposed",
    "the forward and backward orbits of Fig. 2(a) and 2(b), Newton from 0.05 away",
)
def _means(data):
    s = data["symmetric_means"]
    e = np.maximum(np.array(s["theta_mean_error"]), np.abs(np.array(s["phi_mean"])))
    ok = e <= threshold("equal")
    return graded(ok, s["converged"]), "; ".join(
        f"{lab}: {x:.2g}" for lab, x in zip(s["labels"], e)
    ) + " (largest |mean error|)"


@claim(
    "fig2c_basins",
    "Sec. 3.1, Fig. 2(c)",
    "Each of the two stable periodic solutions has its own basin of attraction; initial "
    "conditions converge to either the forward (red) or backward (blue) solution.",
    "each basin >= 1 % of the grid, at most 1 % of the grid elsewhere (convention 'visible_basin')",
    "the basin grid of Fig. 2(c) (window and grid in the choices)",
)
def _fig2c(data):
    fr = data["basins"]["fractions"]
    t = threshold("visible_basin")
    rest = sum(v for k, v in fr.items() if k not in ("forward", "backward"))
    holds = [fr["forward"] >= t, fr["backward"] >= t, rest <= t]
    return graded(holds), (
        f"forward {_pct(fr['forward'])}, backward {_pct(fr['backward'])}, "
        f"neither {_pct(rest)}; saddles' stable manifolds on the basin "
        f"boundary: {_manifold(data)}"
    )


def _manifold(data):
    f = data["basins"].get("manifold_on_boundary_fraction")
    return "not computed" if f is None else _pct(f)


@claim(
    "static_instability",
    "Sec. 1",
    "The swimmer's orientation theta = pi is statically unstable (for b = 0, c > 0).",
    "at beta = 0 the equilibrium (pi, 0) of Eq. 4 has an eigenvalue with positive real "
    "part, and (0, 0) has none (the statement itself: 'unstable')",
    "gamma over the grid in the choices (beta = 0)",
)
def _static(data):
    s = data["static"]
    g = np.array(s["gamma"])
    back = np.array(s["backward_max_real"])
    fwd = np.array(s["forward_max_real"])
    holds = (back > 0) & (fwd < 0)
    return graded(holds), (
        f"{intervals(g, holds, 'gamma')}; max Re lambda at (pi, 0): "
        f"{back.min():.4g} .. {back.max():.4g}, at (0, 0): "
        f"{fwd.min():.4g} .. {fwd.max():.4g}"
    )


@claim(
    "forward_always_stable",
    "Sec. 3.1; Sec. 4",
    "Unlike the forward motion which is always stable ... In the forward direction, the "
    "motion is always stable.",
    "forward rho < 1 beyond the stability margin at every point (convention 'stability_margin')",
    "the stability atlas (gamma = 0, 0.06, 0.1, 1; beta in [0.5, 6], omega in [0.5, 20]) "
    "and every forward branch of Fig. 4 and 5",
)
def _forward(data):
    a = data["atlas"]["forward_radius"]
    branch_rho = np.array(data["forward_branch_radii"], float)
    h, d = _stability(branch_rho, True)
    holds = a["stable"] + int(h.sum())
    fails = a["unstable"] + int((d & ~h).sum())
    undecided = a["undecided"] + int((~d).sum())
    return graded_counts(holds, fails, undecided), (
        f"{a['n'] + len(h)} orbits: {holds} stable, {fails} unstable, {undecided} within the "
        f"margin or not converged ({a['unconverged']} atlas points without a converged "
        f"orbit); largest rho {a['max']:.6g} in the atlas (at {a['worst']}), "
        f"{_nanmax(branch_rho):.6g} on the branches"
    )


def _pitchforks(data):
    """Every pitchfork the run computed, with its criticality and the method that decided
    it: on the Fig. 3 boundaries (the normal form, else the flow beside the transition)
    and in the Fig. 4 windows (the normal form, else the side of the asymmetric branches,
    switch_branches)."""
    rows = []
    for tag in "ab":
        b, _ = _boundary(data, tag)
        for w, v, c, e, crit, how in zip(
            b["omega"],
            b["value"],
            b["criticality_coefficient"],
            b["criticality_error"],
            b["criticality"],
            b["criticality_method"],
        ):
            rows.append((f"3({tag})", w, v, c, e, crit, how))
    for tag, f in data["fig4"].items():
        for p in f["pitchfork_list"]:
            c, e = p["coefficient"], p["coefficient_error"]
            nf = nf_criticality(c, e)
            how = "normal form" if nf != "undecided" else "asymmetric branches"
            crit = nf if nf != "undecided" else p["criticality"]
            rows.append((f"4({tag})", p["value"], p["value"], c, e, crit, how))
    return rows


@claim(
    "subcritical_pitchfork",
    "Sec. 3.1; Fig. 4 caption; Sec. 4; abstract",
    "In the backward direction the swimmer shows stability transition with subcritical "
    "pitchfork bifurcation, upon varying a single parameter out of beta, gamma, omega.",
    "the criticality subcritical at every transition point: decided by the normal-form "
    "coefficient c < 0 where |c| exceeds twice its error estimate (normal_form.DECIDED; "
    "c's error: the difference at two successive finite-difference steps), else by a "
    "second method (Fig. 3: the flow beside the transition, "
    "normal_form.simulated_criticality; Fig. 4: the side of the asymmetric branches), "
    "else undecided",
    "every point of the continued Fig. 3 boundaries in the plot windows (both sides of "
    "the nose) and every pitchfork in the Fig. 4 windows",
    reading="the transitions the paper computes, Fig. 3's boundaries and Fig. 4's "
    "pitchforks, each of which the sentence calls subcritical; a normal-form "
    "coefficient within twice its error of 0 decides nothing, so there the criticality "
    "is the second method's",
)
def _subcritical(data):
    rows = _pitchforks(data)
    crit = [r[5] for r in rows]
    decided = np.array([x in ("subcritical", "supercritical") for x in crit], bool)
    holds = np.array([x == "subcritical" for x in crit], bool)
    sup = [(r[0], r[1], r[2]) for r, x in zip(rows, crit) if x == "supercritical"]
    und = [(r[0], r[1], r[2]) for r, d in zip(rows, decided) if not d]
    second = sum(1 for r, d in zip(rows, decided) if d and r[6] != "normal form")
    return graded(holds, decided), (
        f"{int(holds.sum())} of {len(rows)} transition points subcritical ({_beyond(data)}), "
        f"{second} of them by the second method (the normal form within twice its error of "
        f"0), {len(sup)} supercritical{_where(sup)}, {len(und)} undetermined{_where(und)}"
    )


def _beyond(data):
    """What the Fig. 3 boundaries hold beyond their plot windows (not counted)."""
    out = []
    for tag in "ab":
        b = data["fig3"][tag]["boundary"]
        inside, _ = _boundary(data, tag)
        n = len(b["omega"]) - len(inside["omega"])
        if n:
            keep = ~np.isin(np.array(b["omega"], float), inside["omega"])
            sub = int((np.array(b["criticality"]) == "subcritical")[keep].sum())
            out.append(
                f"Fig. 3({tag}): {n} points beyond the plot window, not counted, "
                f"{sub} of them decided subcritical"
            )
    return "; ".join(out) or "no point beyond the Fig. 3 plot windows"


@claim(
    "asymmetric_unstable",
    "Sec. 3.1; Fig. 2(b), Fig. 4 captions",
    "A pair of asymmetric branches of unstable periodic solutions begins to evolve.",
    "rho > 1 beyond the stability margin at every point of every asymmetric branch (the "
    "pitchfork end points, where rho = 1, excluded)",
    "every asymmetric branch of the Fig. 4 windows and the asymmetric orbits of Fig. 2(b)",
)
def _asym_unstable(data):
    rho = []
    for f in data["fig4"].values():
        for br in _distinct(f["asymmetric"]):
            rho += list(br["spectral_radius"])[1:-1]
    rho += [o["spectral_radius"] for o in data["fig2"]["b"]["asymmetric"]]
    h, d = _stability(rho, False)
    r = np.array([math.nan if x is None else x for x in rho], float)
    return graded(h, d), (
        f"{int(h.sum())} of {len(h)} asymmetric orbits unstable; smallest rho {_nanmin(r):.6g}"
    )


@claim(
    "pitchfork_multiplier",
    "Fig. 4(d)-(f) caption; Sec. 3.1",
    "In (d), (e), (f), the maximal eigenvalue max |lambda| with variation of parameters is "
    "shown, where crossing |lambda| = 1 indicates stability transition ... we captured "
    "subcritical pitchfork bifurcation at this stability transition.",
    "on both sides of each pitchfork (the varied parameter times 1 -+ 1e-3) the multiplier "
    "of largest modulus is real (|Im| <= 1e-8, convention 'equal') and positive, below 1 "
    "on one side and above on the other: it crosses at +1, as a pitchfork of the period "
    "map must (a flip crosses at -1, a torus as a complex pair)",
    "every pitchfork of the backward orbit in the Fig. 4 windows",
    reading="a stability transition that is a pitchfork says which way |lambda| crosses 1: "
    "through +1; the panels plot only |lambda|, so the sign is decided on the "
    "multipliers themselves",
)
def _pitchfork_multiplier(data):
    rows = data["pitchfork_multipliers"]
    holds, out = [], []
    for r in rows:
        lam = [complex(*m) for m in r["leading"]]
        real = all(abs(m.imag) <= threshold("equal") and m.real > 0 for m in lam)
        crosses = (abs(lam[0]) - 1) * (abs(lam[1]) - 1) < 0
        holds.append(real and crosses)
        out.append(
            f"{r['figure']} at {r['value']:.6g}: "
            + " / ".join(f"{m.real:.6f}{m.imag:+.1e}i" for m in lam)
        )
    return graded(holds), "; ".join(out)
