"""The figure steps of ``reproduce``: what Fig. 2(c), 3, 4 and 5 draw and the data
they give the claims, each checked against something computed another way (find_orbit
on either side of a shaded boundary, the forward integrator on the backward-grown
manifolds, a shifted manifold on the basin grid, the legends against the drawn lines)."""

import math

import matplotlib.colors as mcolors
import numpy as np
import pytest
from matplotlib.lines import Line2D
from matplotlib.path import Path

from swimcore import Params, find_orbit, flow_map
from swimcore.maps import manifolds
from swimcore.maps.basins import basins
from swimcore.paper import fig2 as reproduce_fig2
from swimcore.paper import figures as F
from swimcore.paper import reproduce

FIG2B = Params(10.0, 1.0, 10.0)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """The four figure steps at the quick settings; the figures kept, not written."""
    figs, data = {}, {"choices": []}
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(F, "save", lambda fig, out, name: figs.__setitem__(name, fig))
        out = tmp_path_factory.mktemp("figs")
        for step in (reproduce.fig2, reproduce.fig3, reproduce.fig4, reproduce.fig5):
            step(out, reproduce.SETTINGS["quick"], data)
    return figs, data


def test_every_choice_has_a_reason(run):
    _, data = run
    items = [c["item"] for c in data["choices"]]
    assert all(c["choice"] and c["reason"] for c in data["choices"])
    for needed in (
        "Fig. 2(c) window and grid",
        "Fig. 3(a) window",
        "Fig. 3(b) window",
        "Fig. 4(c) window",
        "Fig. 5(a) parameters",
        "manifold_on_boundary_fraction",
    ):
        assert needed in items


# Fig. 2(c)


def test_saddles_are_the_asymmetric_orbits_of_fig2b(run):
    _, data = run
    saddles = data["fig2"]["saddles"]
    asym = data["fig2"]["b"]["asymmetric"]
    assert len(saddles) == 2 == len(asym)
    for s in saddles:
        assert any(
            abs(math.remainder(s["z0"][0] - a["z0"][0], 2 * math.pi)) < 1e-6
            and abs(s["z0"][1] - a["z0"][1]) < 1e-6
            for a in asym
        )
        assert not s["stable"] and s["spectral_radius"] > 1


def test_manifold_is_the_basin_boundary(run):
    _, data = run
    b = data["basins"]
    assert b["window"]["phi"] == [-math.pi, math.pi]
    assert b["window"]["theta"] == pytest.approx(list(reproduce_fig2.BASIN_THETA))
    assert b["backward_on_theta_edges"] == 0
    assert b["manifold_on_boundary_fraction"] > 0.95
    assert b["boundary_near_manifold_fraction"] > 0.95


def test_fig2c_window_holds_the_backward_basin_whole():
    """Fig. 2(c)'s theta window (2 pi wide) has no backward-basin point on its theta edges;
    on [-pi, pi] the basin is split across both (the defect it replaces)."""
    for rng, split in ((reproduce_fig2.BASIN_THETA, False), ((-math.pi, math.pi), True)):
        bas = basins(FIG2B, 24, theta_range=rng, progress=False)
        k = bas.attractor_names.index("backward")
        on_edges = np.asarray(bas.labels)[:, [0, -1]] == k
        assert on_edges.all(axis=0).tolist() != [True, True]
        assert bool(on_edges[:, 0].any() and on_edges[:, -1].any()) is split
        assert rng[1] - rng[0] == pytest.approx(2 * math.pi)


def test_manifold_measure_can_tell():
    """Shifted off the boundary, the same curves are not on it: the measure discriminates."""
    bas = basins(FIG2B, 48, progress=False)
    saddle = next(
        o for o in manifolds.fixed_points(FIG2B, guesses=(16, 12)) if manifolds.is_saddle(o)
    )
    pts = np.vstack([p for p, _ in manifolds.stable_manifold(FIG2B, saddle, 0.13)])
    assert manifolds.manifold_on_boundary_fraction(bas, pts) > 0.95
    shifted = pts + np.array([0.8, 0.0])
    assert manifolds.manifold_on_boundary_fraction(bas, shifted) < 0.5


def test_manifold_points_go_to_the_saddle_forward():
    """Grown backwards with scipy, checked forwards with swimcore's integrator: two periods
    bring every point of W^s (however far out) to the saddle."""
    saddle = next(
        o for o in manifolds.fixed_points(FIG2B, guesses=(16, 12)) if manifolds.is_saddle(o)
    )
    sides = manifolds.stable_manifold(FIG2B, saddle, 0.13)
    assert all("left the window" in stop for _, stop in sides)
    for pts, _ in sides:
        assert np.ptp(pts[:, 1]) > 1.0  # reaches across the window
        for z in pts[:: max(1, len(pts) // 8)]:
            for _ in range(2):
                z = flow_map(FIG2B, z, FIG2B.period, rtol=1e-12, atol=1e-14).z
            d = math.hypot(math.remainder(z[0] - saddle.z0[0], 2 * math.pi), z[1] - saddle.z0[1])
            assert d < 1e-3


def test_fig2c_has_a_key_and_states_its_grid(run):
    figs, data = run
    ax = figs["fig2c"].axes[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "basin of the forward orbit" in labels and "basin of the backward orbit" in labels
    assert any("manifold" in t for t in labels) and any("saddle" in t for t in labels)
    g = data["basins"]["grid"][0]
    assert f"{g} $\\times$ {g} grid" in ax.get_title()


# Fig. 3


def _nose_beta(omega_nose, gamma=0.1):
    """beta at the nose of Fig. 3(a)'s pitchfork curve by a second method: at three omegas
    just above the nose the two roots of the backward orbit's ln rho in beta (Brent on
    find_orbit), their midpoints extrapolated to the nose's omega (quadratic in omega).
    At a turning point in omega beta is ill-conditioned along the curve (omega - omega_n
    ~ (beta - beta_n)^2): the curve's tangent from forward differences had put it 3.3e-5
    off (1.6093922; the extrapolated differences: 6e-9 from this)."""
    from scipy.optimize import brentq

    def log_rho(beta, omega):
        return find_orbit(Params(beta, gamma, omega), "backward").log_spectral_radius

    omegas = omega_nose + np.array([5e-4, 1.5e-3, 2.5e-3])
    mids = [
        0.5
        * (
            brentq(log_rho, 1.35, 1.6, args=(w,), xtol=1e-12)
            + brentq(log_rho, 1.62, 1.9, args=(w,), xtol=1e-12)
        )
        for w in omegas
    ]
    return float(np.polyval(np.polyfit(omegas, mids, 2), omega_nose))


def test_fig3a_boundary_passes_through_the_nose(run):
    _, data = run
    f = data["fig3"]["a"]
    nose = [t for t in f["turning_points"] if t["in"] == "omega"]
    assert len(nose) == 1
    assert nose[0]["omega"] == pytest.approx(0.72753, abs=2e-5)
    assert nose[0]["value"] == pytest.approx(_nose_beta(nose[0]["omega"]), abs=2e-6)
    b = f["boundary"]
    n = len(b["omega"])
    assert all(
        len(b[k]) == n
        for k in (
            "value",
            "asymptotic",
            "hb",
            "asymptotic_messages",
            "hb_messages",
            "part",
            "criticality_coefficient",
            "criticality_error",
            "criticality",
            "criticality_method",
        )
    )
    upper = [v for v, p in zip(b["value"], b["part"]) if p == "upper"]
    assert upper and max(upper) > f["plot_window"]["value"][1]  # to the window's top
    assert min(b["omega"]) == pytest.approx(nose[0]["omega"], abs=0.01)
    # the closed forms: a value, or nan with the reason
    for key in ("asymptotic", "hb"):
        for v, msg, st in zip(b[key], b[f"{key}_messages"], f["boundary_status"][key]):
            assert math.isfinite(v) == (st == "converged"), (v, msg, st)


@pytest.mark.parametrize("tag", ["a", "b"])
def test_fig3_criticality_is_the_normal_forms_only_where_it_decides(run, tag):
    """Each boundary point's criticality: the normal form's where |c| > 2 errors, else the
    flow's beside the transition (both subcritical along the paper's boundaries)."""
    from swimcore.bifurcations.normal_form import criticality

    b = run[1]["fig3"][tag]["boundary"]
    for c, e, crit, how in zip(
        b["criticality_coefficient"],
        b["criticality_error"],
        b["criticality"],
        b["criticality_method"],
    ):
        nf = criticality(c, e)
        assert how == ("normal form" if nf != "undecided" else "simulation")
        assert crit == "subcritical" and nf in ("subcritical", "undecided")


def test_fig3b_has_no_nose_in_its_window(run):
    _, data = run
    f = data["fig3"]["b"]
    assert not [t for t in f["turning_points"] if t["in"] == "omega"]
    assert set(f["boundary"]["part"]) == {"lower"}
    assert min(f["boundary"]["omega"]) == pytest.approx(f["plot_window"]["omega"][0])


@pytest.mark.parametrize(
    "tag, probes",
    [
        ("a", [(5.0, 3.0), (3.0, 1.5), (15.0, 5.0), (0.6, 1.2), (1.0, 5.0), (10.0, 0.8)]),
        ("b", [(5.0, 0.05), (1.0, 0.05), (5.0, 0.12), (0.5, 0.08), (15.0, 0.06)]),
    ],
)
def test_fig3_shading_is_the_stable_region(run, tag, probes):
    """The shaded polygon against find_orbit at points away from the boundary."""
    _, data = run
    f = data["fig3"][tag]
    b = f["boundary"]
    poly = F.stable_polygon(
        np.array(b["omega"]), np.array(b["value"]), f["stable_side"], f["plot_window"]
    )
    inside_count = 0
    for omega, value in probes:
        p = Params(**{**f["fixed"], "omega": omega, f["vary"]: value})
        o = find_orbit(p, "backward")
        assert o.converged
        inside = Path(poly).contains_point((omega, value))
        inside_count += inside
        assert inside == o.stable, (omega, value, o.spectral_radius)
    assert 0 < inside_count < len(probes)


# Fig. 4


def test_fig4b_first_harmonic_curve_reaches_the_window_end(run):
    _, data = run
    f = data["fig4"]["b"]
    assert min(f["hb_asymmetric"]["values"]) == pytest.approx(f["window"][0])
    assert "end of the parameter range reached at gamma = 0.02" in f["hb_stop"]
    assert max(np.abs(f["hb_asymmetric"]["a0"])) > 1.0


def test_fig4c_both_pitchforks_subcritical(run):
    _, data = run
    f = data["fig4"]["c"]
    assert f["window"][0] <= 0.4
    values = [p["value"] for p in f["pitchfork_list"]]
    assert values == pytest.approx([0.578624, 12.425144], abs=1e-5)
    for p in f["pitchfork_list"]:
        assert p["criticality"] == "subcritical" == p["normal_form_criticality"]
        assert p["coefficient"] < -p["coefficient_error"] < 0
    # one pair joins the two pitchforks: the pair from the second is marked a duplicate
    dups = [a for a in f["asymmetric"] if a["duplicate_of"]]
    assert len(dups) == 2 and len(f["asymmetric"]) == 4
    assert "closed" in f["hb_stop"]
    assert min(f["hb_asymmetric"]["values"]) < 0.5 < 12 < max(f["hb_asymmetric"]["values"])


# Fig. 5


def _style(line):
    ls = line.get_linestyle()
    return (
        None if ls in ("None", "", " ") else ls,
        None if line.get_marker() in ("None", "", " ", None) else line.get_marker(),
    )


def _pattern(line):
    """A line's look apart from colour and width: its dash pattern (offset and sequence, in
    units of the line width) or solid, and its marker."""
    ls, marker = _style(line)
    if ls not in (None, "-"):
        off, seq = line._unscaled_dash_pattern
        ls = (float(off), tuple(float(x) for x in seq))
    return ls, marker


def _panels(fig):
    """The figure's axes and their insets."""
    return [a for ax in fig.axes for a in [ax, *ax.child_axes]]


def _legends(ax):
    from matplotlib.legend import Legend

    return [a for a in ax.get_children() if isinstance(a, Legend)]


def _drawn(ax):
    return [
        ln
        for ln in ax.lines
        if ln.get_visible()
        and _style(ln) != (None, None)
        and len(np.atleast_1d(ln.get_xdata())) > 0
    ]


@pytest.mark.parametrize("tag", "abc")
def test_fig5_every_line_style_is_in_a_legend(run, tag):
    figs, _ = run
    ax = figs[f"fig5{tag}"].axes[0]
    legends = [a for a in ax.get_children() if isinstance(a, type(ax.get_legend()))]
    handles = [h for lg in legends for h in lg.legend_handles]
    styles = {_style(h) for h in handles}
    colours = {mcolors.to_hex(h.get_color()) for h in handles}
    for ln in _drawn(ax):
        ls, marker = _style(ln)
        # a line's style (or its marker) and its colour are each in a legend
        assert (ls, None) in styles or (None, marker) in styles or (ls, marker) in styles, (
            ls,
            marker,
        )
        assert mcolors.to_hex(ln.get_color()) in colours, ln.get_color()
    assert {"numerical, unstable", "Eq. (27)", "optimum", "stability transition (backward)"} <= {
        h.get_label() for h in handles
    }
    # the dash-dot curve (the whole mean of Eq. 26, not in the paper) is not drawn (clutter),
    # so it is not in the legend either
    assert F.SPEED_STYLES["eq27_full"][1] not in {h.get_label() for h in handles}


@pytest.mark.parametrize("name", ["fig4a", "fig4b", "fig4c", "fig5a", "fig5b", "fig5c"])
def test_every_colour_and_style_pair_is_explained(run, name):
    """Every line drawn, in every panel (insets included), is explained by a legend of the
    figure: its colour and its dash pattern (or marker) together in one entry, or its
    colour in one and its pattern in a style key (the black entries)."""
    figs, _ = run
    fig = figs[name]
    handles = [h for ax in _panels(fig) for lg in _legends(ax) for h in lg.findobj(Line2D)]
    pairs = {(mcolors.to_hex(h.get_color()), _pattern(h)) for h in handles}
    colours = {c for c, _ in pairs}
    keys = {p for c, p in pairs if c == "#000000"}
    lines = [ln for ax in _panels(fig) for ln in _drawn(ax)]
    assert lines
    for ln in lines:
        c, p = mcolors.to_hex(ln.get_color()), _pattern(ln)
        assert (c, p) in pairs or (c in colours and p in keys), (name, c, p)


@pytest.mark.parametrize("tag", "abc")
def test_fig4_harmonic_balance_over_the_branches_leaves_them_visible(run, tag):
    """On the symmetric branch the harmonic-balance line (black dotted) lies on the red one:
    it is drawn thinner and above, so that the red line's solid or dashed stroke shows
    round it; and both the stable and unstable parts of the symmetric branch are drawn."""
    figs, _ = run
    ax = figs[f"fig4{tag}"].axes[0]
    hb = [ln for ln in _drawn(ax) if mcolors.to_hex(ln.get_color()) == "#000000"]
    red = [ln for ln in _drawn(ax) if mcolors.to_hex(ln.get_color()) == F.RED]
    assert hb and {ln.get_linestyle() for ln in red} == {"-", "--"}
    for h in hb:
        for r in red:
            assert h.get_linewidth() < 0.6 * r.get_linewidth()
            assert h.get_zorder() > r.get_zorder()


@pytest.mark.parametrize("tag", "abc")
def test_fig4_mirror_multipliers_both_show(run, tag):
    """In max |lambda| the two mirror branches coincide: drawn in dash patterns that
    alternate (same period, offset by half of it), so both colours show, and the legend
    says so."""
    figs, _ = run
    bx = figs[f"fig4{tag}"].axes[1]
    by = {}
    for ln in _drawn(bx):
        by.setdefault(mcolors.to_hex(ln.get_color()), []).append(ln)
    assert F.GREEN in by and F.BLUE in by
    for g, b in zip(by[F.GREEN], by[F.BLUE]):
        (xg, yg), (xb, yb) = (
            (np.asarray(x.get_xdata(), float), np.asarray(x.get_ydata(), float)) for x in (g, b)
        )
        ok = np.isfinite(yg) & (xg >= np.nanmin(xb)) & (xg <= np.nanmax(xb))
        assert ok.sum() > 3
        order = np.argsort(xb)
        np.testing.assert_allclose(
            np.interp(xg[ok], xb[order], yb[order]), yg[ok], rtol=5e-2
        )  # the same curve (to linear interpolation)
        (og, sg), (ob, sb) = g._unscaled_dash_pattern, b._unscaled_dash_pattern
        assert tuple(sg) == tuple(sb)
        assert abs(ob - og) == pytest.approx(sum(sg) / 2)
    labels = [t.get_text() for lg in _legends(bx) for t in lg.get_texts()]
    assert any("(+) and (-)" in t for t in labels)


def test_fig5c_unstable_backward_branch_is_visible(run):
    """The unstable (dotted) backward branch below the transition (beta ~ 0.92) is drawn
    above the Eq. 27 curves, in the axes and in an inset that magnifies it."""
    figs, data = run
    fig = figs["fig5c"]
    beta_t = data["fig5"]["c"]["transitions"][0]
    panels = _panels(fig)
    assert len(panels) == 2  # the axes and the inset
    for ax in panels:
        dotted = [
            ln
            for ln in _drawn(ax)
            if ln.get_linestyle() == ":" and mcolors.to_hex(ln.get_color()) == F.BLUE
        ]
        assert dotted
        x = np.asarray(dotted[0].get_xdata(), float)
        y = np.asarray(dotted[0].get_ydata(), float)
        assert (np.isfinite(y) & (x < beta_t)).sum() >= 2
        asym = [ln for ln in _drawn(ax) if ln.get_linestyle() in ("--", "-.")]
        assert asym
        assert all(d.get_zorder() > a.get_zorder() for d in dotted for a in asym)
    inset = panels[1]
    lo, hi = inset.get_xlim()
    assert lo <= data["fig5"]["c"]["window"][0] + 1e-9 and beta_t < hi
    # magnified: the inset's window is a small part of the axes' (in area: since the axes'
    # y range is clipped to the numerical branches, y alone magnifies only 2x)
    area = lambda a: np.diff(a.get_xlim())[0] * np.diff(a.get_ylim())[0]  # noqa: E731
    assert area(inset) < 0.25 * area(fig.axes[0])


def test_fig5_omega_axes_are_log(run):
    figs, data = run
    assert figs["fig5a"].axes[0].get_xscale() == "log" == figs["fig5b"].axes[0].get_xscale()
    assert figs["fig5c"].axes[0].get_xscale() == "linear"
    items = {c["item"]: c for c in data["choices"]}
    assert "log" in items["Fig. 5 omega axis"]["choice"]
    assert "Eq. 26" in items["Fig. 5 whole mean of Eq. 26 (data only)"]["choice"]
    assert "not in the paper" in items["Fig. 5 whole mean of Eq. 26 (data only)"]["reason"]


def test_fig5_draws_no_dash_dot_and_clips_c_to_the_numerical_branches(run):
    """Fig. 5: the whole mean of Eq. 26 (dash-dot) is not drawn; 5(c)'s y range is the
    numerical branches' (Eq. 27 clipped, and the figure says where); 5(a), (b) show the
    backward optimum at a larger gamma, unstable (Sec. 3.1)."""
    figs, data = run
    for t in "abc":
        ax = figs[f"fig5{t}"].axes[0]
        assert not [ln for ln in ax.get_lines() if ln.get_linestyle() == "-."]
    ax = figs["fig5c"].axes[0]
    c = data["fig5"]["c"]["curves"]
    ys = np.concatenate([c[k]["X"] for k in c])
    lo, hi = ax.get_ylim()
    assert lo < ys.min() and ys.max() < hi and hi - lo < 1.3 * np.ptp(ys)
    X27 = np.array(c["backward"]["eq27"]) * 2 * math.pi / 2.0
    assert X27.max() > hi  # Eq. 27 runs off: it is clipped
    assert any("clipped" in t.get_text() for t in ax.texts)
    for t in "ab":
        lg = data["fig5"][t]["larger_gamma"]
        assert lg["gamma"] > data["fig5"][t]["fixed"]["gamma"] and not lg["optimum"]["stable"]
        assert data["fig5"][t]["optima"]["backward"]["stable"]
        o = find_orbit(
            Params(
                **{
                    **data["fig5"][t]["fixed"],
                    "gamma": lg["gamma"],
                    "omega": lg["optimum"]["value"],
                }
            ),
            "backward",
        )
        assert o.spectral_radius > 1  # unstable, by a separate orbit


def test_fig4_radius_axis_is_readable(run):
    """Fig. 4(d)-(f): max |lambda| spans less than a factor 10, so a linear axis (a log one
    there labels 9.8 x 10^-1); the helper keeps a log axis for a wide range."""
    figs, _ = run
    for t in "abc":
        bx = figs[f"fig4{t}"].axes[1]
        r = np.concatenate([ln.get_ydata() for ln in bx.get_lines()])
        r = r[np.isfinite(r) & (r > 0)]
        assert bx.get_yscale() == ("linear" if r.max() / r.min() < 10 else "log")
        fmt, ticks = bx.yaxis.get_major_formatter(), bx.get_yticks()
        assert not any("times" in fmt(v, i) for i, v in enumerate(ticks))
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    F._radius_axis(ax, [np.array([0.01, 3.0])])
    assert ax.get_yscale() == "log"
    labels = [ax.yaxis.get_major_formatter()(v, 0) for v in ax.yaxis.get_major_locator()()]
    assert "0.01" in labels and "2" in labels
    plt.close(fig)


def test_fig3a_upper_markers_say_they_are_the_lower_root(run):
    figs, data = run
    labels = [t.get_text() for t in figs["fig3a"].axes[-1].get_legend().get_texts()]
    assert not any("from the upper boundary" in t for t in labels)
    assert any("lower root" in t for t in labels)
    b = data["fig3"]["a"]["boundary"]
    up = np.array([p == "upper" for p in b["part"]])
    lower_max = np.nanmax(np.array(b["value"], float)[~up])
    # the closed forms solved at the upper boundary's omegas lie at the lower boundary
    assert np.nanmax(np.array(b["asymptotic"], float)[up]) < 1.5 * lower_max


# the atlas


def test_atlas_log_rho_map_is_continuous_and_log_in_omega():
    """atlas_rho: ln rho on a continuous diverging scale centred on 0 (colour at 0 the
    middle of the map), omega on a log axis, non-converged points grey."""
    xr = pytest.importorskip("xarray")
    from swimcore.paper.atlas_maps import log_rho_map

    W = np.geomspace(0.5, 20, 12)
    B = np.linspace(0.5, 6, 10)
    lr = np.log(np.outer(B, 1 / W))[None]
    conv = np.ones_like(lr, bool)
    conv[0, 0, 0] = False
    ds = xr.Dataset(
        {
            "backward_log_spectral_radius": (("gamma", "beta", "omega"), lr),
            "backward_converged": (("gamma", "beta", "omega"), conv),
        },
        coords={"gamma": [0.1], "beta": B, "omega": W},
    )
    fig = log_rho_map(ds, {0.1: []})
    ax = fig.axes[0]
    mesh = ax.collections[0]
    assert ax.get_xscale() == "log"
    assert mesh.norm(0.0) == pytest.approx(0.5)
    assert mesh.norm(-np.abs(lr).max()) == pytest.approx(0.0)
    assert np.ma.is_masked(mesh.get_array()[0])  # not converged: not coloured
    assert len(fig.axes) == 2  # the colour bar


def _regime_ds(omega, beta, gamma=0.1):
    xr = pytest.importorskip("xarray")
    W, B = np.meshgrid(np.linspace(*omega, 12), np.linspace(*beta, 10))
    stable = B > 1.0 + 0.02 * W
    true = np.ones_like(stable)
    return xr.Dataset(
        {
            "forward_stable": (("beta", "omega"), true),
            "backward_stable": (("beta", "omega"), stable),
            "forward_converged": (("beta", "omega"), true),
            "backward_converged": (("beta", "omega"), true),
            "backward_V": (("beta", "omega"), -0.01 * B * W / (1 + W)),
        },
        coords={"beta": B[:, 0], "omega": W[0], "gamma": gamma},
    )


@pytest.mark.parametrize(
    "omega, beta, boxes",
    [
        ((0.5, 20.0), (0.5, 6.0), ["Fig. 3(a) zoom window"]),  # reproduce's atlas
        ((0.2, 40.0), (0.2, 10.0), ["Fig. 3(a) window", "Fig. 3(a) zoom window"]),
    ],
)
def test_atlas_fig3a_boxes_are_visible(omega, beta, boxes):
    """A box of Fig. 3(a) is drawn only where it shows: not where it is the panel's frame
    (Fig. 3(a)'s window holds the whole atlas of reproduce), and each drawn box has an
    edge inside the axes."""
    from matplotlib.patches import Rectangle

    from swimcore.maps.atlas_plot import regime_map
    from swimcore.paper.atlas_maps import fig3_marks

    fig, _ = regime_map(_regime_ds(omega, beta), curves={0.1: []}, marks=fig3_marks)
    ax = fig.axes[0]
    rects = [
        p
        for p in ax.patches
        if isinstance(p, Rectangle) and p.get_label() and not p.get_label().startswith("_")
    ]
    assert [r.get_label().split(",")[0] for r in rects] == boxes
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    for r in rects:
        rx0, ry0 = r.get_xy()
        rx1, ry1 = rx0 + r.get_width(), ry0 + r.get_height()
        assert x0 <= rx0 < rx1 <= x1 and y0 <= ry0 < ry1 <= y1
        inside = [x0 < rx0, rx1 < x1, y0 < ry0, ry1 < y1]
        assert sum(inside) >= 2, r.get_label()  # not the frame
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("zoom" in t for t in labels)
    assert ("holds this whole panel" in ax.get_title()) == (len(boxes) == 1)
    import matplotlib.pyplot as plt

    plt.close(fig)


@pytest.mark.parametrize("tag", "abc")
def test_fig5_no_curve_hides_another(run, tag):
    """Where two numerical curves of different colours overlap (within 1 % of the axis
    span), the one drawn later is the thinner, so both show."""
    figs, _ = run
    ax = figs[f"fig5{tag}"].axes[0]
    span = np.diff(ax.get_ylim())[0]
    curves = [ln for ln in _drawn(ax) if _style(ln)[0] in ("-", ":") and len(ln.get_xdata()) > 2]
    overlaps = 0
    for i, a in enumerate(curves):
        for b in curves[i + 1 :]:
            if a.get_color() == b.get_color():
                continue
            xa, ya = np.asarray(a.get_xdata(), float), np.asarray(a.get_ydata(), float)
            xb, yb = np.asarray(b.get_xdata(), float), np.asarray(b.get_ydata(), float)
            ok = np.isfinite(yb) & (xb >= np.nanmin(xa)) & (xb <= np.nanmax(xa))
            if not ok.any():
                continue
            close = np.abs(np.interp(xb[ok], xa, np.nan_to_num(ya, nan=np.inf)) - yb[ok])
            if (close < 0.01 * span).any():
                overlaps += 1
                assert b.get_linewidth() < a.get_linewidth(), (a.get_color(), b.get_color())
    if tag == "a":
        assert overlaps >= 1  # forward at gamma = 0.06 and at gamma = 0


def test_fig5_data_curves(run):
    _, data = run
    for tag in "abc":
        f = data["fig5"][tag]
        assert set(f["curves"]) == {"forward", "backward", "forward_gamma0"}
        for c in f["curves"].values():
            n = len(c["values"])
            assert all(
                len(c[k]) == n for k in ("V", "X", "stable", "spectral_radius", "eq27", "eq27_full")
            )
            assert c["values"][0] == pytest.approx(f["window"][0])
            assert c["values"][-1] == pytest.approx(f["window"][1])
    assert data["fig5"]["a"]["transitions"] == pytest.approx([0.578624, 12.425144], abs=1e-5)


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: manifolds.fixed_points(FIG2B, theta_range=(1, -1)), "theta_range"),
        (lambda: manifolds.fixed_points(FIG2B, guesses=(0, 3)), "guesses"),
        (lambda: manifolds.fixed_points(FIG2B, seeds=[(math.inf, 0)]), "seeds"),
        (lambda: manifolds.stable_manifold(FIG2B, "x", 0.1), "saddle"),
        (lambda: manifolds.stable_manifold(FIG2B, find_orbit(FIG2B, "backward"), 0.1), "saddle"),
        (lambda: manifolds.stable_manifold(FIG2B, None, 1e-12), "spacing"),
        (lambda: manifolds.inverse_map(FIG2B, (math.nan, 0)), "z must be"),
    ],
)
def test_manifold_functions_refuse_what_they_cannot_use(call, match):
    """One-line ValueErrors, at once: a stable orbit has no stable manifold curve, and a
    spacing below MIN_SPACING would take minutes (one backward integration a point)."""
    with pytest.raises(ValueError, match=match):
        call()


def test_regime_map_log_axis_labels_are_readable():
    """On a log omega axis over 0.5-20 (the atlas's) every 1-2-5 tick inside the axis is
    labelled with its plain value (the default labelled only 10^0 and 10^1)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from swimcore.maps.atlas_plot import readable_log_ticks

    fig, ax = plt.subplots()
    ax.plot([0.5, 20], [1, 2])
    ax.set_xscale("log")
    readable_log_ticks(ax.xaxis)
    ax.set_xlim(0.5, 20)
    fig.canvas.draw()
    shown = {
        float(t.get_text()) for t, v in zip(ax.get_xticklabels(), ax.get_xticks()) if 0.5 <= v <= 20
    }
    plt.close(fig)
    assert shown == {0.5, 1.0, 2.0, 5.0, 10.0, 20.0}
