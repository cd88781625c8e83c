"""Approximate periodic orbits: first-harmonic balance (Eq. 12-15, 20, 27) and N-harmonic
balance of Eq. 4 or Eq. 8. Uses dynamics, model, common."""
