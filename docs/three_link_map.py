"""docs/models.md's worked example: where the backward orbit is stable in (beta, omega) at
gamma = 0.1, the paper's two links next to three equal links (models/three_link.toml),
each from its atlas (swimcore.maps.atlas; 40 x 40 points, omega logarithmic), and V of
both at a few points.  Run from the repository root: python docs/three_link_map.py
(writes docs/three_link_map.png and prints the table of docs/models.md)."""

import matplotlib.pyplot as plt

from swimcore.maps.atlas import atlas
from swimcore.maps.chain_atlas import stability_map

GRID = dict(
    beta=(0.5, 10.0), omega=(0.5, 20.0), grid=(40, 40), log=("omega",), workers=1, progress=False
)
POINTS = ((2.0, 2.0), (5.0, 5.0), (8.0, 10.0), (10.0, 20.0))

if __name__ == "__main__":
    two = atlas(0.1, **GRID)
    three = atlas(0.1, model="models/three_link.toml", **GRID)
    fig = stability_map(
        [two, three],
        titles=["the paper's two links, gamma = 0.1", "three equal links, gamma = 0.1"],
    )
    fig.savefig("docs/three_link_map.png", dpi=110)
    plt.close(fig)
    for name, ds in (("two", two), ("three", three)):
        share = float(ds.backward_stable.mean())
        print(
            f"{name} links: backward stable at {100 * share:.1f} % of the grid, "
            f"{ds.attrs['seconds']:.1f} s"
        )
    print("| beta | omega | V two links | V three links | ratio | rho two | rho three |")
    for b, o in POINTS:
        v2, v3 = (
            float(ds.backward_V.sel(beta=b, omega=o, method="nearest")) for ds in (two, three)
        )
        r2, r3 = (
            float(ds.backward_log_spectral_radius.sel(beta=b, omega=o, method="nearest"))
            for ds in (two, three)
        )
        bb, oo = (
            float(two[k].sel({k: v}, method="nearest")) for k, v in (("beta", b), ("omega", o))
        )
        print(
            f"| {bb:.3g} | {oo:.3g} | {v2:.5f} | {v3:.5f} | {v3 / v2:.3f} | "
            f"{2.718281828**r2:.3f} | {2.718281828**r3:.3f} |"
        )
