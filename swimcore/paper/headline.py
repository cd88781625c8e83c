"""Beyond the paper: the headline effect (backward faster than forward) to first order in
gamma against shooting and Eq. 27 (R3, docs/derivation.md Section 15;
swimcore.approximations.speed_difference)."""

from ..approximations.speed_difference import findings

TITLE = "The headline effect to first order in gamma (R3)"


def headline(out, cfg, data):
    """The reproduction's step: D = (|V_b| - |V_f|) / (2 V_0) at the comparison points
    (the same 15 in quick and full runs: 45 orbits, a few seconds)."""
    data["headline"] = findings()


def section(data):
    """(title, markdown) of the report's 'Findings beyond the paper'."""
    d = data["headline"]
    return TITLE, (
        "Where Eq. 27 and the expansion to first order in gamma hold, against "
        "shooting (relative error of D; docs/derivation.md, Section 15).\n\n" + d["markdown"]
    )
