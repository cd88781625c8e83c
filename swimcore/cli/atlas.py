"""The atlas command: ``python -m swimcore atlas`` (swimcore.maps.atlas)."""

import contextlib
import sys
import warnings

from ..common import outputs, validate
from ..maps.atlas import _attractor_atlas, _basin_atlas, _orbit_atlas
from ..maps.grid import BRANCHES, CLI_NAMES, MAX_POINTS
from ..maps.runner import NO_WORKER_TIMEOUT_S


def add_parser(sub):
    """The ``atlas`` subcommand (added to the parser of cli.py)."""
    p = sub.add_parser(
        "atlas", description="stability atlas over (beta, omega) [and gamma], to NetCDF"
    )
    p.add_argument(
        "--gamma",
        type=float,
        nargs="+",
        required=True,
        metavar="G",
        help="static field gamma = c h / k: one value, or several (a gamma axis)",
    )
    p.add_argument(
        "--beta",
        type=float,
        nargs=2,
        default=(0.5, 6.0),
        metavar=("A", "B"),
        help="range of the oscillating field amplitude beta (default 0.5 6)",
    )
    p.add_argument(
        "--omega",
        type=float,
        nargs=2,
        default=(0.5, 20.0),
        metavar=("A", "B"),
        help="range of the forcing frequency omega (default 0.5 20)",
    )
    p.add_argument(
        "--grid",
        type=int,
        nargs="+",
        default=(200, 200),
        metavar="N",
        help=f"grid points: N x N, or N M (N in beta, M in omega; at most {MAX_POINTS:,} in "
        "all; default 200 200)",
    )
    p.add_argument(
        "--log",
        choices=["beta", "omega"],
        action="append",
        default=[],
        help="logarithmic spacing of that axis (may be repeated)",
    )
    p.add_argument(
        "--tile",
        type=int,
        nargs=2,
        default=None,
        metavar=("TB", "TO"),
        help="grid points per tile, the unit of work and of checkpoints "
        "(default 20 20; 1 1 with --basins)",
    )
    p.add_argument("--out", required=True, help="the NetCDF file (.nc) to write")
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run the tiles on this dask.distributed scheduler (tcp://HOST:PORT); "
        f"without a worker for {NO_WORKER_TIMEOUT_S:g} s the run gives up "
        "(exit 1; --resume goes on)",
    )
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        help="local worker processes (default: all cores; 1: in this process)",
    )
    p.add_argument(
        "--resume", action="store_true", help="reuse the tiles already checkpointed in OUT.tiles/"
    )
    p.add_argument(
        "--plot",
        metavar="PNG",
        help="also draw the regime map here (.png, .pdf, .svg; not with --basins)",
    )
    p.add_argument(
        "--basins",
        type=int,
        metavar="N",
        default=None,
        help="basin-share atlas instead: an N x N grid of initial conditions "
        f"per point, N at most {validate.MAX_GRID} (use a coarse --grid; "
        "with --model over (theta, phi_1), the other joints straight)",
    )
    p.add_argument(
        "--attractors",
        type=int,
        metavar="N",
        default=None,
        help="attractor atlas instead (swimcore.attractors at every point, "
        "docs/attractors.md): an N x N grid of initial conditions per point "
        "(use a coarse --grid; with --model, a two-link model)",
    )
    p.add_argument("--json", action="store_true", help="print a JSON summary")
    p.set_defaults(func=cmd_atlas)
    return p


@contextlib.contextmanager
def _warnings_on_stderr(prog):
    """Warnings as one line each on stderr, as they happen."""

    def show(message, category, filename, lineno, file=None, line=None):
        print(f"{prog}: warning: {message}", file=sys.stderr, flush=True)

    with warnings.catch_warnings():
        warnings.showwarning = show
        yield


def cmd_atlas(args):
    from ..dynamics.nlink import as_model

    model = as_model(args.model)  # None: the paper's
    chain = not model.is_paper
    if args.basins is not None and args.attractors is not None:
        raise ValueError("--basins and --attractors are two atlases: give one of them")
    for flag, given in (("--basins", args.basins), ("--attractors", args.attractors)):
        if given is not None and args.plot is not None:
            raise ValueError(
                f"--plot draws the regime map of the orbit atlas; the {flag} atlas has none"
            )
    common = dict(
        gamma=args.gamma,
        beta=tuple(args.beta),
        omega=tuple(args.omega),
        grid=tuple(args.grid),
        log=tuple(args.log),
        out=args.out,
        scheduler=args.scheduler,
        workers=args.workers,
        resume=args.resume,
        progress=not args.json,
        checkpoint=None,
        keep_tiles=False,
        names=CLI_NAMES,
        model=model if chain else None,
    )
    with _warnings_on_stderr("python -m swimcore atlas"):
        if args.attractors is not None:
            ds = _attractor_atlas(
                basin_grid=(args.attractors, args.attractors),
                tile=tuple(args.tile or (1, 1)),
                search={},
                **{**common, "names": {**CLI_NAMES, "grid_of_initial_conditions": "--attractors"}},
            )
        elif args.basins is not None:
            ds = _basin_atlas(
                basin_grid=args.basins,
                tile=tuple(args.tile or (1, 1)),
                max_periods=200,
                capture=1e-3,
                rtol=1e-7,
                **common,
            )
        else:
            ds = _orbit_atlas(
                tile=tuple(args.tile or (20, 20)), plot=args.plot, settings={}, **common
            )
    kind = (
        "attractors"
        if args.attractors is not None
        else "basins"
        if args.basins is not None
        else "orbits"
    )
    summary = {
        "out": args.out,
        "kind": kind,
        **({"model": model.name, "n_links": model.n_links} if chain else {}),
        "seconds": ds.attrs["seconds"],
        "tiles": ds.attrs["tiles"],
        "tiles_reused": ds.attrs["tiles_reused"],
    }
    if kind == "attractors":
        summary.update(types_found=ds.attrs["types_found"], summary=ds.attrs["summary"])
    for b in BRANCHES:
        if f"{b}_converged_fraction" in ds.attrs:
            summary[f"{b}_converged_fraction"] = ds.attrs[f"{b}_converged_fraction"]
    if args.plot:
        summary["plot"] = args.plot
    if args.json:
        print(outputs.dumps(summary))
    else:
        extra = "".join(
            f", {k.split('_')[0]} converged at {100 * v:.2f} %"
            for k, v in summary.items()
            if k.endswith("converged_fraction")
        )
        print(
            f"wrote {args.out}: {summary['tiles']} tiles ({summary['tiles_reused']} reused) "
            f"in {summary['seconds']:.1f} s{extra}"
        )
        if args.plot:
            print(f"wrote {args.plot}")
        if kind == "attractors":
            print(summary["summary"])
    # the attractor atlas did not succeed where no initial condition at any point was
    # classified (docs/design.md, 'Interfaces': exit status 1)
    if kind == "attractors" and bool((ds["share_not_classified"] == 1.0).all()):
        return 1
    return 0
