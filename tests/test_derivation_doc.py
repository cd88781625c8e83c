"""docs/derivation.md as a student's text: math that GitHub renders, every
"Reproduce this step" box runs, and the two results the paper does not state (the
linear-response transition R1 and the exact small-beta speed R2) against the full model."""

import math
import re
from pathlib import Path

import numpy as np
import pytest

from derive.paper.report.common import BOX_HEADING
from derive.paper.texfmt import MAX_LINE, display_lines, reflow, render_problems

ROOT = Path(__file__).resolve().parents[1]
DOC = (ROOT / "docs" / "derivation.md").read_text(encoding="utf-8")
MAIN = DOC.split("## Appendix A")[0]


def _boxes(text):
    return re.findall(re.escape(BOX_HEADING) + r"\n\n```python\n(.*?)\n```", text, re.S)


# ------------------------------------------------------------------ rendering on GitHub


def test_math_renders_on_github():
    assert render_problems(DOC) == []


@pytest.mark.parametrize(
    "snippet, rule",
    [
        ("| $c_t$ | drag | N s m$^{-2}$ |", "letter or digit before an opening $"),
        ("the speed $V$s of", "letter or digit after a closing $"),
        ("where $\\beta\nomega$ is", "inline math across a line break"),
        (
            "\n```math\nT = \\begin{pmatrix}1 & 0\\\\ 0 & 1\\end{pmatrix}\n```\n",
            "more than one row",
        ),
        ("\n```math\n" + "x + " * 40 + "y\n```\n", f"display line over {MAX_LINE}"),
        (
            "<details>\n<summary>as printed</summary>\n\n$x = 1$\n\n</details>",
            "math inside <details>",
        ),
        ("text\n\n$$\nx = 1\n$$\n", "a $$ display"),
        ("the pair $A_{12}$ and $A_{23}$", "risky inline math"),
    ],
)
def test_render_rules_catch_each_problem(snippet, rule):
    """Each rule of ``render_problems`` on the kind of line it is there to catch."""
    assert any(r.startswith(rule) for _, r, _ in render_problems(snippet)), snippet


def test_reflow_never_breaks_inline_math():
    text = "word " * 15 + "$a + b + c + d + e + f + g$ " + "word " * 30 + "$x$, $y$."
    out = reflow(text, width=40)
    assert render_problems(out) == [] and out.replace("\n", " ").split() == text.split()
    assert max(len(line) for line in out.splitlines()) <= 40 + len("$a + b + c + d + e + f + g$")


def test_every_display_line_short_and_no_details():
    assert "<details>" not in DOC and "$$" not in DOC
    lines = display_lines(DOC)
    assert lines and max(map(len, lines)) <= MAX_LINE


# ------------------------------------------------------------------ the main line


def test_each_section_has_a_goal_and_a_box_and_no_code_names():
    sections = re.split(r"\n## \d+\. ", MAIN)[1:]
    assert len(sections) == 15
    for s in sections:
        assert "**Goal.**" in s and BOX_HEADING in s, s[:60]
    prose = re.sub(r"```python.*?```", "", MAIN, flags=re.S)
    for word in ("the code", "swimcore", "generated/", "derive/paper", "_speed", "transition_"):
        assert word not in prose.split("\n", 3)[3], word  # the header names the generator


def test_one_epsilon_per_section_and_no_reused_names():
    """The speed section counts orders with the paper's epsilon and expands xdot in delta;
    its quadratic's coefficients and sub-expressions do not reuse Q (Eq. 13) or R (A3)."""
    speed = MAIN.split("## 13.")[1].split("## 14.")[0]
    assert "\\delta" in speed and "\\varepsilon" in speed
    assert "\\kappa_2" in speed and "q_a" not in MAIN
    for name in ("P = ", "Q = \\omega", "R = 2"):
        assert name not in speed


def test_forward_and_backward_speed_formulas_written_out():
    speed = MAIN.split("## 13.")[1].split("## 14.")[0]
    for lhs in (
        "a_1^{\\rm fwd}",
        "c_1^{\\rm fwd}",
        "d_1^{\\rm fwd}",
        "\\dot x^{\\rm fwd}",
        "V^{\\rm fwd}",
    ):
        assert lhs + " &=" in speed, lhs


# ------------------------------------------------------------------ Reproduce boxes

BOXES = _boxes(DOC)


def test_a_box_in_every_section():
    assert len(BOXES) == 15


@pytest.mark.parametrize("code", BOXES, ids=[f"section{i}" for i in range(1, len(BOXES) + 1)])
def test_reproduce_boxes(code):
    """Each box runs in a fresh namespace and asserts what its step claims."""
    lines = code.strip().split("\n")
    assert 3 <= len(lines) <= 6 and lines[0] == "import sympy as sp"
    assert "assert " in code
    exec(compile(code, "<Reproduce box>", "exec"), {})


def test_a_box_fails_when_its_claim_is_wrong():
    """The boxes are real checks: a changed coefficient makes the Section 11 box fail."""
    code = next(c for c in BOXES if "36*b/(w**2 + 144)" in c)
    with pytest.raises(AssertionError):
        exec(code.replace("36*b/(w**2 + 144)", "35*b/(w**2 + 144)"), {})


# ------------------------------------------------------------------ R1 and R2 against the model

TRANSITIONS = [
    ((1.0, 0.1, 2.0), "beta"),
    ((1.0, 0.1, 10.0), "beta"),
    ((1.0, 0.06, 12.0), "omega"),
    ((1.0, 0.05, 5.0), "gamma"),
]


def test_linear_response_transition():
    """R1, gamma (omega^2 + 144) = 18 beta^2, as generated, against its sympy form and
    against the Floquet transition of the full model at four settings (within 2 %, the
    document quotes 1.9 % as the largest of the first three)."""
    from generated.asymptotic import transition_linear_response
    from swimcore.bifurcations.branches import transition_numeric
    from swimcore.model.params import Params

    for (b, g, w), vary in TRANSITIONS:
        F, beta_c, gamma_c, omega_c = transition_linear_response(b, g, w)
        assert pytest.approx(g * (w**2 + 144) - 18 * b**2, rel=1e-13) == F
        root = {"beta": beta_c, "gamma": gamma_c, "omega": omega_c}[vary]
        p = dict(zip(("beta", "gamma", "omega"), (b, g, w)), **{vary: root})
        assert transition_linear_response(p["beta"], p["gamma"], p["omega"])[0] == pytest.approx(
            0.0, abs=1e-9
        )
        floquet = transition_numeric(Params(b, g, w), vary, root)["value"]
        assert abs(root / floquet - 1) < 0.02, (vary, root, floquet)
    assert math.isnan(transition_linear_response(0.1, 1.0, 2.0)[3])  # 18 beta^2 < 144 gamma


SPEED_POINTS = [(0.06, 2.0), (0.1, 2.0), (0.1, 10.0), (0.3, 5.0)]


@pytest.mark.parametrize("gamma, omega", SPEED_POINTS)
def test_small_beta_speed(gamma, omega):
    """R2: V = beta^2 V2(gamma) forward and -beta^2 V2(-gamma) backward, against shooting on
    the full model at beta = 0.01 (relative error O(beta^2): below 1e-4); the backward law is
    the forward one at -gamma, turned round (Section 6's symmetry); Eq. 27 is 5 % or more off."""
    import swimcore
    from generated.asymptotic import small_amplitude_speed_backward as back
    from generated.asymptotic import small_amplitude_speed_forward as fwd
    from swimcore.approximations.harmonic import asymptotic_speed

    b = 0.01
    p = swimcore.Params(b, gamma, omega)
    assert back(b, gamma, omega)[0] == pytest.approx(-fwd(b, -gamma, omega)[0], rel=1e-13)
    for branch, law in (("backward", back), ("forward", fwd)):
        o = swimcore.find_orbit(p, branch, rtol=1e-13, atol=1e-15, tol=1e-12)
        assert o.converged
        assert abs(law(b, gamma, omega)[0] / o.V - 1) < 1e-4, (branch, o.V)
        assert abs(asymptotic_speed(p, branch, "eq27") / o.V - 1) > 0.05


def test_small_beta_optimum():
    """V2 is largest at omega = 3 sqrt(gamma): a numerical maximisation of the generated law,
    and shooting at beta = 0.01 on either side of it."""
    import swimcore
    from generated.asymptotic import small_amplitude_speed_backward as back
    from generated.asymptotic import small_amplitude_speed_forward as fwd

    for gamma in (0.02, 0.06, 0.5):
        w = np.linspace(0.05, 5, 200001)
        for law in (fwd, back):
            v = np.abs(np.array([law(1.0, gamma, x)[0] for x in w[::50]]))
            k = int(np.argmax(v)) * 50
            fine = np.abs(np.array([law(1.0, gamma, x)[0] for x in w[max(k - 60, 0) : k + 60]]))
            assert w[max(k - 60, 0) + int(np.argmax(fine))] == pytest.approx(
                3 * gamma**0.5, abs=1e-4
            )
    gamma, b = 0.06, 0.01
    w_opt = 3 * gamma**0.5
    V = {
        w: swimcore.find_orbit(
            swimcore.Params(b, gamma, w), "forward", rtol=1e-13, atol=1e-15, tol=1e-12
        ).V
        for w in (0.7 * w_opt, w_opt, 1.3 * w_opt)
    }
    assert V[w_opt] > V[0.7 * w_opt] and V[w_opt] > V[1.3 * w_opt]


# ------------------------------------------------------------------ the reproduction's rows


def _fig3(linear, value):
    n = len(value)
    return {
        "boundary": {
            "omega": list(np.linspace(1, 20, n)),
            "value": value,
            "linear": linear,
            "asymptotic": value,
            "hb": value,
            "part": ["lower"] * n,
            "criticality_coefficient": [-1.0] * n,
            "criticality_error": [0.1] * n,
        },
        "plot_window": {"omega": [0.0, 100.0], "value": [0.0, 2.0]},
    }


def test_linear_response_row_decides_by_the_agree_convention():
    from swimcore.paper.claims import bifurcations as C

    good = _fig3([1.0, 1.04, 0.97], [1.0, 1.0, 1.0])
    assert C._linear_transition({"fig3": {"a": good, "b": good}})[0] == "supported"
    off = _fig3([1.0, 1.06, 1.0], [1.0, 1.0, 1.0])
    verdict, text = C._linear_transition({"fig3": {"a": good, "b": off}})
    assert verdict == "partly supported" and "holds at 2 of 3 points" in text
    # the same decider as Eq. 20's row, on its own column
    assert C._eq20({"fig3": {"a": off, "b": off}})[0] == "supported"


def test_small_beta_row_names_where_it_holds():
    from swimcore.paper.claims import speed as C

    beta = np.array([0.1, 0.5, 1.0, 2.0])
    X = 2 * math.pi / 2.0 * 0.04 * beta**2
    curve = {
        "values": beta.tolist(),
        "X": X.tolist(),
        "small_beta": (0.04 * beta**2 * np.array([1.0, 1.01, 1.2, 2.0])).tolist(),
    }
    data = {
        "fig5": {"c": {"fixed": {"omega": 2.0}, "curves": {"forward": curve, "backward": curve}}}
    }
    verdict, text = C._small_beta(data)
    assert verdict == "partly supported" and "beta in [0.1, 0.5]" in text


def test_linear_response_on_the_fig3_boundary_is_the_closed_form():
    from swimcore.model.params import Params
    from swimcore.paper.fig3 import _linear_response

    w = np.array([0.5, 2.0, 10.0])
    np.testing.assert_allclose(
        _linear_response(Params(1.0, 0.1, 20.0), "beta", w),
        np.sqrt(0.1 * (w**2 + 144) / 18),
        rtol=1e-13,
    )
    np.testing.assert_allclose(
        _linear_response(Params(1.0, 0.07, 20.0), "gamma", w), 18 / (w**2 + 144), rtol=1e-13
    )


# ------------------------------------------------------------------ Section 15's table


def test_section15_tabulates_r3_as_printed():
    """Section 15's R3 column is R3 as printed, gamma (d1 + beta^2 d3), to four significant
    figures, beside the unexpanded ratio; its errors are against the shooting values of
    derive/paper/notes.py, and the text states the beta^4 growth of the error."""
    from derive.paper.notes import DIFFERENCE_POINTS, DIFFERENCES

    section = MAIN.split("## 15.")[1].split("## Summary of results")[0]
    rows = [r for r in section.splitlines() if r.startswith("| ") and "%" in r]
    assert len(rows) == len(DIFFERENCE_POINTS)
    within5 = 0
    for row, (tag, (_, (b, g, w))) in zip(rows, DIFFERENCE_POINTS.items()):
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert [float(c) for c in cells[1:4]] == [b, g, w]
        r3 = 72 * g / (w**2 + 144) - 81 * b**2 * g * (17 * w**2 + 1872) / (w**2 + 144) ** 3
        shown, err = re.fullmatch(r"(\S+) \((\S+) %\)", cells[6]).groups()
        assert float(shown) == float(f"{r3:.4g}"), (tag, shown, r3)
        assert float(err) == pytest.approx(100 * abs(r3 / DIFFERENCES[tag] - 1), rel=5e-3)
        within5 += abs(r3 / DIFFERENCES[tag] - 1) < 0.05
        ratio = float(re.fullmatch(r"(\S+) \(\S+ %\)", cells[7]).group(1))
        assert ratio != float(shown) or tag.startswith(("s", "p_"))  # unexpanded: not R3
    assert within5 == 13
    assert "grows with $\\beta^4$" in section and "R3 as printed" in section


# ------------------------------------------------------------------ the shape of a chapter


def test_the_document_reads_as_a_chapter():
    """A roadmap with the chain of equations, exercises (at least ten, each answered in
    Appendix D), a summary of results, the worked example, sections 1-15 kept."""
    road = " ".join(DOC.split("## Roadmap")[1].split("## 1.")[0].split())
    assert "A3/A4 → A10 → A12 → Eq. 4 → Eq. 8 → Eq. 12 → Eq. 20, 27" in road
    assert [int(n) for n in re.findall(r"\n## (\d+)\. ", DOC)] == list(range(1, 16))
    questions = re.findall(r"\n(\d+)\. ", "".join(MAIN.split("### Exercises")[1:]))
    answers = re.findall(r"\n(\d+)\. \(Section \d+\)", DOC.split("## Appendix D")[1])
    assert len(answers) >= 10 and set(answers) <= set(questions)
    assert "## Summary of results" in MAIN and "### Worked example" in MAIN
    summary = MAIN.split("## Summary of results")[1]
    for result in ("Eq. 15", "R1", "Eq. 20", "Eq. 27", "R2", "R3", "criticality"):
        assert f"| {result}" in summary, result


def test_symbols_defined_before_use():
    """T and the Floquet multipliers are in the notation table before the text uses them."""
    table = MAIN.index("| symbol | meaning | unit |")
    for first_use in ("T/2", "Floquet"):
        assert table < MAIN.index(first_use), first_use
    assert "T = 2\\pi/\\omega" in MAIN[table : MAIN.index("T/2")]


def test_section10_derives_the_criticality():
    """Section 10: a0^2 = 2 (1 - beta_c^2 / beta^2) on the pair, hence subcritical, and the
    numerical normal form agrees at its three transitions."""
    section = MAIN.split("## 10.")[1].split("## 11.")[0]
    assert "**subcritical**" in section and "stops being trustworthy" in section
    assert section.count("| subcritical |") == 3
