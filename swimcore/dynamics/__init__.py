"""Trajectories of the model: the compiled integrator, the stroboscopic map, shooting for
periodic orbits, Floquet multipliers, simulation and the scipy reference. Uses model, common."""
