"""The math of docs/derivation.md and docs/models.md as GitHub renders it: each file is turned
into HTML by cmarkgfm (the Python binding of GitHub's cmark fork, which has no math
extension), and every formula's source must come back verbatim: a ```math fence as
``<pre lang="math"><code>``, a $`...`$ formula as ``$<code>...</code>$``, a plain $...$ as
text that no emphasis, escape, entity or list has touched."""

import html
import re
from pathlib import Path

import cmarkgfm
import pytest
from cmarkgfm.cmark import Options

from derive.paper.texfmt import MATH_FENCE, github_math, inline_math, render_problems

ROOT = Path(__file__).resolve().parents[1]
DOCS = ("derivation.md", "models.md")

#: in document order: a math fence, a $`...`$ formula, any other <pre> or <code> (skipped), a
#: plain $...$ (which may hold the tags of what broke it)
_HTML = re.compile(
    r'<pre lang="math"><code>(?P<display>.*?)</code></pre>'
    r"|<pre[^>]*>.*?</pre>"
    r"|\$<code>(?P<coded>.*?)</code>\$"
    r"|<code>.*?</code>"
    r"|\$(?P<plain>[^$\n]*)\$",
    re.S,
)


def render(markdown):
    return cmarkgfm.github_flavored_markdown_to_html(
        markdown, options=Options.CMARK_OPT_GITHUB_PRE_LANG | Options.CMARK_OPT_UNSAFE
    )


def source_formulas(markdown):
    """[(kind, source)] of ``markdown``'s formulas in order."""
    out, fence, block = [], None, []
    for line in markdown.split("\n"):
        s = line.strip()
        if fence is None and s.startswith("```"):
            fence, block = s, []
        elif fence is not None and s == "```":
            if fence == MATH_FENCE:
                out.append(("display", "\n".join(block)))
            fence = None
        elif fence is not None:
            block.append(line)
        else:
            out += [("coded" if c else "plain", src) for _, _, src, c in inline_math(line)]
    return out


def rendered_formulas(page):
    """[(kind, text)] of the formulas in cmarkgfm's HTML, unescaped."""
    out = []
    for m in _HTML.finditer(page):
        kind = m.lastgroup
        if kind is not None:
            out.append((kind, html.unescape(m.group(kind)).rstrip("\n")))
    return out


def mismatches(markdown):
    """The formulas that do not come back verbatim (a list of (source, rendered))."""
    src, got = source_formulas(markdown), rendered_formulas(render(markdown))
    bad = [(a, b) for a, b in zip(src, got) if a != b]
    if len(src) != len(got):
        bad.append((f"{len(src)} formulas", f"{len(got)} rendered"))
    return bad


@pytest.fixture(scope="session")
def documents():
    return {name: (ROOT / "docs" / name).read_text(encoding="utf-8") for name in DOCS}


@pytest.mark.parametrize("name", DOCS)
def test_every_formula_comes_through_verbatim(documents, name):
    text = documents[name]
    assert mismatches(text) == []
    assert render_problems(text) == []


def test_the_derivation_has_its_displays_and_formulas(documents):
    kinds = [k for k, _ in source_formulas(documents["derivation.md"])]
    assert kinds.count("display") > 50 and kinds.count("coded") > 100
    assert kinds.count("plain") > 100
    assert "$$" not in documents["derivation.md"]


@pytest.mark.parametrize(
    "snippet",
    [
        "the pair $A_{12}$ and $A_{23}$ of A10",  # }_{ : emphasis across the formulas
        "a rate $2\\,\\dot\\theta$ here",  # \, : an escape eats the backslash
        "the set $\\{x\\}$ of",  # \{ : the same
        "the product $a*b*c$ here",  # * : emphasis
        "a bound $a<b$ and $c>d$",  # < : an HTML tag
    ],
)
def test_a_risky_plain_formula_is_caught_and_fixed(snippet):
    """Each kind of span that GitHub breaks: the cmarkgfm comparison sees it, render_problems
    flags it, and github_math's $`...`$ form comes through verbatim."""
    assert any(r.startswith("risky inline math") for _, r, _ in render_problems(snippet))
    fixed = github_math(snippet)
    assert render_problems(fixed) == [] and mismatches(fixed) == []
    if "}_{" in snippet or "\\" in snippet or "*" in snippet:
        assert mismatches(snippet) != []


def test_a_display_must_be_a_math_fence():
    """A $$ display is refused: GitHub's Markdown runs first, and a matrix row that begins
    with '- ' becomes a list item."""
    snippet = "text\n\n$$\n\\begin{pmatrix}\n- a & b \\\\\n- c & d\n\\end{pmatrix}\n$$\n"
    assert any(r.startswith("a $$ display") for _, r, _ in render_problems(snippet))
    assert "<li>" in render(snippet)
    fence = snippet.replace("$$\n\\begin", "```math\n\\begin").replace("}\n$$", "}\n```")
    assert render_problems(fence) == [] and mismatches(fence) == []


def test_a_formula_split_by_a_table_pipe_is_refused():
    with pytest.raises(ValueError, match="splits a table row"):
        github_math("| a | $\\lvert x| + |y\\rvert$ |\n|---|---|")
