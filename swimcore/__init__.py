"""swimcore: fast numerics for the two-link magnetic microswimmer, on the generated code.

import swimcore
p = swimcore.Params(beta=10, gamma=1, omega=10)
orbit = swimcore.find_orbit(p, branch="backward")
orbit.V, orbit.stable, orbit.multipliers, orbit.to_dict()
swimcore.animate(p, branch="both")  # a matplotlib animation (a notebook shows it)
"""

import sys

try:
    import generated  # noqa: F401  (first: it points NUMBA_CACHE_DIR away from read-only installs)

    from .common.numba_cache import allow_uncached, track_dependencies

    allow_uncached()
    track_dependencies()

    from .bifurcations.optimize import optimize, optimize_along
    from .dynamics.family import find_orbit, flow_map, stroboscopic_map
    from .dynamics.orbits import Orbit, wrap_angle
    from .dynamics.simulate import Trajectory, simulate

    # atlas is the function (DESIGN: each command a function of swimcore); its module is
    # maps/atlas.py
    from .maps.atlas import atlas, attractor_atlas, basin_atlas
    from .maps.attractors import attractors
    from .model import Model
    from .model.params import Params, Scales, from_physical
except KeyboardInterrupt:
    # Ctrl-C while `python -m swimcore` loads the library (runpy imports this package with
    # sys.argv[0] == "-m" before the CLI's main can catch anything): the CLI's exit 130,
    # one line, no traceback (docs/design.md, 'Interfaces')
    if sys.argv[:1] == ["-m"]:
        print("python -m swimcore: interrupted", file=sys.stderr)
        raise SystemExit(130) from None
    raise


def __getattr__(name):
    """``swimcore.animate``, loaded on first use (it brings matplotlib, which ``import
    swimcore`` does not)."""
    if name == "animate":
        from .visual.animation import animate

        return animate
    raise AttributeError(f"module 'swimcore' has no attribute {name!r}")


__all__ = [
    "Model",
    "Orbit",
    "Params",
    "Scales",
    "Trajectory",
    "animate",
    "atlas",
    "attractor_atlas",
    "attractors",
    "basin_atlas",
    "find_orbit",
    "flow_map",
    "from_physical",
    "optimize",
    "optimize_along",
    "simulate",
    "stroboscopic_map",
    "wrap_angle",
]
