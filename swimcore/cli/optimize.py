"""python -m swimcore optimize: the best (stable) gait over field and model parameters
(docs/optimize.md; the model's own with --model, docs/models.md)."""

import numpy as np

from ..bifurcations.optimize import MARGIN, OBJECTIVES, optimize, optimize_along
from ..common import outputs, validate
from ..dynamics.nlink import as_model
from ..model.registry import PARAMETERS, check_box
from . import MODEL_HELP, _model


def add_parser(sub):
    p = sub.add_parser(
        "optimize",
        description="the fastest (or most efficient) gait within bounds, optionally stable",
    )
    p.add_argument(
        "--objective",
        choices=OBJECTIVES,
        required=True,
        help="speed |V|, displacement |X| = |V| T, or Lighthill's efficiency c_t L V^2 / <P>",
    )
    p.add_argument(
        "--over",
        nargs="+",
        required=True,
        metavar="NAME",
        help=f"the parameters optimised ({', '.join(PARAMETERS)} and, with "
        f"--model, the model's own: lengths[1], stiffness[1], "
        f"magnetization[0], magnetization_angle[0], drag_ratio, "
        f"ellipticity, ...)",
    )
    p.add_argument(
        "--bounds",
        nargs="+",
        type=float,
        required=True,
        metavar="LO HI",
        help="LO HI for each --over parameter, in its order",
    )
    for name in PARAMETERS:
        p.add_argument(
            f"--{name}",
            type=float,
            default=None,
            metavar=name[0].upper(),
            help=f"{PARAMETERS[name].meaning} (held fixed)",
        )
    p.add_argument(
        "--branch",
        choices=["forward", "backward"],
        required=True,
        help="the symmetric orbit: forward (theta mean 0) or backward (theta mean pi)",
    )
    p.add_argument(
        "--stable", action="store_true", help="only stable orbits: log spectral radius <= -MARGIN"
    )
    p.add_argument(
        "--margin",
        type=float,
        default=MARGIN,
        metavar="M",
        help=f"the stability margin (default {MARGIN:g})",
    )
    p.add_argument(
        "--grid",
        type=int,
        default=6,
        metavar="N",
        help="N points per parameter in the grid of starts (default 6)",
    )
    p.add_argument(
        "--starts",
        type=int,
        default=3,
        metavar="N",
        help="optimise from the N best local maxima of the grid (default 3)",
    )
    p.add_argument(
        "--along",
        nargs=3,
        metavar=("NAME", "FROM", "TO"),
        help="trace the optimum as NAME goes from FROM to TO (with --points): a field "
        "parameter or one of the model's own (lengths[1], drag_ratio, ...)",
    )
    p.add_argument(
        "--points",
        type=int,
        default=None,
        metavar="N",
        help="values of the --along parameter (default 10)",
    )
    p.add_argument(
        "--model",
        metavar="FILE",
        default=None,
        help=MODEL_HELP + "; its own parameters may be optimised (--over)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_optimize)


def _options(args):
    return {
        "branch": args.branch,
        "stable": args.stable,
        "model": _model(args),
        "margin": validate.nonnegative("--margin", args.margin),
        "grid": validate.integer("--grid", args.grid, 2, 50),
        "starts": validate.integer("--starts", args.starts, 1, 100),
    }


def cmd_optimize(args):
    fixed = {n: getattr(args, n) for n in PARAMETERS if getattr(args, n) is not None}
    opts = _options(args)
    if args.along is None:
        if args.points is not None:
            raise ValueError("--points needs --along")
        over, lo, hi, fixed = check_box(
            args.over,
            args.bounds,
            fixed,
            "--over",
            "--bounds",
            "--{}",
            model=as_model(opts["model"]),
        )
        r = optimize(args.objective, over, list(zip(lo, hi)), fixed, **opts)
        print(outputs.dumps(r.to_dict()) if args.json else _format(r, args))
        return 0 if r.converged else 1
    name, a, b = args.along
    model = as_model(opts["model"])
    known = (*PARAMETERS, *model.model_parameter_names)
    if name not in known:
        raise ValueError(f"--along: unknown parameter {name!r} (known: {', '.join(known)})")
    if name in args.over or name in fixed:
        raise ValueError(f"--along {name}: it is optimised (--over) or held fixed (--{name})")
    lo_hi = validate.interval(
        "--along FROM TO", (_float("--along FROM", a), _float("--along TO", b))
    )
    points = validate.integer("--points", 10 if args.points is None else args.points, 1, 1000)
    values = np.linspace(*lo_hi, points)
    over, lo, hi, _ = check_box(
        args.over,
        args.bounds,
        {**fixed, name: lo_hi[0]} if name in PARAMETERS else fixed,
        "--over",
        "--bounds",
        "--{}",
        model=model,
    )
    rs, changes = optimize_along(
        name, values, args.objective, over, list(zip(lo, hi)), fixed, **opts
    )
    if args.json:
        print(
            outputs.dumps(
                {
                    "along": name,
                    "values": [float(v) for v in values],
                    "optima": [r.to_dict() for r in rs],
                    "stability_changes": changes,
                }
            )
        )
    else:
        print(
            f"{args.objective} optimum of the {args.branch} orbit over {', '.join(over)} "
            f"against {name}{' (stable)' if args.stable else ''}:"
        )
        for v, r in zip(values, rs):
            where = ", ".join(f"{n} = {r.params[n]:.6g}" for n in over)
            print(
                f"  {name} = {v:<10.6g} {args.objective} = {r.value:<12.8g} at {where}; "
                f"active: {', '.join(r.active) or 'none'}"
                + ("" if r.converged else f"  [{r.message}]")
            )
        for c in changes:
            print(
                f"  the stability constraint becomes {c['stability']} between {name} = "
                f"{c['between'][0]:.6g} and {c['between'][1]:.6g}"
            )
    return 0 if all(r.converged for r in rs) else 1


def _float(name, text):
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"{name} must be a number, got {text!r}") from None


def _format(r, args):
    o = r.orbit
    stable = f", stable (log spectral radius <= {-args.margin:g})" if args.stable else ""
    eta = (
        f"{r.efficiency:.8g}"
        if np.isfinite(r.efficiency)
        else "not computed (the field's power: the paper's model only)"
    )
    lines = [
        f"{r.objective} optimum of the {args.branch} orbit over {', '.join(args.over)}{stable}",
        f"  {r.message}",
        f"  V = {o.V:.10g}, X = {o.X:.10g}, efficiency = {eta}, period T = {o.period:.8g}",
        f"  log spectral radius {o.log_spectral_radius:.8g} "
        f"({'stable' if o.stable else 'unstable'}), z0 = "
        f"({', '.join(f'{v:.10f}' for v in o.z0)})",
        f"  active: {', '.join(r.active) or 'none'}",
    ]
    if r.stability_multiplier is not None:
        lines.append(
            f"  stability multiplier {r.stability_multiplier:.6g} ({r.objective} "
            f"gained per unit of log spectral radius allowed)"
        )
    lines.append(f"  {r.starts} starts, {r.orbits_solved} orbits solved, {r.seconds:.1f} s")
    return "\n".join(lines)
