"""Symbolic derivation of the two-link magnetic microswimmer (Paul, Or & Gendelman).

Each step is a function named after the paper's object and cites its equation
numbers; ``python -m derive`` regenerates ``generated/`` and ``docs/derivation.md``.
"""
