"""The paper's claims, each decided by a threshold fixed before the results (issue 12),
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

One module per part: ``rules`` (verdicts, conventions, grading), the rows in the
report's order (``orbits``: Fig. 2 and stability; ``bifurcations``: Eq. 15, 20, harmonic
balance, Eq. 8; ``speed``), and ``report`` (report.md).
"""
from . import bifurcations, orbits, speed
from .rules import REGISTRY, VERDICTS

#: the parts in the report's order; each registers its rows in REGISTRY when imported
PARTS = (orbits, bifurcations, speed)
#: every claim, in the report's order (by part, then as written)
CLAIMS = [c for part in PARTS for c in REGISTRY if c.decide.__module__ == part.__name__]


def claims(data):
    """Every claim decided on ``data``: a list of dicts (id, where, words, threshold,
    region, verdict, evidence)."""
    out = []
    for c in CLAIMS:
        verdict, evidence = c.decide(data)
        assert verdict in VERDICTS, verdict
        out.append({"id": c.id, "where": c.where, "claim": c.words, "threshold": c.threshold,
                    "region": c.region, "verdict": verdict, "evidence": evidence})
    return out
