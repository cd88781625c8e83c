"""The swimmer moving in the lab frame: every link a thick segment, the joints, the
magnetisation arrows, the field B(t) at a corner, the head's trace, a clock (t/T) and the
mean speed; one panel per orbit (``both``: forward and backward side by side on one time
axis), from the periodic orbit or from the static equilibrium (``from_rest``).

``motion`` computes what is drawn (the orbits, the trajectories, the links' ends per
frame); ``animate`` draws it as a matplotlib FuncAnimation on an Agg canvas (no pyplot, no
window); ``save`` writes it as a GIF (Pillow), an MP4 (the ffmpeg of imageio-ffmpeg) or a
self-contained HTML page (JavaScript and the frames inlined), atomically."""

import math
from dataclasses import dataclass, field

import numpy as np

from ..common import outputs, validate
from ..dynamics.family import find_orbit
from ..dynamics.nlink import as_model, static_equilibrium
from ..dynamics.simulate import simulate
from ..model.params import as_params
from . import geometry

#: the most frames one animation has (periods * frames_per_period + 1)
MAX_FRAMES = 2000
#: the formats, by the output's suffix
FORMATS = (".gif", ".mp4", ".html")
BRANCHES = ("forward", "backward", "both")


@dataclass
class Panel:
    """One orbit's motion: ``points`` (frames, N + 1, 2) the links' ends at the trajectory's
    samples; ``periodic`` whether it starts on a converged periodic orbit."""

    branch: str
    orbit: object
    trajectory: object
    points: np.ndarray
    from_rest: bool
    periodic: bool


@dataclass
class Motion:
    """What an animation draws: its panels on the common times ``t`` (frame k at t[k])."""

    params: object
    model: object
    panels: list
    t: np.ndarray
    frames_per_period: int
    notes: list = field(default_factory=list)


def frame_count(periods, frames_per_period):
    """The frames of ``periods`` periods at ``frames_per_period`` (both ends drawn)."""
    return max(1, round(periods * frames_per_period)) + 1


def check(periods, fps, frames_per_period, branch="backward", names=None):
    """The checked (periods, fps, frames_per_period, branch); ValueError (one line, naming
    ``names[argument]``) for a bad value or more than MAX_FRAMES frames."""
    names = names or {}

    def name(k):
        return names.get(k, k)

    branch = validate.choice(name("branch"), branch, BRANCHES)
    periods = validate.positive(name("periods"), periods, 1e4)
    fps = validate.positive(name("fps"), fps, 100, 0.1)
    frames_per_period = validate.integer(name("frames_per_period"), frames_per_period, 4, 1000)
    n = frame_count(periods, frames_per_period)
    if n > MAX_FRAMES:
        raise ValueError(
            f"{name('periods')} {validate.show(periods)} at {frames_per_period} frames a "
            f"period is {n} frames; at most {MAX_FRAMES} (fewer {name('periods')} or "
            f"{name('frames_per_period')})"
        )
    return periods, fps, frames_per_period, branch


def rest(model, params, branch):
    """The static equilibrium of ``branch`` in the field at t = 0, B(0) = (gamma +
    epsilon beta, 0): the chain's net magnetisation along +x (forward) or -x (backward)."""
    if model.is_paper:  # the head magnetised along its axis: the straight chain
        return np.array([0.0 if branch == "forward" else math.pi, 0.0])
    gamma = params.gamma + model.spec.ellipticity * params.beta
    return static_equilibrium(model, gamma, branch)


def motion(params, branch="backward", model=None, periods=3, from_rest=False, frames_per_period=40):
    """The orbits of ``branch`` (forward, backward or both) and their motion over
    ``periods`` forcing periods, sampled ``frames_per_period`` times a period.  From the
    periodic orbit (RuntimeError when it does not converge), or with ``from_rest`` from the
    static equilibrium (then an orbit that does not converge is a note, not an error)."""
    params = as_params(params)
    model = as_model(model)
    periods, _, frames_per_period, branch = check(periods, 24, frames_per_period, branch)
    from_rest = validate.boolean("from_rest", from_rest)
    branches = ("forward", "backward") if branch == "both" else (branch,)
    panels, notes = [], []
    where = f"beta={params.beta:g}, gamma={params.gamma:g}, omega={params.omega:g}"
    for b in branches:
        orbit = find_orbit(params, b, model=model)
        if not orbit.converged and not from_rest:
            raise RuntimeError(
                f"the {b} orbit at {where} did not converge ({orbit.message}): nothing "
                "animated (from rest, the motion can still be drawn)"
            )
        if not orbit.converged:
            notes.append(
                f"the {b} orbit at {where} did not converge ({orbit.message}): the motion "
                "from rest is drawn, and it is no periodic orbit"
            )
        z0 = rest(model, params, b) if from_rest else orbit.z0
        tr = simulate(params, z0, periods, samples_per_period=frames_per_period, model=model)
        if not tr.success:
            raise RuntimeError(f"the {b} motion at {where} failed to integrate: {tr.message}")
        points = geometry.chain_points(model.spec.lengths, tr.z, tr.x, tr.y)
        panels.append(
            Panel(b, orbit, tr, points, from_rest, bool(orbit.converged) and not from_rest)
        )
    return Motion(params, model, panels, panels[0].trajectory.t, frames_per_period, notes)


def animate(
    params,
    branch="backward",
    model=None,
    periods=3,
    fps=24,
    from_rest=False,
    frames_per_period=40,
    dpi=100,
):
    """The swimmer moving over ``periods`` forcing periods, as a matplotlib FuncAnimation
    (a notebook shows it; ``save`` writes it): ``branch`` forward, backward or both (side
    by side, one time axis); ``model`` a swimcore.Model, ModelSpec or model file (None:
    the paper's); ``fps`` frames a second when played, ``frames_per_period`` frames per
    forcing period; ``from_rest`` starts from the static equilibrium.  The animation's
    ``motion`` is what it draws (the orbits, trajectories and links' ends per frame)."""
    periods, fps, frames_per_period, branch = check(periods, fps, frames_per_period, branch)
    dpi = validate.positive("dpi", dpi, 600, 20)
    m = motion(params, branch, model, periods, from_rest, frames_per_period)
    from .drawing import draw

    return draw(m, fps, dpi)


def output(name, out):
    """``out`` as a Path an animation can be written to (suffix .gif, .mp4 or .html, its
    folder existing and writable); ValueError naming ``name`` otherwise."""
    return validate.output_file(name, out, FORMATS)


def save(animation, out, fps=None, dpi=None):
    """Write ``animation`` to ``out`` atomically, the format by its suffix: .gif (Pillow),
    .mp4 (H.264 by imageio-ffmpeg's ffmpeg), .html (JavaScript, the frames inlined)."""
    out = output("out", out)
    fps = validate.positive("fps", fps if fps is not None else animation.fps, 100, 0.1)
    from .drawing import write

    with outputs.atomic_file(out) as tmp:
        write(animation, tmp, out.suffix.lower(), fps, dpi)
    return out
