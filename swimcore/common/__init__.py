"""Argument validation, atomic outputs and the numba cache: what every layer shares.
Uses nothing of swimcore."""
