"""Symbolic derivation of the two-link magnetic microswimmer (Paul, Or & Gendelman).

``derive.core`` is the model-generic pipeline (mechanics, nondimensionalisation, variational
equations, code generation); ``derive.paper`` the paper's analysis on top of it (Eq. 5-27,
the errata, docs/derivation.md).  Each step is a function named after the paper's object and
cites its equation numbers; ``python -m derive`` regenerates ``generated/`` and
``docs/derivation.md``.
"""
