"""The paper's claims, each decided by a threshold fixed before the results,
and the report that states them with the numbers that decide them.

Every checkable sentence of the abstract, Sections 3-4 and the conclusions is a row of
``CLAIMS``: the paper's words and where they are, the threshold and where it comes from
(the paper's own wording, or one of the ``CONVENTIONS`` below, written down before any
result was looked at), the region over which it is decided, and a decider that reads the
numbers computed by the reproduction (``data``: the figure steps of reproduce.py and
evidence.py) and returns the verdict with the deciding numbers.

Verdicts (``VERDICTS``), over the points of the stated region:

- ``supported``: the criterion holds at every point;
- ``partly supported``: it holds on part of the region (the part is named);
- ``not supported``: it fails at every point where it could be decided;
- ``undecided``: no point could be decided (no converged result, or every value within
  its numerical error of the threshold).

A point where what the sentence speaks of is absent, or outside the regime the sentence
itself names, is not a point where it fails: it is not counted, in every row (convention
``vacuous``), and a claim that holds wherever it applies is supported there, the points
left out named in its row. A row that reads a sentence one of several ways says how and
why (``Claim.reading``: the report's 'How each sentence is read'). What the reproduction
finds that the paper does not state is a ``Finding`` (``FINDINGS_BEYOND``, ``findings``):
reported with its numbers under 'Findings beyond the paper', never given a verdict.

One module per part: ``rules`` (verdicts, conventions, grading), the rows in the
report's order (``orbits``: Fig. 2 and stability; ``bifurcations``: Eq. 15, 20, harmonic
balance, Eq. 8; ``speed``), and ``report`` (report.md).
"""

from . import bifurcations, orbits, speed
from .rules import FINDINGS, REGISTRY, VERDICTS

#: the parts in the report's order; each registers its rows in REGISTRY when imported
PARTS = (orbits, bifurcations, speed)
#: every claim, in the report's order (by part, then as written)
CLAIMS = [c for part in PARTS for c in REGISTRY if c.decide.__module__ == part.__name__]
#: what the reproduction finds that the paper does not state, in the report's order
FINDINGS_BEYOND = [f for part in PARTS for f in FINDINGS if f.describe.__module__ == part.__name__]


def claims(data):
    """Every claim decided on ``data``: a list of dicts (id, where, words, threshold,
    region, verdict, evidence)."""
    out = []
    for c in CLAIMS:
        verdict, evidence = c.decide(data)
        assert verdict in VERDICTS, verdict
        out.append(
            {
                "id": c.id,
                "where": c.where,
                "claim": c.words,
                "threshold": c.threshold,
                "region": c.region,
                "reading": c.reading,
                "verdict": verdict,
                "evidence": evidence,
            }
        )
    return out


def findings(data):
    """What the reproduction finds beyond the paper, on ``data``: a list of (title,
    markdown) sections for the report's 'Findings beyond the paper' (no verdicts)."""
    return [(f.title, f"*Why here:* {f.why}.\n\n{f.describe(data)}") for f in FINDINGS_BEYOND]
