"""python -m swimcore: the command line (docs/design.md, 'Interfaces').

One parser with every command's options and their checks beside the commands that share
them (the groups' own modules hold their runners): it reads best whole."""

import argparse
import re
import sys
from pathlib import Path

from ..common import outputs, validate
from ..dynamics.family import find_orbit
from ..dynamics.orbits import ACCURACY
from ..model.params import PARAM_NAMES as PARAMS
from ..model.params import Params
from . import exits
from .basins import cmd_basins

#: how long ``reproduce --quick`` takes (the README states the same)
QUICK_TIME = "about 80 s on a 2-core machine, numba's cache warm"


#: a negative number as a value, not an option: argparse's own rule takes only -12 and -1.5,
#: so that "--grid -1 -1e+16" would end in "unrecognized arguments: -1e+16", not naming --grid
NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.I)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def error(self, message):
        print(f"{self.prog}: error: {message} (see --help)", file=sys.stderr)
        sys.exit(2)

    def parse_args(self, args=None, namespace=None):
        """As argparse, but words left over (``--guess 1 2 3``) are the error of the
        subcommand that was given, in its name (argparse reports them at the top)."""
        args, extra = self.parse_known_args(args, namespace)
        if extra:
            commands = getattr(self, "commands", {})
            commands.get(getattr(args, "command", None), self).error(
                f"unrecognized arguments: {' '.join(extra)}"
            )
        return args


def _flags(parser):
    """{Python argument name: flag} of a subcommand: each option's dest (``step_max`` ->
    ``--step-max``), and the ``flags`` default where the API's name differs."""
    flags = {
        a.dest: a.option_strings[-1]
        for a in parser._actions
        if a.option_strings and a.dest != "help"
    }
    return {**flags, **(parser.get_default("flags") or {})}


#: what each parameter is (Section 2), for the options' help
PARAM_HELP = {
    "beta": "oscillating field amplitude beta = b h / k (dimensionless)",
    "gamma": "static field gamma = c h / k (dimensionless)",
    "omega": "forcing frequency omega = Omega t_k (dimensionless, > 0)",
}
BRANCH_HELP = "the symmetric orbit: forward (theta mean 0) or backward (theta mean pi)"
MODEL_HELP = (
    "a model file (TOML, docs/models.md; default: the paper's two-link model), "
    "derived and compiled into the per-user cache on first use"
)
OWN_HELP = (
    "beta, gamma, omega, or one of the model's own (docs/models.md: lengths[1], "
    "stiffness[1], magnetization[0], magnetization_angle[0], drag_ratio, "
    "ellipticity, ...)"
)
VARY_HELP = "the parameter continued in: " + OWN_HELP
#: the commands that run any model of the family (the others: the paper's only, so far)
MODEL_COMMANDS = (
    "orbit",
    "continue",
    "transition",
    "curve",
    "atlas",
    "basins",
    "hb",
    "optimize",
    "attractors",
    "animate",
    "explore",
)


def _add_params(p, required=True):
    for name in PARAMS:
        p.add_argument(
            f"--{name}",
            type=float,
            required=required,
            metavar=name[0].upper(),
            help=PARAM_HELP[name] + ("" if required else "; the two not varied are required"),
        )


def _fixed_params(args, value, given_by):
    """Params with the varied one at ``value`` (the option ``given_by``); the two others
    (all three, where --vary is a model parameter) must be given."""
    vals = {}
    for name in PARAMS:
        v = getattr(args, name)
        if name == args.vary:
            if v is not None:
                raise ValueError(
                    f"--{name} is the varied parameter: leave it out, {given_by} gives its value"
                )
            v = value
        elif v is None:
            raise ValueError(f"--{name} is required (it is held fixed)")
        vals[name] = v
    return Params(**vals)


def _format_multipliers(o):
    """The Floquet line: the multipliers where representable and moderate, otherwise the
    logs of their moduli; nothing for an orbit that did not converge."""
    if not o.converged:
        return "  Floquet multipliers: none (not converged)"
    logs = ", ".join(f"{v:.10g}" for v in o.log_multipliers)
    if "log_multipliers" in o.inaccurate:
        logs += f" (INACCURATE: error estimate {o.log_multipliers_error:.1e})"
    verdict = o.stability + (
        f" (|rho - 1| within the stability margin {o.stability_margin:.1e}: not decided)"
        if o.stability == "marginal"
        else ""
    )
    if all(abs(v) < 50 for v in o.log_multipliers):
        mult = ", ".join(f"{m.real:.6g}{m.imag:+.3g}j" for m in o.multipliers)
        return (
            f"  Floquet multipliers: {mult}; spectral radius {o.spectral_radius:.8g} -> "
            f"{verdict}\n  log |multipliers| = {logs}"
        )
    return (
        f"  Floquet multipliers: log |mu| = {logs} (log spectral radius "
        f"{o.log_spectral_radius:.10g}) -> {verdict}"
    )


def _format_orbit(o):
    detail = "" if o.message == "converged" else f"{o.message}, "
    names = ", ".join(getattr(o, "state_names", None) or ("theta", "phi"))
    means = o.z_mean if getattr(o, "z_mean", None) is not None else (o.theta_mean, o.phi_mean)
    model = (
        f" of model {o.model.name!r} ({o.model.n_links} links)"
        if getattr(o, "model", None) is not None
        else ""
    )
    speed = f"V = {o.V:.10g}, X = {o.X:.10g}"
    if "V" in o.inaccurate:
        speed = (
            f"V = {o.V:.3g} +- {o.V_error:.1g}, X = {o.X:.3g} +- {o.X_error:.1g} "
            f"(INACCURATE: error estimate above {100 * ACCURACY:g} % of the value)"
        )
    lines = [
        f"{o.branch} orbit{model} at beta={o.params.beta:g}, gamma={o.params.gamma:g}, "
        f"omega={o.params.omega:g}: {'converged' if o.converged else 'NOT CONVERGED'} "
        f"({detail}{o.iterations} iterations, residual {o.residual:.2e})",
        f"  z0 = ({names}) = ({', '.join(f'{v:.10f}' for v in o.z0)})",
        f"  mean ({names}) = ({', '.join(f'{v:.8f}' for v in means)})",
        f"  {speed}, period T = {o.period:.8g}",
        _format_multipliers(o),
        f"  shooting segments: {o.segments}",
    ]
    return "\n".join(lines)


def _model(args, paper_only=None):
    """The model of --model (None where not given); another than the paper's only for the
    commands that run it (MODEL_COMMANDS), and not with their option ``paper_only``."""
    if args.model is None:
        return None
    from ..dynamics.nlink import as_model

    model = as_model(args.model)
    if paper_only and not model.is_paper:
        raise ValueError(f"{paper_only}: the paper's model's only so far, not {model.name!r}")
    if not model.is_paper and args.command not in MODEL_COMMANDS:
        raise ValueError(
            f"--model: {args.command} runs the paper's model only so far; "
            f"model {model.name!r} ({model.n_links} links) runs with "
            f"{', '.join(MODEL_COMMANDS)}"
        )
    return model


def cmd_orbit(args):
    p = Params(args.beta, args.gamma, args.omega)
    model = _model(args)
    guess = None
    if args.guess is not None:
        names = ("theta", "phi") if model is None else model.state_names
        if len(args.guess) != len(names):
            raise ValueError(
                f"--guess takes the {len(names)} values ({', '.join(names)}) of "
                + ("the paper's model" if model is None else f"model {model.name!r}")
                + f", got {len(args.guess)}"
            )
        guess = tuple(args.guess)
    o = find_orbit(
        p, branch=args.branch, guess=guess, method=args.method, tol=args.tol, model=model
    )
    print(outputs.dumps(o.to_dict()) if args.json else _format_orbit(o))
    return 0 if o.converged else 1


def _varied_model(args, settings, paper_only=None):
    """The model to run with: that of --model (None: the paper's path; ``paper_only`` as
    _model's) or, where a parameter named in ``settings`` -- (flag, name, value, given_by):
    --vary or --over, its value from --from or --near -- is one of the model's own (the
    paper's model's too), the model with it at that value; one-line errors naming the flag
    (a name neither the field's nor the model's) and ``given_by`` (outside the model's
    domain)."""
    from ..bifurcations.chain import as_chain, model_value

    model = _model(args, paper_only)
    own = [s for s in settings if s[1] not in PARAMS]
    if not own:
        return model
    chain = as_chain(model, own[0][1])
    values = {}
    for flag, name, value, given_by in own:
        validate.choice(flag, name, PARAMS + chain.model_parameter_names)
        values[name] = model_value(chain, name, value, given_by)
    return chain.with_values(values)


def cmd_continue(args):
    from ..bifurcations.asymmetric import switch_branches
    from ..bifurcations.branches import continue_branch

    start = validate.param_value("from", args.vary, getattr(args, "from"))
    validate.range_end("to", args.vary, args.to, start)
    out = (
        validate.output_file("--out", args.out, (".json", ".npz")) if args.out is not None else None
    )
    model = _varied_model(args, [("vary", args.vary, start, "from")])
    p = _fixed_params(args, start, "--from")
    b = continue_branch(
        p,
        args.vary,
        args.to,
        args.branch,
        max_points=args.max_points,
        step_max=args.step_max,
        model=model,
    )
    branches = [b]
    if args.switch:
        for sp in b.special_points:
            # a pitchfork where earlier asymmetric branches already ended gives them again
            ends = [
                x.special_points[-1]["value"]
                for x in branches[1:]
                if x.special_points and x.special_points[-1].get("rejoins")
            ]
            if sp["type"] == "pitchfork" and not any(abs(e - sp["value"]) < 1e-8 for e in ends):
                branches += switch_branches(b, sp, model=model)[:2]
    if out is not None:
        # with --switch, one file per branch: OUT, then OUT's stem + ".<label>-<n>"
        written = []
        for i, br in enumerate(branches):
            path = (
                out
                if i == 0
                else out.with_name(f"{out.stem}.{br.label}-{(i + 1) // 2}{out.suffix}")
            )
            with outputs.atomic_file(path) as tmp:
                br.save(tmp)
            written.append(path)
        _remove_stale_branch_files(out, written)
    if args.json:
        d = b.to_dict()
        if args.switch:
            d["asymmetric_branches"] = [x.to_dict() for x in branches[1:]]
        print(outputs.dumps(d))
        return 0
    for br in branches:
        marginal = int((br.stability == "marginal").sum())
        inaccurate = sum("V" in br.inaccurate(i) for i in range(len(br)))
        print(
            f"{br.label} branch in {br.vary} from {br.values[0]:.8g} to {br.values[-1]:.8g}: "
            f"{len(br)} points ({br.stop_reason}); stable at {int(br.stable.sum())} of them"
            + (f", marginal at {marginal}" if marginal else "")
            + (
                f"; V INACCURATE (error estimate above {100 * ACCURACY:g} %) at {inaccurate}"
                if inaccurate
                else ""
            )
        )
        if br.formulation_switch is not None:
            sw = br.formulation_switch
            print(
                f"  shot on the full period from {br.vary} = {sw['at']:.10g} on (not a "
                f"bifurcation): {sw['reason']}"
            )
        for sp in br.special_points:
            extra = f", {sp['criticality']}" if "criticality" in sp else ""
            print(f"  {sp['type']} at {br.vary} = {sp['value']:.10f}{extra}")
    if out is not None:
        print(
            f"wrote {out}"
            + (
                f" and {len(branches) - 1} asymmetric branch files beside it"
                if len(branches) > 1
                else ""
            )
        )
    return 0


def _remove_stale_branch_files(out, written):
    """Remove the asymmetric branch files an earlier run to ``out`` wrote beside it
    (OUT's stem + ".asymmetric+-<n>" / ".asymmetric--<n>" + its suffix) that this run did
    not write again: left, they would pass for this run's branches.  Nothing else."""
    own = re.compile(rf"{re.escape(out.stem)}\.asymmetric[+-]-\d+{re.escape(out.suffix)}")
    names = {p.name for p in written}
    for f in (out.parent if str(out.parent) else Path(".")).iterdir():
        if own.fullmatch(f.name) and f.name not in names and f.is_file() and not f.is_symlink():
            f.unlink()


def cmd_curve(args):
    from ..bifurcations.curves import transition_curve

    if args.over == args.vary:
        raise ValueError("--over must differ from --vary")
    start = validate.param_value("from", args.over, getattr(args, "from"))
    validate.range_end("to", args.over, args.to, start)
    validate.param_value("near", args.vary, args.near)
    out = validate.output_file("--out", args.out, (".json",)) if args.out is not None else None
    model = _varied_model(
        args,
        [
            ("vary", args.vary, args.near, "near"),
            ("over", args.over, getattr(args, "from"), "from"),
        ],
    )
    vals = {name: getattr(args, name) for name in PARAMS}
    for name, given_by in ((args.vary, "--near"), (args.over, "--from")):
        if vals.get(name) is not None:
            raise ValueError(f"--{name} is continued: leave it out, {given_by} gives its value")
    missing = [n for n in PARAMS if n not in (args.vary, args.over) and vals[n] is None]
    if missing:
        raise ValueError(f"--{missing[0]} is required (it is held fixed)")
    for name, value in ((args.vary, args.near), (args.over, getattr(args, "from"))):
        if name in PARAMS:
            vals[name] = value
    c = transition_curve(
        Params(**vals),
        args.vary,
        args.over,
        args.to,
        near=args.near,
        branch=args.branch,
        kind=args.kind,
        max_points=args.max_points,
        vary_range=args.vary_range,
        model=model,
        progress=None if args.json else _progress_printer(args.over),
    )
    if out is not None:
        with outputs.atomic_file(out) as tmp:
            c.save(tmp)
    if args.json:
        print(outputs.dumps(c.to_dict()))
        return 0
    x, y = c.arrays()
    print(
        f"{c.kind} curve of the {c.branch} orbit in ({args.over}, {args.vary}), "
        f"{', '.join(f'{k} = {v:g}' for k, v in c.fixed.items())}: {len(x)} points, "
        f"{args.over} in [{x.min():.6g}, {x.max():.6g}], {args.vary} in "
        f"[{y.min():.6g}, {y.max():.6g}] ({c.stop_reason})"
    )
    for sp in c.special_points:
        where = ", ".join(f"{k} = {sp[k]:.10g}" for k in (args.over, args.vary))
        extra = f" (in {sp['in']})" if "in" in sp else ""
        print(f"  {sp['type']}{extra} at {where}")
    if out is not None:
        print(f"wrote {out}")
    return 0


def _progress_printer(name):
    def show(n, value):
        if n % 25 == 0:
            print(f"  ... {n} points, {name} = {value:.6g}", file=sys.stderr, flush=True)

    return show


def cmd_transition(args):
    from ..approximations.harmonic import transition_asymptotic, transition_hb
    from ..bifurcations.branches import transition_numeric

    validate.param_value("near", args.vary, args.near)
    model = _varied_model(
        args,
        [("vary", args.vary, args.near, "near")],
        None if args.method == "numeric" else f"--method {args.method}",
    )
    if args.method != "numeric" and args.vary not in PARAMS:
        raise ValueError(
            f"--method {args.method}: beta, gamma or omega only, not the model "
            f"parameter {args.vary} (use --method numeric)"
        )
    p = _fixed_params(args, args.near, "--near")
    if args.method == "numeric":
        r = transition_numeric(p, args.vary, args.near, args.branch, model=model)
        value, kind, ok, why, cross = (
            (None, None, False, "no stability change within 30 % of it", {})
            if r is None
            else (r["value"], r["type"], True, "", r["crossing"])
        )
    else:
        sol = (transition_hb if args.method == "hb" else transition_asymptotic)(
            p, args.vary, args.near
        )
        value, kind, ok, why = sol[0], "pitchfork", bool(sol.converged), sol.message
        cross = {}
    out = {
        "vary": args.vary,
        "value": value if ok else None,
        "method": args.method,
        "type": kind,
        "converged": bool(ok),
        **{k: v for k, v in p.as_dict().items() if k != args.vary},
        **cross,
    }
    if not ok:
        out["type"] = None
        print(
            f"{args.method}: no {kind or 'stability change'} of the {args.branch} orbit "
            f"found near {args.vary} = {args.near:g} ({why})",
            file=sys.stderr,
        )
    if args.json:
        print(outputs.dumps(out))
    elif ok:
        print(f"{args.method}: {kind} of the {args.branch} orbit at {args.vary} = {value:.10f}")
        if cross:
            print(
                f"  multiplier {cross['multiplier']} crosses the unit circle; criticality "
                f"{cross['normal_form_criticality']}"
            )
    return 0 if ok else 1


def cmd_reproduce(args):
    from ..paper.reproduce import check, expectations, output_folder, reproduce

    output_folder("--out", args.out)
    # read now: a bad file fails before the run, and a file inside --out is read as it was
    want = expectations(args.expect) if args.expect else None
    data, checklist = reproduce(args.out, quick=args.quick)
    for c in checklist:  # by id: one sentence may be tested twice
        print(f"{c['verdict']:>16}  {c['id']}: {c['claim']}  [{c['evidence']}]")
    print(f"wrote {args.out}/report.md and the figures in {data['seconds']:.0f} s")
    if args.expect:
        problems = check(args.out, want)
        for pr in problems:
            print(f"check: {pr}", file=sys.stderr)
        if not problems:
            print(
                f"check: the {len(checklist)} verdicts match {args.expect}, and every file "
                f"its manifest"
            )
        return 1 if problems else 0
    return 0


def build_parser():
    parser = _Parser(
        prog="python -m swimcore",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        usage="python -m swimcore [-h] [--version] COMMAND [options]",
        epilog="python -m swimcore COMMAND --help: the options of one command.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {outputs.version()}")
    # the commands are listed by group in the description (below), not by argparse
    sub = parser.add_subparsers(
        dest="command",
        required=True,
        parser_class=_Parser,
        prog=parser.prog,
        metavar="COMMAND",
        help=argparse.SUPPRESS,
    )
    p = sub.add_parser("orbit", description="find a periodic orbit and its Floquet multipliers")
    _add_params(p)
    p.add_argument("--branch", choices=["forward", "backward"], required=True, help=BRANCH_HELP)
    p.add_argument(
        "--method",
        choices=["symmetric", "periodic"],
        default="symmetric",
        help="half-period symmetry condition (default) or F(z) = z",
    )
    p.add_argument(
        "--guess",
        type=float,
        nargs="+",
        metavar="Z0",
        help="initial state at t = 0, radians: (theta, phi) of two links, (theta, phi_1, "
        "..., phi_{N-1}) of a model of N (default: the static equilibrium, continued from "
        "small beta)",
    )
    p.add_argument(
        "--tol",
        type=float,
        default=None,
        help="Newton residual tolerance (default: 1e-10, or the integration's "
        "noise floor where that is larger)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_orbit)

    p = sub.add_parser("continue", description="continue the symmetric orbit in one parameter")
    p.add_argument("--vary", required=True, metavar="NAME", help=VARY_HELP)
    p.add_argument("--from", type=float, required=True, metavar="A", help="start value of --vary")
    p.add_argument("--to", type=float, required=True, metavar="B", help="end value of --vary")
    _add_params(p, required=False)
    p.add_argument("--branch", choices=["forward", "backward"], required=True, help=BRANCH_HELP)
    p.add_argument(
        "--switch",
        action="store_true",
        help="also continue the asymmetric branches born at each pitchfork",
    )
    p.add_argument(
        "--max-points", type=int, default=500, help="most points on the branch (default 500)"
    )
    p.add_argument(
        "--step-max",
        type=float,
        default=None,
        help="largest pseudo-arclength step (default: from the range, 1/20 of it "
        "or 0.05, whichever is larger)",
    )
    p.add_argument(
        "--out",
        help="save the branch (.json or .npz); with --switch every "
        "branch, one file each: OUT, then OUT's name with "
        "'.asymmetric+-N' / '.asymmetric--N' before the suffix",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_continue)

    p = sub.add_parser(
        "curve",
        description="continue a bifurcation of the symmetric orbit in two parameters (Fig. 3)",
    )
    p.add_argument(
        "--vary",
        required=True,
        metavar="NAME",
        help="the parameter solved for on the curve: " + OWN_HELP,
    )
    p.add_argument(
        "--over",
        required=True,
        metavar="NAME",
        help="the parameter the curve is continued in: " + OWN_HELP,
    )
    p.add_argument("--from", type=float, required=True, metavar="A", help="start value of --over")
    p.add_argument("--to", type=float, required=True, metavar="B", help="end value of --over")
    p.add_argument(
        "--near", type=float, required=True, metavar="X", help="guess for --vary at --over = --from"
    )
    _add_params(p, required=False)
    p.add_argument(
        "--branch",
        choices=["forward", "backward"],
        default="backward",
        help=BRANCH_HELP + " (default backward)",
    )
    p.add_argument(
        "--kind",
        choices=["pitchfork", "fold"],
        default="pitchfork",
        help="the bifurcation followed: pitchfork (a half-period multiplier +1) or "
        "fold (-1) (default pitchfork)",
    )
    p.add_argument(
        "--vary-range",
        type=float,
        nargs=2,
        metavar=("LO", "HI"),
        default=None,
        help="stop where --vary leaves [LO, HI]",
    )
    p.add_argument(
        "--max-points", type=int, default=400, help="most points on the curve (default 400)"
    )
    p.add_argument("--out", help="save the curve (.json)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_curve)

    p = sub.add_parser(
        "transition", description="locate the stability transition of the backward orbit"
    )
    p.add_argument(
        "--vary",
        required=True,
        metavar="NAME",
        help="the parameter in which the transition is located: "
        + OWN_HELP
        + " (a model's own with --method numeric)",
    )
    _add_params(p, required=False)
    p.add_argument(
        "--branch",
        choices=["backward"],
        default="backward",
        help="the orbit (backward, the one that changes stability; the default)",
    )
    p.add_argument(
        "--method",
        choices=["numeric", "hb", "asymptotic"],
        required=True,
        help="numeric: continuation and Floquet multipliers; hb: first-harmonic "
        "balance (Eq. 15); asymptotic: Eq. 20",
    )
    p.add_argument(
        "--near",
        type=float,
        required=True,
        metavar="X",
        help="where to look: a guess of the value of --vary",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_transition)

    p = sub.add_parser(
        "basins", description="basins of attraction of the stable orbits (Fig. 2(c))"
    )
    _add_params(p)
    p.add_argument(
        "--grid",
        type=int,
        nargs="+",
        default=(128,),
        metavar="N",
        help="initial conditions: N x N, or N M (N values of theta(0), M of phi(0)); default 128",
    )
    p.add_argument(
        "--model",
        metavar="FILE",
        default=None,
        help=MODEL_HELP + "; beyond two links over (theta0, phi_1_0), the other joints straight",
    )
    p.add_argument("--out", help="write the picture here (PNG or PDF)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_basins)

    p = sub.add_parser("reproduce", description="all figures and the report of the paper")
    p.add_argument("--out", default="reproduction", help="output folder (default reproduction)")
    p.add_argument(
        "--quick", action="store_true", help=f"coarser grids ({QUICK_TIME}; README.md, Quick start)"
    )
    p.add_argument(
        "--expect",
        help="verdicts.json of a full run: fail when a verdict differs or a figure is missing",
    )
    p.set_defaults(func=cmd_reproduce)

    from .atlas import add_parser as add_atlas_parser

    add_atlas_parser(sub)
    from .optimize import add_parser as add_optimize_parser

    add_optimize_parser(sub)
    from .attractors import add_parser as add_attractors_parser

    add_attractors_parser(sub)
    from .hb import add_parser as add_hb_parser

    add_hb_parser(sub, _add_params, MODEL_HELP, BRANCH_HELP)
    from .visual import add_parsers as add_visual_parsers

    add_visual_parsers(sub, _add_params)
    parser.commands = sub.choices
    for name, command in sub.choices.items():
        if any("--model" in a.option_strings for a in command._actions):
            continue  # its own --model, with what it does with one
        command.add_argument(
            "--model",
            metavar="FILE",
            default=None,
            help=MODEL_HELP
            + (
                ""
                if name in MODEL_COMMANDS
                else "; this command: the paper's model only so far (another is refused, exit 2)"
            ),
        )
    for command in sub.choices.values():
        command.set_defaults(flags=_flags(command))
    parser.description = _listing(sub.choices)
    return parser


#: the commands by the layer of the library they run (docs/design.md, 'Layers')
GROUPS = (
    ("periodic orbits (swimcore.dynamics)", ("orbit",)),
    (
        "bifurcations and optima (swimcore.bifurcations, swimcore.approximations)",
        ("continue", "transition", "curve", "optimize", "hb"),
    ),
    (
        "maps over parameters and initial conditions (swimcore.maps)",
        ("basins", "attractors", "atlas"),
    ),
    ("animations and the explorer page (swimcore.visual)", ("animate", "explore")),
    ("the paper (swimcore.paper)", ("reproduce",)),
)


def _listing(commands):
    """The top-level description: what the tool is, then every command with its one line,
    by group (each command's line is its parser's description)."""
    assert sorted(n for _, names in GROUPS for n in names) == sorted(commands), commands
    width = max(map(len, commands)) + 2
    lines = ["Periodic orbits, stability and speed of the two-link magnetic microswimmer.", ""]
    for title, names in GROUPS:
        lines.append(f"{title}:")
        lines += [f"  {n:<{width}}{commands[n].description}" for n in names]
    return "\n".join(lines)


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)

    def command(args):
        if args.command not in MODEL_COMMANDS:
            _model(args)  # a model the command cannot run: exit 2 first
        return args.func(args)

    return exits.run(f"{parser.prog} {args.command}", command, args)
