"""The hb command: ``python -m swimcore hb``, the numerical harmonic balance of the full
equations (approximations/hbnum.py for the paper's model, Eq. 4; hbchain.py for any other
model of the family, in N dimensions), next to the shooting orbit it approximates."""

import numpy as np

from ..common import outputs
from ..model.params import Params


def add_parser(sub, add_params, model_help, branch_help):
    """The ``hb`` subcommand (added to the parser of cli/__init__.py)."""
    p = sub.add_parser(
        "hb", description="numerical harmonic balance of the symmetric orbit against shooting"
    )
    add_params(p)
    p.add_argument(
        "--harmonics",
        type=int,
        default=8,
        metavar="H",
        help="harmonics of the balance, 1 to 200 (default 8)",
    )
    p.add_argument(
        "--branch",
        choices=["forward", "backward"],
        default="backward",
        help=branch_help + " (default backward)",
    )
    p.add_argument("--model", metavar="FILE", default=None, help=model_help)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_hb, flags={"n_harmonics": "--harmonics"})
    return p


def cmd_hb(args):
    from ..approximations.hbnum import harmonic_balance_orbit
    from ..dynamics.family import find_orbit
    from ..dynamics.nlink import as_model

    p = Params(args.beta, args.gamma, args.omega)
    model = as_model(args.model)  # None: the paper's
    chain = not model.is_paper
    sol = harmonic_balance_orbit(p, args.harmonics, args.branch, model=model if chain else "eq4")
    shot = find_orbit(p, args.branch, model=model)
    names = model.state_names if chain else ("theta", "phi")
    d = (
        sol.to_dict()
        if chain
        else {
            **p.as_dict(),
            "model": "paper",
            "n_links": 2,
            "state_names": list(names),
            "branch": args.branch,
            "n_harmonics": sol.n_harmonics,
            "converged": bool(sol.converged),
            "residual": float(sol.residual),
            "z0": [float(v) for v in sol.z0],
            "coefficients": sol.coefficients.tolist(),
        }
    )
    if shot.converged and sol.converged:
        dz = np.asarray(sol.z0) - shot.z0
        dz[0] = np.remainder(dz[0] + np.pi, 2 * np.pi) - np.pi
        d["shooting_z0"] = [float(v) for v in shot.z0]
        d["max_z0_difference"] = float(np.max(np.abs(dz)))
        d["shooting_V"] = float(shot.V)
    if args.json:
        d.pop("coefficients")
        print(outputs.dumps(d))
    else:
        what = f" of model {model.name!r} ({model.n_links} links)" if chain else ""
        print(
            f"{args.harmonics}-harmonic balance of the {args.branch} orbit{what} at "
            f"beta={p.beta:g}, gamma={p.gamma:g}, omega={p.omega:g}: "
            f"{'converged' if sol.converged else 'not converged'} (residual "
            f"{sol.residual:.2e})"
        )
        print(f"  z0 = ({', '.join(names)}) = ({', '.join(f'{v:.10f}' for v in sol.z0)})")
        if "V" in d:
            print(f"  V = {d['V']:.10f}")
        if "max_z0_difference" in d:
            print(
                f"  shooting: z0 differs by {d['max_z0_difference']:.2e}, V = "
                f"{d['shooting_V']:.10f}"
            )
    return 0 if sol.converged else 1
