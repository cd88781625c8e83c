"""How a claim is decided: the verdicts, the conventions fixed before the results, the
registry of claims and the grading of a region's points (module docstring of
swimcore.paper.claims).
"""

import math
from dataclasses import dataclass

import numpy as np

#: the only verdicts a claim can have
VERDICTS = ("supported", "partly supported", "not supported", "undecided")


#: conventions fixed before the results were computed, each with its reason
CONVENTIONS = {
    "agree": (
        0.05,
        "'agrees', 'good/excellent agreement', 'very well predicts', "
        "'accurately captures': relative difference at most 5 % at every point of "
        "the region (the project's convention: within 5 % over the whole "
        "plotted range)",
    ),
    "visual": (
        0.01,
        "'not visually distinguishable': the two curves differ by at most 1 % of "
        "the plotted axis span (a 1.5 pt line on a 3 inch axis is 0.7 % of it)",
    ),
    "stability_margin": (
        1e-6,
        "a spectral radius decides stability only where |rho - 1| > "
        "1e-6 (the multipliers' error at the orbit tolerance 1e-10 with "
        "monodromy growth up to 1e3 is below 1e-6); closer it is "
        "undecided",
    ),
    "visible_basin": (
        0.01,
        "'each has its own basin' (Fig. 2(c)): each basin covers at least "
        "1 % of the grid (a region one can see), and at most 1 % of the "
        "grid converges to neither",
    ),
    "equal": (
        1e-8,
        "two computed values are 'equal' within 1e-8, a hundred times the orbit tolerance 1e-10",
    ),
    "nonzero": (
        1e-8,
        "'nonzero net propulsion': |V| above 1e-8, a hundred times the "
        "integration error of V at rtol 1e-11",
    ),
    "sensitive": (
        1.0,
        "'very sensitive parameter': |d ln Q / d ln gamma| > 1 (elastic "
        "response: a relative change of gamma changes Q by more, relatively)",
    ),
    "about": (
        0.5,
        "'up to beta ~ 1.5': the agreement holds up to beta = 1.5 and is first lost "
        "between 1.0 and 2.0 (one significant figure: 1.5 +- 0.5)",
    ),
    # fixed before any result was computed with them
    "vacuous": (
        0.0,
        "a point where what the sentence speaks of does not exist or lies outside "
        "the regime the sentence itself names (the small-angle or the scaling "
        "regime) is neither for nor against it: a point where a claim does not "
        "apply is not a point where it fails, so it is not counted; the verdict "
        "is decided over the points where the claim applies ('supported where it "
        "applies'), and the points without it are named and counted in the row",
    ),
    "small_angle": (
        0.1**0.5,
        "'small-angle approximation in phi' (Eq. 5): the largest term "
        "the linearisation drops, 1 - cos phi ~ phi^2 / 2, is within "
        "5 % ('agree') of the kept one: max |phi| <= sqrt(0.1) = "
        "0.316 rad over the orbit",
    ),
    "scaling": (
        1.0,
        "'the scaling assumptions gamma << beta << 1 < omega' (Sec. 3.2.2): a "
        "point is inside them only where at least gamma / beta < 1 and omega > 1 "
        "(the two orderings a point can violate on its own; beta << 1 is left to "
        "the sentence, since Sec. 3.2.3 itself reads agreement up to beta ~ 1.5)",
    ),
    "grows": (
        2.0,
        "'grows / diverges with x': at each point the value exceeds every value "
        "at x / 2 or less within the region (growth on the scale of the axis, a "
        "factor 2; a single continuation step, whose size is a numerical choice, "
        "does not decide)",
    ),
    "very_large": (
        0.5,
        "'very large deviation': relative difference at least 50 %, ten "
        "times the 5 % of 'agree' (an order of magnitude beyond agreement)",
    ),
}


def threshold(name):
    return CONVENTIONS[name][0]


def record_choice(data, item, choice, reason):
    """Record a choice the paper leaves open (data["choices"], stated in the report)."""
    data.setdefault("choices", []).append({"item": item, "choice": choice, "reason": reason})


@dataclass
class Claim:
    id: str
    where: str  # the place in the paper
    words: str  # the paper's words
    threshold: str  # the criterion, and where it comes from
    region: str  # what the verdict is decided over (and why)
    decide: object  # data -> (verdict, numbers)
    reading: str = ""  # how the sentence is read, and why


#: every claim registered by @claim (swimcore.paper.claims.CLAIMS orders them)
REGISTRY: list[Claim] = []


def claim(id, where, words, threshold, region, reading=""):
    def register(fn):
        REGISTRY.append(Claim(id, where, words, threshold, region, fn, reading))
        return fn

    return register


@dataclass
class Finding:
    """A result of the reproduction that the paper does not state: reported with its
    numbers, never given a verdict (the report's 'Findings beyond the paper')."""

    id: str
    title: str
    why: str  # why it is here and not a claim
    describe: object  # data -> markdown text with the numbers


#: every finding registered by @finding, in the report's order
FINDINGS: list[Finding] = []


def finding(id, title, why):
    def register(fn):
        FINDINGS.append(Finding(id, title, why, fn))
        return fn

    return register


def vacuous(holds, decided, present):
    """(holds, decided) at the points where the claim applies (``present``): those where
    the sentence's subject is absent or outside the regime it names are left out, not
    counted (convention 'vacuous')."""
    present = np.asarray(present, bool).ravel()
    return np.asarray(holds, bool).ravel()[present], np.asarray(decided, bool).ravel()[present]


def graded(holds, decided=None):
    """The verdict from the points of a region: where the criterion holds, and where it
    could be decided at all (module docstring)."""
    holds = np.asarray(holds, bool).ravel()
    decided = np.ones_like(holds) if decided is None else np.asarray(decided, bool).ravel()
    ok = holds & decided
    return graded_counts(int(ok.sum()), int((decided & ~holds).sum()), int((~decided).sum()))


def graded_counts(holds, fails, undecided=0):
    """The verdict from the numbers of points where the criterion holds, fails, and could
    not be decided."""
    if holds + fails == 0:
        return "undecided"
    if fails == 0 and undecided == 0:
        return "supported"
    if holds == 0:
        return "not supported"
    return "partly supported"


def intervals(x, mask, name, fmt="{:.4g}"):
    """The sub-ranges of x (sorted as given) where mask holds, as text."""
    x, mask = np.asarray(x, float), np.asarray(mask, bool)
    if not mask.any():
        return f"nowhere in {name}"
    parts, start = [], None
    for i, m in enumerate(mask):
        if m and start is None:
            start = i
        if start is not None and (not m or i == len(mask) - 1):
            end = i if m else i - 1
            lo, hi = sorted((x[start], x[end]))
            parts.append(f"[{fmt.format(lo)}, {fmt.format(hi)}]" if lo != hi else fmt.format(lo))
            start = None
    return f"{name} in " + " U ".join(parts)


def rel(a, b):
    """|a - b| / |b| (NaN where either is NaN)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.abs(a - b) / np.abs(b)


def _stability(rho, want_stable):
    """(holds, decided) for 'stable' (rho < 1) or 'unstable' at the stability margin."""
    rho = np.asarray([math.nan if r is None else r for r in np.atleast_1d(rho)], float)
    m = threshold("stability_margin")
    decided = np.isfinite(rho) & (np.abs(rho - 1) > m) | np.isinf(rho)
    holds = (rho < 1) if want_stable else (rho > 1)
    return holds & decided, decided


def _nanmax(x):
    x = np.asarray(x, float)
    return float(np.nanmax(x)) if np.isfinite(x).any() else math.nan


def _nanmin(x):
    return -_nanmax(-np.asarray(x, float))


def _value(x):
    """A computed value, NaN where there is none (None or NaN: no root, not converged)."""
    return math.nan if x is None else float(x)


def _show(x, fmt):
    x = _value(x)
    return "no root" if math.isnan(x) else format(x, fmt)


def _count(ok):
    ok = np.asarray(ok, bool)
    return f"{int(ok.sum())} of {ok.size}"


def _pct(x):
    return f"{100 * x:.2f} %"


def _where(pts, n=3):
    if not pts:
        return ""
    return (
        " ("
        + "; ".join(f"Fig. {f}: omega {w:.4g}, value {v:.4g}" for f, w, v in pts[:n])
        + (f"; {len(pts) - n} more" if len(pts) > n else "")
        + ")"
    )


def _distinct(branches):
    """The asymmetric branches of a window, each once (a branch switched onto from both of
    its pitchforks is listed twice, the second with ``duplicate_of``)."""
    return [br for br in branches if br.get("duplicate_of") is None]


#: the boundary's fields that hold text, not numbers
TEXT_FIELDS = ("part", "asymptotic_messages", "hb_messages", "criticality", "criticality_method")


def _boundary(data, tag):
    """The points of Fig. 3(tag)'s continued boundary inside its plot window (the curve is
    continued a little past the window's edge, which the axes clip), as arrays, and the
    number of points outside."""
    f = data["fig3"][tag]
    (w0, w1), (v0, v1) = f["plot_window"]["omega"], f["plot_window"]["value"]
    b = f["boundary"]
    w, v = np.array(b["omega"], float), np.array(b["value"], float)
    inside = (w >= w0) & (w <= w1) & (v >= v0) & (v <= v1)
    out = {
        k: (np.array(x, float) if k not in TEXT_FIELDS else np.array(x, object))[inside]
        for k, x in b.items()
    }
    return out, int((~inside).sum())


def _agreement(rows):
    """(verdict, text) of the 'agree' convention over rows of (label, x, relative
    difference, name of x)."""
    holds, out = [], []
    for label, x, r, name in rows:
        ok = r <= threshold("agree")
        holds.append(ok)
        out.append(
            f"{label}: within 5 % at {_count(ok)} points, largest difference "
            f"{_pct(_nanmax(r))}, {intervals(x, ok, name)}"
        )
    return graded(np.concatenate(holds)), "; ".join(out)
