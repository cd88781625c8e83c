"""python -m swimcore: the command line (DESIGN.md, 'Interfaces')."""
import argparse
import json
import sys

from .orbits import find_orbit
from .params import Params


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        print(f"{self.prog}: error: {message} (see --help)", file=sys.stderr)
        sys.exit(2)


def _add_params(p, skip=()):
    for name in ("beta", "gamma", "omega"):
        if name not in skip:
            p.add_argument(f"--{name}", type=float, required=True, metavar=name[0].upper())


def _format_orbit(o):
    mult = ", ".join(f"{m.real:.6g}{m.imag:+.3g}j" for m in o.multipliers)
    lines = [
        f"{o.branch} orbit at beta={o.params.beta:g}, gamma={o.params.gamma:g}, "
        f"omega={o.params.omega:g}: {'converged' if o.converged else 'NOT CONVERGED'} "
        f"({o.message}, {o.iterations} iterations, residual {o.residual:.2e})",
        f"  z0 = (theta, phi) = ({o.z0[0]:.10f}, {o.z0[1]:.10f})",
        f"  mean (theta, phi) = ({o.theta_mean:.8f}, {o.phi_mean:.8f})",
        f"  V = {o.V:.10g}, X = {o.X:.10g}, period T = {o.period:.8g}",
        f"  Floquet multipliers: {mult}; spectral radius {o.spectral_radius:.8g} -> "
        f"{'stable' if o.stable else 'unstable'}",
    ]
    return "\n".join(lines)


def cmd_orbit(args):
    p = Params(args.beta, args.gamma, args.omega)
    guess = None if args.guess is None else tuple(args.guess)
    o = find_orbit(p, branch=args.branch, guess=guess, method=args.method, tol=args.tol)
    print(json.dumps(o.to_dict()) if args.json else _format_orbit(o))
    return 0 if o.converged else 1


def build_parser():
    parser = _Parser(prog="python -m swimcore",
                     description="Periodic orbits, stability and speed of the two-link "
                                 "magnetic microswimmer.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    p = sub.add_parser("orbit", help="find a periodic orbit and its Floquet multipliers")
    _add_params(p)
    p.add_argument("--branch", choices=["forward", "backward"], required=True)
    p.add_argument("--method", choices=["symmetric", "periodic"], default="symmetric",
                   help="half-period symmetry condition (default) or F(z) = z")
    p.add_argument("--guess", type=float, nargs=2, metavar=("THETA0", "PHI0"))
    p.add_argument("--tol", type=float, default=1e-10, help="Newton residual tolerance")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_orbit)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ValueError as exc:
        print(f"{parser.prog} {args.command}: error: {exc}", file=sys.stderr)
        return 2
