"""The attractors command: ``python -m swimcore attractors`` (swimcore.maps.attractors)."""

from ..common import outputs
from ..maps.attractors import Search, attractors
from ..model.params import Params

DEFAULTS = Search()


def add_parser(sub):
    """The ``attractors`` subcommand (added to the parser of cli/__init__.py)."""
    from . import _add_params

    p = sub.add_parser(
        "attractors", description="every attractor of the stroboscopic map with its basin share"
    )
    _add_params(p)
    p.add_argument(
        "--grid",
        type=int,
        nargs="+",
        default=DEFAULTS.grid,
        metavar="N",
        help="initial conditions: N x N, or N M (N values of theta(0), M of phi(0)) in "
        f"[-pi, pi], both ends included (default {DEFAULTS.grid[0]} "
        f"{DEFAULTS.grid[1]})",
    )
    p.add_argument(
        "--transient",
        type=int,
        default=DEFAULTS.transient,
        help="most periods a trajectory is followed before it must recur "
        f"(default {DEFAULTS.transient})",
    )
    p.add_argument(
        "--k-max",
        type=int,
        default=DEFAULTS.k_max,
        help=f"largest period k searched (default {DEFAULTS.k_max})",
    )
    p.add_argument(
        "--tol",
        type=float,
        default=DEFAULTS.tol,
        help=f"recurrence tolerance |F^k(z) - z|, radians (default {DEFAULTS.tol:g})",
    )
    p.add_argument(
        "--record",
        type=int,
        default=DEFAULTS.record,
        help="periods recorded of a trajectory still moving after the transient "
        f"(default {DEFAULTS.record})",
    )
    p.add_argument(
        "--lyapunov-periods",
        type=int,
        default=DEFAULTS.lyapunov_periods,
        help=f"periods of the Lyapunov exponent's estimate (default {DEFAULTS.lyapunov_periods})",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_attractors)
    return p


def cmd_attractors(args):
    p = Params(args.beta, args.gamma, args.omega)
    # a two-link model of --model: its map (strobe.ModelMap), as attractors() chooses it
    r = attractors(
        p,
        model=args.model,
        grid=tuple(args.grid),
        transient=args.transient,
        k_max=args.k_max,
        tol=args.tol,
        record=args.record,
        lyapunov_periods=args.lyapunov_periods,
    )
    d = r.to_dict()
    if args.json:
        print(outputs.dumps(d))
    else:
        print(d["summary"])
        for a in d["attractors"]:
            what = a["type"] + (f" k = {a['k']}" if a["type"] != "period-1" and "k" in a else "")
            if a["type"] == "period-1":
                kind = "symmetric" if a["symmetric"] else "asymmetric"
                what += f" ({a['branch']}, {kind})" if a["branch"] else f" ({kind})"
            if "winding" in a and a["type"] in ("tumbling", "quasi-periodic"):
                what += f", winding {a['winding']:.6g} per period"
            if "exponent" in a:
                what += f", Lyapunov exponent {a['exponent']:.4g} +- {a['exponent_error']:.1g}"
            if "points" in a and a["type"] != "quasi-periodic" and a["type"] != "chaotic":
                what += (
                    f", z = ({a['points'][0][0]:.8f}, {a['points'][0][1]:.8f}), log "
                    f"|multipliers| {a['log_multipliers'][0]:.6g}, "
                    f"{a['log_multipliers'][1]:.6g}"
                )
            print(f"  {what}: basin share {100 * a['basin_share']:.2f} %")
        for why, share in d["coverage"]["not_classified"].items():
            print(f"  not classified: {100 * share:.2f} % ({why})")
    return 1 if d["coverage"]["not_classified_share"] == 1.0 else 0
