"""Families of orbits: pseudo-arclength continuation, branches and their bifurcations, normal
forms, two-parameter curves, speed optima. Uses approximations, dynamics, model, common."""
