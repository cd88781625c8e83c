"""The animate and explore commands: ``python -m swimcore animate`` and ``explore``
(swimcore.visual)."""

import sys
import time

from ..model.params import Params


def add_parsers(sub, add_params):
    """The ``animate`` and ``explore`` subcommands (added to the parser of cli/__init__.py;
    their --model is the common one)."""
    from ..visual.animation import MAX_FRAMES
    from ..visual.explorer import CHAIN_GRID, DEFAULT_ATLAS

    p = sub.add_parser(
        "animate", description="the swimmer moving over a few periods (GIF, MP4 or HTML)"
    )
    add_params(p)
    p.add_argument(
        "--branch",
        choices=["forward", "backward", "both"],
        required=True,
        help="the symmetric orbit: forward (theta mean 0), backward (theta mean pi), or both "
        "side by side on one time axis",
    )
    p.add_argument("--periods", type=float, default=3.0, help="forcing periods shown (default 3)")
    p.add_argument(
        "--fps", type=float, default=24.0, help="frames a second when played (default 24)"
    )
    p.add_argument(
        "--frames-per-period",
        type=int,
        default=40,
        help=f"frames per forcing period (default 40; at most {MAX_FRAMES} frames in all)",
    )
    p.add_argument(
        "--from-rest",
        action="store_true",
        help="start from the static equilibrium (the approach to the orbit shows)",
    )
    p.add_argument("--dpi", type=float, default=100.0, help="pixels per inch (default 100)")
    p.add_argument(
        "--out",
        required=True,
        help="the file: .gif (Pillow), .mp4 (H.264, imageio-ffmpeg's ffmpeg) or .html "
        "(self-contained JavaScript)",
    )
    p.set_defaults(func=cmd_animate)

    p = sub.add_parser(
        "explore", description="the explorer page of an atlas: one offline HTML file"
    )
    p.add_argument(
        "--atlas",
        metavar="FILE.nc",
        help="an orbit atlas (the atlas command's NetCDF, any model's); default: a coarse "
        f"one computed now ({DEFAULT_ATLAS['grid'][0]} x {DEFAULT_ATLAS['grid'][1]} "
        f"(beta, omega) points at gamma {', '.join(map(str, DEFAULT_ATLAS['gamma']))}, "
        f"of the paper's model, or {CHAIN_GRID['grid'][0]} x {CHAIN_GRID['grid'][1]} of "
        "another of --model)",
    )
    p.add_argument("--out", required=True, help="the page (.html)")
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        help="local worker processes of the default atlas (default: all cores)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_explore)


def cmd_animate(args):
    from ..visual.animation import animate, check, output, save

    out = output("--out", args.out)
    check(args.periods, args.fps, args.frames_per_period, args.branch, args.flags)
    p = Params(args.beta, args.gamma, args.omega)
    t0 = time.perf_counter()
    anim = animate(
        p,
        args.branch,
        args.model,
        args.periods,
        args.fps,
        args.from_rest,
        args.frames_per_period,
        args.dpi,
    )
    for note in anim.motion.notes:
        print(f"python -m swimcore animate: {note}", file=sys.stderr)
    save(anim, out)
    print(
        f"wrote {out}: {len(anim.motion.t)} frames, {out.stat().st_size / 1e6:.2f} MB, in "
        f"{time.perf_counter() - t0:.1f} s"
    )
    return 0


def cmd_explore(args):
    from ..common import validate
    from ..dynamics.nlink import as_model
    from ..visual.explorer import explorer, output, read_atlas

    out = output("--out", args.out)
    if args.workers is not None:
        validate.integer("--workers", args.workers, 0, 256)
    atlas = read_atlas("--atlas", args.atlas) if args.atlas else None
    model = None if args.model is None else as_model(args.model, "--model")
    t0 = time.perf_counter()
    path, data = explorer(atlas, out, model=model, progress=not args.quiet, workers=args.workers)
    cells = len(data["beta"]) * len(data["omega"]) * len(data["gammas"])
    print(
        f"wrote {path}: {cells} atlas points, {out.stat().st_size / 1e6:.2f} MB, in "
        f"{time.perf_counter() - t0:.1f} s"
    )
    return 0
