"""The appendices of docs/derivation.md: every check in one verification table (Appendix A),
the errata (B), the notes on the approximations and the slips in the text (C).
"""

from ..errata import ERRATA, TEXT_SLIPS, markdown_table, notes_table
from ..notes import SMALL_BETA, SMALL_BETA_POINTS
from ..steps import STEPS
from .common import num, pct, value

#: the section of the main line where each step of derive/paper/steps.py is derived
SECTION = {
    "Eq. 1": 1,
    "A3": 2,
    "A4": 3,
    "A8 (coupling)": 4,
    "A8 (forces)": 4,
    "A10": 4,
    "A11": 4,
    "A12": 5,
    "A2": 5,
    "A13": 5,
    "Eq. 3 (v_t)": 5,
    "Eq. 3 (v_n)": 5,
    "Eq. 3 (thetadot)": 5,
    "Eq. 3 (phidot)": 5,
    "Eq. 4 (thetadot)": 6,
    "Eq. 4 (phidot)": 6,
    "Eq. 25": 6,
    "Eq. 5": 7,
    "Eq. 6": 7,
    "Eq. 7": 7,
    "Eq. 8": 7,
    "Eq. 9": 8,
    "Eq. 10": 9,
    "Eq. 11": 9,
    "Eq. 12": 9,
    "Eq. 13": 10,
    "Eq. 14": 10,
    "Eq. 15": 10,
    "Eq. 16": 12,
    "Eq. 17": 12,
    "Eq. 18": 12,
    "Eq. 19": 12,
    "Eq. 20": 12,
    "Eq. 21": 13,
    "Eq. 23": 13,
    "Eq. 24": 13,
    "Eq. 26": 13,
    "Eq. 27": 13,
}

#: how the paper writes a step that agrees, where its form is not the one shown
PRINTED = {
    "A10": "the paper writes $A_{23} = -2l\\cos^4(\\phi/2)$ and "
    "$A_{33} = \\tfrac{l^2}{24}(24\\cos\\phi + 3\\cos2\\phi + 29)$ (times $c_tl$)",
    "A12": "the paper groups by $G = k\\phi - L$, with the denominators $(\\cos\\phi-3)(\\cos\\phi+3)$ "
    "and $2(\\cos2\\phi-17)$; $\\cos2\\phi - 17 = -2(9 - \\cos^2\\phi)$",
    "A13": "the paper writes both components with $v_t$, $v_n$ of A12 inserted",
    "Eq. 3 (phidot)": "the $\\dot\\phi$ row of Eq. 3",
    "Eq. 4 (phidot)": "$6(\\cos\\phi+3)^2(\\gamma\\sin\\theta + 2\\phi - \\beta\\cos\\theta\\sin\\omega t)/(\\cos2\\phi - 17)$",
    "Eq. 25": "grouped by $G$, over $34 - 2\\cos2\\phi$ and $\\cos^2\\phi - 9$",
    "Eq. 5": "$\\dot\\theta = \\frac{60(\\gamma\\sin\\theta - \\beta\\cos\\theta\\sin\\omega t) + 96\\phi}{-16}$",
    "Eq. 7": "written $\\frac{60(D+12)(\\dots) + 96(D+12)\\phi}{-16}$, with $\\theta(t)$, $\\phi(t)$ as functions",
    "Eq. 9": "grouped as $\\gamma(-1+\\tfrac12\\tilde\\theta^2)$",
    "Eq. 14": "$64\\beta^4\\Delta$ under the root: the same function where $\\Delta \\ge 0$",
    "Eq. 15": "printed before substituting Eq. 13",
    "Eq. 17": "both roots in one formula with $\\pm$",
    "Eq. 21": "the textbook root formula, with $W_1$, $W_5$, $\\Sigma$ written out",
    "Eq. 26": "grouped by $G' = \\beta\\sin\\omega t + \\gamma(\\pi-\\theta) + \\phi$; from any form of Eq. 25",
}

ERRATUM_TEST = {e.key: e.test for e in ERRATA}
PRINT_TEST = "tests/test_printed.py::test_derived_equals_printed"
NUMBERS_TEST = "tests/test_errata.py::test_numbers_in_the_derivation_are_reproduced"
DOC_TEST = "tests/test_derivation_doc.py"


def _name(eq):
    """'Eq. 3 (v_t)' -> 'Eq. 3, $v_t$ row'."""
    for key, row in (
        ("v_t", "$v_t$"),
        ("v_n", "$v_n$"),
        ("thetadot", "$\\dot\\theta$"),
        ("phidot", "$\\dot\\phi$"),
    ):
        eq = eq.replace(f" ({key})", f", {row} row")
    return eq.replace(" (coupling)", ", second equation").replace(" (forces)", ", loads")


def _print_rows():
    rows = []
    for s in STEPS:
        d = s.difference()
        if s.errata:
            what = f"{_name(s.eq)} as printed: an erratum (Appendix B)"
            how = (
                "symbolic: the shapes differ"
                if d == float("inf")
                else "symbolic"
                if s.symbolic
                else f"relative difference {d:.2g} at random points"
            )
            numbers = f"differs ({how}); the corrected form agrees"
            test = ", ".join(f"`{ERRATUM_TEST[k]}`" for k in s.errata)
        else:
            what = f"{_name(s.eq)} as printed" + (f": {PRINTED[s.eq]}" if s.eq in PRINTED else "")
            numbers = (
                "equal (symbolic)"
                if s.symbolic
                else "relative difference below 1e-20 at 12 random points (30 digits)"
            )
            test = f"`{PRINT_TEST}`"
        rows.append((what, f"Section {SECTION[s.eq]}", numbers, test))
    return rows


def _numeric_rows():
    rows = []
    for key, label in (
        ("beta_c_w2", "$\\beta_c$, $\\gamma = 0.1$, $\\omega = 2$"),
        ("beta_c_w10", "$\\beta_c$, $\\gamma = 0.1$, $\\omega = 10$"),
        ("omega_c", "$\\omega_c$, $\\beta = 1$, $\\gamma = 0.06$"),
    ):
        ref = value(f"{key}_floquet")
        cells = "; ".join(
            f"{name} {num(f'{key}_{m}')} ({pct(value(f'{key}_{m}'), ref)} %)"
            for m, name in (("eq15", "Eq. 15"), ("eq20", "Eq. 20"), ("linear", "R1"))
        )
        rows.append(
            (
                f"stability transition: Floquet against Eq. 15, Eq. 20, R1 ({label})",
                "Sections 11, 12",
                f"Floquet {num(f'{key}_floquet')}; {cells}",
                f"`{NUMBERS_TEST}`, `{DOC_TEST}::test_linear_response_transition`",
            )
        )
    for key, label in (
        ("check", "$\\beta = 1$, $\\gamma = 0.06$, $\\omega = 2$"),
        ("fig2b", "Fig. 2(b)"),
    ):
        rows.append(
            (
                f"largest $\\lvert\\phi\\rvert$ on the orbits ({label})",
                "Section 7",
                f"forward {num(f'phi_max_{key}_forward')}, backward "
                f"{num(f'phi_max_{key}_backward')} rad",
                f"`{NUMBERS_TEST}`",
            )
        )
    for key, label in (("back", "backward"), ("fwd", "forward")):
        ref = value(f"V_{key}_numeric")
        rows.append(
            (
                f"mean speed, {label} orbit, against Eq. 27 and the whole mean of Eq. 26 "
                "($\\beta = 1$, $\\gamma = 0.06$, $\\omega = 2$)",
                "Section 13",
                f"numerical {num(f'V_{key}_numeric')}; Eq. 27 {num(f'V_{key}_eq27')} "
                f"({pct(value(f'V_{key}_eq27'), ref)} %); whole mean {num(f'V_{key}_full')} "
                f"({pct(value(f'V_{key}_full'), ref)} %)",
                f"`{NUMBERS_TEST}`",
            )
        )
    rows.append(
        (
            "$V/\\beta^2$ of the forward orbit against $V_2$ ($\\gamma = 0.06$, $\\omega = 2$)",
            "Section 14",
            f"$\\beta = 0.01$: {num('V_over_beta2_b001')}; $\\beta = 0.04$: "
            f"{num('V_over_beta2_b004')}; $V_2$ = {num('V2_small_amplitude')}",
            f"`{NUMBERS_TEST}`, `tests/test_orbits.py`",
        )
    )
    for tag in ("g006_w2", "g01_w2", "g01_w10"):
        g, w = SMALL_BETA_POINTS[tag]
        for key, label in (
            ("back", "backward, $-V_2(-\\gamma)$"),
            ("fwd", "forward, $V_2(\\gamma)$"),
        ):
            ref = value(f"Vb2_{key}_numeric_{tag}")
            rows.append(
                (
                    f"$V/\\beta^2$ at $\\beta = {SMALL_BETA:g}$ against R2 ({label}) and Eq. 27, "
                    f"$\\gamma = {g:g}$, $\\omega = {w:g}$",
                    "Section 14",
                    f"numerical {num(f'Vb2_{key}_numeric_{tag}')}; R2 "
                    f"{num(f'Vb2_{key}_exact_{tag}')} "
                    f"({pct(value(f'Vb2_{key}_exact_{tag}'), ref, 4)} %); Eq. 27 "
                    f"{num(f'Vb2_{key}_eq27_{tag}')} "
                    f"({pct(value(f'Vb2_{key}_eq27_{tag}'), ref)} %)",
                    f"`{NUMBERS_TEST}`, `{DOC_TEST}::test_small_beta_speed`",
                )
            )
    cells = "; ".join(
        f"$\\omega = {SMALL_BETA_POINTS[t][1]:.4g}$: {num(f'Vb2_fwd_numeric_{t}')}"
        for t in ("g006_w05", "g006_wopt", "g006_w1")
    )
    rows.append(
        (
            "interior optimum of the forward $V/\\beta^2$ at $\\omega^* = 3\\sqrt\\gamma$ "
            "($\\gamma = 0.06$, $\\beta = 0.01$)",
            "Section 14",
            cells,
            f"`{NUMBERS_TEST}`, `{DOC_TEST}::test_small_beta_optimum`",
        )
    )
    rows.append(
        (
            "R1 along the whole stability boundary of Fig. 3; R2 along the branches of Fig. 5",
            "Sections 11, 14",
            "decided in the reproduction's report by the "
            "convention 'agree' (within 5 % at every point; rows "
            "`linear_response_transition`, `small_beta_speed`)",
            "`python -m swimcore reproduce`, `tests/test_claims.py`",
        )
    )
    return rows


def section_appendix():
    rows = [
        *_print_rows(),
        (
            "every compact form shown (the entries of A10, the steps of Section 5, Eq. 4, 5, 17, "
            "20, 21, 25, R1, R2) against the derived expression",
            "throughout",
            "relative difference below 1e-20 at random points (30 digits)",
            "`python -m derive` (`tests/test_generated.py`)",
        ),
        (
            "each **Reproduce this step** box (plain sympy, independent of the derivation's code)",
            "Sections 1-14",
            "every assert holds",
            f"`{DOC_TEST}::test_reproduce_boxes`",
        ),
        (
            "math that renders on GitHub as written (every display a math fence with one row "
            "per line of at most 120 characters; every inline formula that Markdown would act "
            "on written as a code span between dollars; no letter or digit at an opening "
            "dollar, no inline math across a line, no math in collapsed blocks), and each "
            "formula's source verbatim in GitHub's HTML (cmarkgfm)",
            "the whole file",
            "no violation",
            f"`{DOC_TEST}::test_math_renders_on_github`, `tests/test_github_math.py`",
        ),
        *_numeric_rows(),
        (
            "criticality of the pitchfork: the first-harmonic pair's $a_0^2$ (its sign) against "
            "the cubic normal-form coefficient $c$ of the full model at the three transitions",
            "Section 10",
            "; ".join(f"$c$ = {num(f'nf_c_{k}')}" for k in ("w2", "w10", "omega"))
            + ": subcritical, as the balance gives",
            f"`{NUMBERS_TEST}`, `{DOC_TEST}::test_section10_derives_the_criticality`",
        ),
        (
            "R3 as printed and the unexpanded ratio against $D$ by shooting at 15 points",
            "Section 15",
            "the table of Step 5, four significant figures",
            f"`{NUMBERS_TEST}`, `{DOC_TEST}::test_section15_tabulates_r3_as_printed`",
        ),
        (
            "the figures: each drawn by `python -m derive` (`derive/paper/figures.py`) from the "
            "derivation or from `docs/figures/numeric.json`, which "
            "`PYTHONPATH=$PWD python docs/figures/numeric_data.py` writes with the full model; "
            "`docs/figures/manifest.json` records the hash of what made each",
            "Figures 1-5",
            "none stale; the data carry the hash of their script",
            "`tests/test_figures_doc.py`",
        ),
    ]
    lines = ["| # | what is compared | where | numbers | test |", "|---|---|---|---|---|"]
    lines += [f"| {i} | {w} | {where} | {n} | {t} |" for i, (w, where, n, t) in enumerate(rows, 1)]
    return (
        "\n".join(
            [
                "\n## Appendix A. Checks against the numerics and the print\n",
                "Every check of this document in one table. The numerical values come from the full "
                "model, Eq. 4 and Eq. 25 without any expansion: periodic orbits by shooting, their "
                "stability from the Floquet multipliers (the eigenvalues of the period map's Jacobian), "
                "transitions where a multiplier crosses $+1$. The numbers are recomputed by the tests "
                "named; percentages are differences from the numerical value.\n",
                "\n".join(lines),
                "\n## Appendix B. Errata\n",
                "Where the print and the derivation disagree; the derivation is used. Each row's test "
                "shows that the printed form differs and the corrected one agrees.\n",
                markdown_table(),
                "\n## Appendix C. Notes on the approximations, and slips in the text\n",
                "**Eq. 27 is not a misprint**, but an approximation whose truncation the paper does not "
                "state (Section 13):\n",
                notes_table(),
                "\nSlips in the text (not equations):\n",
                "\n".join(f"- {s}" for s in TEXT_SLIPS),
            ]
        )
        + "\n"
    )
