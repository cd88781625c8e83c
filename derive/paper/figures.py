"""The figures of docs/derivation.md (docs/figures/*.png), drawn by `python -m derive`.

Two kinds: those that need only the derivation (the swimmer and its angles; the drag on a
link, from A3's resistance matrix) and those that need the full model's numerics, drawn
from docs/figures/numeric.json, which docs/figures/numeric_data.py writes with swimcore
(derive never imports swimcore).  docs/figures/manifest.json records, for each figure, the
sha256 of what made it (this module's source, and the data file where it uses one) and of
the image; a figure is redrawn only when what made it changed, so `python -m derive --check`
and tests/test_figures_doc.py see a stale one."""

import hashlib
import json
from pathlib import Path

import numpy as np
import sympy as sp

from ..core import mechanics as M
from ..core.symbols import beta, c_t, gamma, l, omega
from . import asymptotic as As
from . import linear_response as LR

SOURCE = Path(__file__)
#: docs/figures/ of the checkout
FOLDER = SOURCE.resolve().parents[2] / "docs" / "figures"
DATA = "numeric.json"
MANIFEST = "manifest.json"


def _axes(figsize=(6.4, 3.6)):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=figsize)
    return plt, fig, ax


def swimmer(_data):
    """The two links at theta = 0.5, phi = 0.7: the head's axis t, the tail at theta - phi,
    the field's two components."""
    plt, fig, ax = _axes((6.4, 4.0))
    th, ph = 0.5, 0.7
    t1 = np.array([np.cos(th), np.sin(th)])
    t2 = np.array([np.cos(th - ph), np.sin(th - ph)])
    joint = -0.5 * t1
    head = np.array([joint, 0.5 * t1])
    tail = np.array([joint, joint - t2])
    ax.plot(*head.T, lw=6, color="C3", solid_capstyle="round", label="head (magnetic)")
    ax.plot(*tail.T, lw=6, color="C0", solid_capstyle="round", label="tail")
    ax.plot(*joint, "ko", ms=7)
    ax.annotate("", 0.5 * t1 + 0.35 * t1, 0.5 * t1, arrowprops={"arrowstyle": "->", "lw": 2})
    ax.text(*(0.9 * t1 + np.array([0.02, 0.06])), r"$h\,\hat{\mathbf{t}}$", fontsize=12)
    arc = np.linspace(0, th, 30)
    ax.plot(0.32 * np.cos(arc), 0.32 * np.sin(arc), "k", lw=1)
    ax.axhline(0, color="0.6", lw=0.8, ls="--")
    ax.text(0.36, 0.09, r"$\theta$", fontsize=13)
    # phi: between the continuation of the head's axis behind the joint and the tail
    arc = np.linspace(th - ph, th, 30)
    ax.plot(*(joint[:, None] - 0.3 * np.array([np.cos(arc), np.sin(arc)])), "k", lw=1)
    ax.plot(*np.array([joint, joint - 0.6 * t1]).T, color="0.6", lw=0.8, ls="--")
    mid = th - ph / 2
    ax.text(*(joint - 0.42 * np.array([np.cos(mid), np.sin(mid)])), r"$\phi$", fontsize=13)
    base = np.array([0.9, -0.7])
    ax.annotate("", base + np.array([0.5, 0]), base, arrowprops={"arrowstyle": "->", "color": "C2"})
    ax.annotate(
        "", base + np.array([0, 0.45]), base, arrowprops={"arrowstyle": "->", "color": "C2"}
    )
    ax.text(*(base + np.array([0.52, -0.02])), r"$c\,\hat{\mathbf{x}}$", color="C2", fontsize=12)
    ax.text(
        *(base + np.array([0.03, 0.48])),
        r"$b\sin\Omega t\,\hat{\mathbf{y}}$",
        color="C2",
        fontsize=12,
    )
    ax.set_aspect("equal")
    ax.set_xlim(-1.6, 1.7)
    ax.set_ylim(-1.0, 1.0)
    ax.axis("off")
    ax.legend(loc="upper left", frameon=False)
    return plt, fig


def drag(_data):
    """The drag on the head for a velocity at 45 degrees to its axis, from A3's R_1 (c_n =
    2 c_t): the force is not opposite to the velocity."""
    plt, fig, ax = _axes((6.4, 3.2))
    R1 = M.resistance_matrices()[0].subs({c_t: 1, l: 1})
    v = np.array([1.0, 1.0]) / np.sqrt(2)
    f = -np.array(R1[:2, :2] * sp.Matrix(v), dtype=float).ravel() / 2
    ax.plot([-1, 1], [0, 0], lw=8, color="C3", solid_capstyle="round")
    ax.annotate("", v, (0, 0), arrowprops={"arrowstyle": "->", "lw": 2, "color": "k"})
    ax.annotate("", f, (0, 0), arrowprops={"arrowstyle": "->", "lw": 2, "color": "C1"})
    ax.plot([0, -v[0]], [0, -v[1]], color="0.6", ls="--", lw=1)
    ax.text(*(v + np.array([0.03, 0.0])), r"velocity $\mathbf{v}$", fontsize=12)
    ax.text(*(f + np.array([-0.25, -0.12])), r"drag $-c_tl\,(v_t, 2v_n)$", color="C1", fontsize=12)
    ax.text(-0.95, 0.08, r"$\hat{\mathbf{t}}$", fontsize=12)
    ax.set_aspect("equal")
    ax.set_xlim(-1.2, 1.3)
    ax.set_ylim(-0.9, 0.9)
    ax.axis("off")
    return plt, fig


def orbits(data):
    """theta - centre and phi over one period, forward and backward, at the check point."""
    plt, fig, ax = _axes((6.4, 3.6))
    w = data["check_point"][2]
    for branch, centre, ls in (("forward", 0.0, "-"), ("backward", np.pi, "--")):
        o = data["orbits"][branch]
        s = np.asarray(o["t"]) * w / (2 * np.pi)
        ax.plot(s, np.asarray(o["theta"]) - centre, "C3" + ls, label=rf"$\tilde\theta$, {branch}")
        ax.plot(s, o["phi"], "C0" + ls, label=rf"$\phi$, {branch}")
    ax.set_xlabel(r"$t/T$")
    ax.set_ylabel("rad")
    ax.legend(ncol=2, fontsize=8, frameon=False)
    b, g, _ = data["check_point"]
    ax.set_title(rf"one period at $\beta = {b:g}$, $\gamma = {g:g}$, $\omega = {w:g}$")
    return plt, fig


def harmonic(data):
    """a1, b1 of the backward orbit against beta: shooting's Fourier coefficients, Eq. 21,
    and the linear response of Section 11."""
    plt, fig, ax = _axes()
    d = data["first_harmonic"]
    g, w = data["check_point"][1], data["check_point"][2]
    a1d, b1d = As.asymptotic_symmetric_solution(sp.pi)
    a1l, b1l = LR.linear_response()
    bb = np.linspace(0.02, max(d["beta"]), 200)
    for expr, lin, key, color in ((a1d, a1l, "a1", "C3"), (b1d, b1l, "b1", "C0")):
        f = sp.lambdify(beta, expr.subs({gamma: g, omega: w}))
        fl = sp.lambdify(beta, lin.subs({gamma: g, omega: w}))
        sub = key[0] + "_" + key[1]
        ax.plot(bb, f(bb), color=color, label=rf"${sub}$, Eq. 21")
        ax.plot(
            bb,
            np.broadcast_to(fl(bb), bb.shape),
            color=color,
            ls=":",
            label=rf"${sub}$, linear response",
        )
        ax.plot(d["beta"], d[key], "o", color=color, label=rf"${sub}$, shooting")
    ax.set_xlabel(r"$\beta$")
    ax.set_title(rf"first harmonic of $\theta - \pi$, backward, $\gamma = {g:g}$, $\omega = {w:g}$")
    ax.legend(fontsize=8, frameon=False)
    return plt, fig


def transition(data):
    """beta_c(omega) at gamma = 0.1: Floquet, Eq. 20 (small root) and R1."""
    from scipy.optimize import brentq

    plt, fig, ax = _axes()
    d = data["transition"]
    g = d["gamma"]
    ww = np.linspace(0.5, max(d["omega"]), 200)
    ax.plot(ww, np.sqrt(g * (ww**2 + 144) / 18), "C0:", label="R1")
    cond = sp.lambdify((beta, omega), As.asymptotic_bifurcation_condition().subs(gamma, g))
    b20 = []
    for w in ww:
        lo = np.sqrt(2880 * g / 450) * 1.0001  # where S = 64 omega^2 + 450 beta^2 - 2880 gamma
        try:
            b20.append(brentq(lambda b, w=w: cond(b, w), max(lo, 0.05), 3.0))
        except ValueError:
            b20.append(np.nan)
    ax.plot(ww, b20, "C3", label="Eq. 20")
    ax.plot(d["omega"], d["beta_c"], "ko", label="Floquet (full model)")
    ax.set_xlabel(r"$\omega$")
    ax.set_ylabel(r"$\beta_c$")
    ax.set_title(rf"stability transition of the backward orbit, $\gamma = {g:g}$")
    ax.legend(frameon=False)
    return plt, fig


#: name -> (drawing function, whether it reads the numerics' data file)
FIGURES = {
    "swimmer": (swimmer, False),
    "drag": (drag, False),
    "orbits": (orbits, True),
    "harmonic": (harmonic, True),
    "transition": (transition, True),
}


def numeric_data(folder=FOLDER):
    """The recorded numerics (docs/figures/numeric.json)."""
    return json.loads((Path(folder) / DATA).read_text(encoding="utf-8"))


def made_by(name, folder):
    """sha256 of what makes figure ``name``: this module's source, and the data file."""
    h = hashlib.sha256(SOURCE.read_bytes())
    if FIGURES[name][1]:
        h.update((folder / DATA).read_bytes())
    return h.hexdigest()


def _draw(name, folder):
    import io

    data = json.loads((folder / DATA).read_text()) if FIGURES[name][1] else None
    plt, fig = FIGURES[name][0](data)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def render(folder):
    """{path: bytes or text}: each figure (redrawn only where what made it changed) and the
    manifest."""
    folder = Path(folder)
    path = folder / MANIFEST
    old = json.loads(path.read_text()) if path.exists() else {}
    files, manifest = {}, {}
    for name in FIGURES:
        png = folder / f"{name}.png"
        inputs = made_by(name, folder)
        entry = old.get(name, {})
        current = png.exists() and hashlib.sha256(png.read_bytes()).hexdigest() == entry.get(
            "image"
        )
        image = png.read_bytes() if current and entry.get("made_by") == inputs else None
        if image is None:
            image = _draw(name, folder)
        files[png] = image
        manifest[name] = {"made_by": inputs, "image": hashlib.sha256(image).hexdigest()}
    files[path] = json.dumps(manifest, indent=1, sort_keys=True) + "\n"
    return files
