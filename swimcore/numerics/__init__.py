"""Problem-agnostic numerical methods: the pseudo-arclength continuation driver (a small
duck-typed problem, as pacopy's).  Uses swimcore.common only."""
