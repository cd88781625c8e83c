"""The reproduction's moving pictures: Fig. 2(b)'s forward and backward orbits animated
side by side (a GIF), and the explorer page of the reproduction's atlas (atlas.nc, written
by the atlas step before this one)."""

import time

from ..model.params import Params
from ..visual.animation import animate, save
from ..visual.explorer import explorer

ANIMATION = "fig2_orbits.gif"
EXPLORER = "explore.html"
#: Fig. 2(b)'s parameters
FIG2B = Params(10.0, 1.0, 10.0)


def media(out, cfg, data):
    """The reproduce step: ANIMATION and EXPLORER in ``out``, their sizes and times in
    ``data["media"]``."""
    s = cfg["animation"]
    t0 = time.perf_counter()
    anim = animate(
        FIG2B,
        "both",
        periods=s["periods"],
        frames_per_period=s["frames_per_period"],
        fps=s["fps"],
        dpi=s["dpi"],
    )
    save(anim, out / ANIMATION)
    t1 = time.perf_counter()
    explorer(out / "atlas.nc", out / EXPLORER, progress=False)
    t2 = time.perf_counter()
    data["media"] = {
        "animation": ANIMATION,
        "frames": len(anim.motion.t),
        "animation_parameters": FIG2B.as_dict(),
        "animation_seconds": t1 - t0,
        "animation_bytes": (out / ANIMATION).stat().st_size,
        "explorer": EXPLORER,
        "explorer_seconds": t2 - t1,
        "explorer_bytes": (out / EXPLORER).stat().st_size,
    }
