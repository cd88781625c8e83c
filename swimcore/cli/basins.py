"""The basins command: ``python -m swimcore basins`` (swimcore.maps.basins; any model of
the family, beyond two links over (theta0, phi_1_0) with the other joints straight)."""

from ..common import outputs, validate
from ..model.params import Params


def cmd_basins(args):
    from ..dynamics.nlink import as_model
    from ..maps.basins import basins

    p = Params(args.beta, args.gamma, args.omega)
    grid = validate.grid_shape("grid", args.grid)
    out = (
        validate.output_file("--out", args.out, (".png", ".pdf", ".svg"))
        if args.out is not None
        else None
    )
    b = basins(p, grid, progress=not args.json, model=as_model(args.model))
    plane = b.to_dict().get("plane")  # a model other than the paper's says which
    if out is not None:
        from ..paper import figures  # matplotlib only where a figure is drawn

        fig = figures.basin_map(
            b,
            [],
            f"basins at beta={p.beta:g}, gamma={p.gamma:g}, "
            f"omega={p.omega:g}, {grid[0]}x{grid[1]}" + (f"\nover {plane}" if plane else ""),
        )
        about = outputs.dumps(
            {
                "command": "basins",
                **p.as_dict(),
                "grid": list(grid),
                "version": outputs.version(),
                "fractions": b.fractions(),
            }
        )
        with outputs.atomic_file(out) as tmp:  # self-describing: Title
            fig.savefig(
                tmp,
                dpi=130,
                bbox_inches="tight",
                format=out.suffix[1:].lower(),
                metadata={"Title": about},
            )
    if args.json:
        print(outputs.dumps(b.to_dict()))
    else:
        if plane:
            print(f"initial conditions over {plane}")
        print(", ".join(f"{k}: {100 * v:.2f} %" for k, v in b.fractions().items()))
        if out is not None:
            print(f"wrote {out}")
    return 0
