"""The animation's drawing (matplotlib, on an Agg canvas: no pyplot, no window) and its
writers: Pillow for GIF, imageio-ffmpeg's ffmpeg for MP4, matplotlib's JavaScript player
(the frames inlined, nothing loaded from elsewhere) for HTML."""

import numpy as np
from matplotlib import animation as mpl_animation
from matplotlib import rc_context
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from . import geometry

#: the colours of the orbits (the paper's figures': forward red, backward blue), dark for
#: the head, light for the links behind it
COLOURS = {"forward": ("#8c1d1d", "#e06666"), "backward": ("#123f73", "#6fa8dc")}
#: the view above the swimmer left for the field's inset, as a share of the view's height
INSET_ROOM = 0.45
#: width / height of a panel's view (that of its axes in the figure)
ASPECT = 1.55


class SwimmerAnimation(mpl_animation.FuncAnimation):
    """A FuncAnimation that a notebook shows as its JavaScript player (matplotlib's
    ``animation.html`` setting, where one is chosen, still decides)."""

    #: set while a writer saves the frames: its grab_frame draws each frame, so the
    #: animation's own redraw after each frame (matplotlib's _post_draw) is skipped
    saving = False

    def _post_draw(self, framedata, blit):
        if not self.saving:
            super()._post_draw(framedata, blit)

    def _repr_html_(self):
        from matplotlib import rcParams

        if rcParams["animation.html"] == "none":
            with rc_context({"animation.embed_limit": 200.0}):
                return self.to_jshtml()
        return super()._repr_html_()


def _views(m):
    """One (xmin, xmax, ymin, ymax) per panel, all of the same size (the largest), each
    about its own motion, with room at the top for the field's inset, as wide as a panel
    (ASPECT)."""
    boxes = [geometry.extent(p.points) for p in m.panels]
    w = max(b[1] - b[0] for b in boxes)
    h = max(b[3] - b[2] for b in boxes)
    top = h * (1 + INSET_ROOM)
    w, top = max(w, ASPECT * top), max(top, w / ASPECT)
    views = []
    for x0, x1, y0, y1 in boxes:
        cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
        views.append((cx - w / 2, cx + w / 2, cy - h / 2, cy - h / 2 + top))
    return views


class _PanelArtists:
    """The artists of one panel and how frame k sets them."""

    def __init__(self, ax, m, panel, view):
        spec, params = m.model.spec, m.params
        self.panel, self.m = panel, m
        dark, light = COLOURS[panel.branch]
        ax.set_xlim(view[0], view[1])
        ax.set_ylim(view[2], view[3])
        ax.set_aspect("equal")
        ax.grid(True, lw=0.4, alpha=0.4)
        ax.set_xlabel("x / l (lab frame)")
        ax.set_ylabel("y / l")
        what = "from rest" if panel.from_rest else "periodic orbit"
        ax.set_title(
            f"{panel.branch} ({what}): $\\beta$ = {params.beta:g}, $\\gamma$ = {params.gamma:g}, "
            f"$\\omega$ = {params.omega:g}",
            fontsize=10,
        )
        tr = panel.trajectory
        (self.trace,) = ax.plot([], [], "-", color="0.25", lw=1.0, zorder=6)
        (self.head,) = ax.plot([], [], "o", color="0.25", ms=3, zorder=6)
        self.links = [
            ax.plot(
                [], [], "-", color=dark if i == 0 else light, lw=7, solid_capstyle="round", zorder=3
            )[0]
            for i in range(m.model.n_links)
        ]
        (self.joints,) = ax.plot(
            [], [], "o", ms=5, mfc="white", mec="black", mew=1.0, zorder=4, linestyle="none"
        )
        self.magnetised = [i for i, v in enumerate(spec.magnetization) if v != 0]
        mags = np.asarray(spec.magnetization, dtype=float)
        lengths = np.asarray(spec.lengths, dtype=float)
        self.arrow_length = (0.6 * lengths * mags / np.max(np.abs(mags)))[self.magnetised]
        k = len(self.magnetised)
        self.magnets = ax.quiver(
            np.zeros(k),
            np.zeros(k),
            np.zeros(k),
            np.zeros(k),
            angles="xy",
            scale_units="xy",
            scale=1.0,
            pivot="mid",
            color="#f1c232",
            edgecolor="black",
            linewidth=0.6,
            width=0.008,
            zorder=5,
        )
        self.clock = ax.text(
            0.98,
            0.97,
            "",
            transform=ax.transAxes,
            ha="right",
            va="top",
            fontsize=10,
            family="monospace",
        )
        self.speed = ax.text(
            0.98, 0.03, "", transform=ax.transAxes, ha="right", va="bottom", fontsize=9
        )
        b = geometry.largest_field(spec, params) or 1.0
        inset = ax.inset_axes([0.01, 0.66, 0.25, 0.33])
        inset.set_xlim(-1.15 * b, 1.15 * b)
        inset.set_ylim(-1.15 * b, 1.15 * b)
        inset.set_aspect("equal")
        inset.set_xticks([])
        inset.set_yticks([])
        path = geometry.field(spec, params, np.linspace(0.0, params.period, 129))
        inset.plot(path[:, 0], path[:, 1], ":", color="0.5", lw=0.8)
        inset.plot([0], [0], "k.", ms=3)
        inset.text(0.04, 0.96, "B(t)", transform=inset.transAxes, va="top", fontsize=8)
        self.field = inset.quiver(
            [0.0],
            [0.0],
            [0.0],
            [0.0],
            angles="xy",
            scale_units="xy",
            scale=1.0,
            color="#6a329f",
            width=0.04,
        )
        self.x0 = float(tr.x[0])

    def update(self, k):
        p, tr, m = self.panel, self.panel.trajectory, self.m
        pts = p.points[k]
        for i, line in enumerate(self.links):
            line.set_data(pts[i : i + 2, 0], pts[i : i + 2, 1])
        self.joints.set_data(pts[1:-1, 0], pts[1:-1, 1])
        self.trace.set_data(tr.x[: k + 1], tr.y[: k + 1])
        self.head.set_data(tr.x[k : k + 1], tr.y[k : k + 1])
        if self.magnetised:
            centres = geometry.link_centres(pts)[self.magnetised]
            d = geometry.magnet_directions(m.model.spec, tr.z[k])[self.magnetised]
            self.magnets.set_offsets(centres)
            self.magnets.set_UVC(d[:, 0] * self.arrow_length, d[:, 1] * self.arrow_length)
        bx, by = geometry.field(m.model.spec, m.params, m.t[k])
        self.field.set_UVC([bx], [by])
        t = m.t[k]
        self.clock.set_text(f"t/T = {t / m.params.period:5.2f}")
        if p.periodic:
            self.speed.set_text(f"V = {p.orbit.V:.4g} (mean speed of the orbit)")
        else:
            run = f"{(tr.x[k] - self.x0) / t:.4g}" if t > 0 else "-"
            known = f"; the orbit's V = {p.orbit.V:.4g}" if p.orbit.converged else ""
            self.speed.set_text(f"(x(t) - x(0)) / t = {run}{known}")
        return [
            *self.links,
            self.joints,
            self.trace,
            self.magnets,
            self.field,
            self.clock,
            self.speed,
        ]


def draw(m, fps, dpi):
    """The SwimmerAnimation of the Motion ``m`` (its ``motion``, ``panel_artists``, ``fps``
    and ``dpi`` kept on it)."""
    n = len(m.panels)
    fig = Figure(figsize=(6.4 * n, 4.2), dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, n, squeeze=False)[0]
    model = m.model
    fig.suptitle(
        f"{model.name} swimmer ({model.n_links} links)"
        + ("" if all(p.periodic for p in m.panels) else "; from rest"),
        fontsize=10,
    )
    artists = [_PanelArtists(ax, m, p, v) for ax, p, v in zip(axes, m.panels, _views(m))]

    def update(k):
        return [a for pa in artists for a in pa.update(k)]

    update(0)
    fig.canvas.draw()  # the constrained layout once: the artists move, the axes do not
    fig.set_layout_engine("none")
    anim = SwimmerAnimation(fig, update, frames=len(m.t), interval=1000.0 / fps, blit=False)
    anim.motion, anim.panel_artists, anim.fps, anim.dpi = m, artists, fps, dpi
    anim._draw_was_started = True  # frame 0 is drawn: matplotlib's warning does not apply
    return anim


def write(anim, path, suffix, fps, dpi):
    """Write the frames of ``anim`` to ``path`` in the format of ``suffix``."""
    dpi = anim.dpi if dpi is None else dpi
    anim.saving = True
    try:
        _write(anim, path, suffix, fps, dpi)
    finally:
        anim.saving = False


def _write(anim, path, suffix, fps, dpi):
    if suffix == ".gif":
        anim.save(path, writer=mpl_animation.PillowWriter(fps=fps), dpi=dpi)
    elif suffix == ".mp4":
        import imageio_ffmpeg

        with rc_context({"animation.ffmpeg_path": imageio_ffmpeg.get_ffmpeg_exe()}):
            writer = mpl_animation.FFMpegWriter(
                fps=fps, codec="h264", extra_args=["-pix_fmt", "yuv420p"]
            )
            anim.save(path, writer=writer, dpi=dpi)
    else:
        path.write_text(page(anim, fps), encoding="utf-8")


#: matplotlib's player draws its buttons with Font Awesome icons from a CDN: the page
#: draws them with characters instead (and loads nothing)
ICONS = {
    "minus": "&#8722;",
    "fast-backward": "|&#9664;&#9664;",
    "step-backward": "|&#9664;",
    "play fa-flip-horizontal": "&#9664;",
    "pause": "&#10074;&#10074;",
    "play": "&#9654;",
    "step-forward": "&#9654;|",
    "fast-forward": "&#9654;&#9654;|",
    "plus": "+",
}


def page(anim, fps):
    """The animation as one HTML document: matplotlib's JavaScript player with every frame
    inlined (PNG), its stylesheet link to a CDN removed and its icons as characters."""
    import html
    import re

    with rc_context({"animation.embed_limit": 500.0}):
        body = anim.to_jshtml(fps=fps, embed_frames=True, default_mode="loop")
    body = re.sub(r"<link[^>]*font-awesome[^>]*>", "", body)
    body = re.sub(
        r'<i class="fa fa-([a-z -]+?)"></i>', lambda m: ICONS.get(m.group(1), m.group(1)), body
    )
    m = anim.motion
    title = html.escape(
        f"{m.model.name} swimmer: {', '.join(p.branch for p in m.panels)} at beta = "
        f"{m.params.beta:g}, gamma = {m.params.gamma:g}, omega = {m.params.omega:g}"
    )
    return (
        "<!DOCTYPE html>\n<html lang='en'>\n<head>\n<meta charset='utf-8'>\n"
        f"<title>{title}</title>\n</head>\n<body>\n<h3>{title}</h3>\n{body}\n</body>\n</html>\n"
    )
