"""What a basin computation gives (basins.py for the paper's model, chain_basins.py for
any other model of the family): the labels, the period budget, the capture region's
size, and the Basins result."""

from dataclasses import dataclass

import numpy as np

from ..model.params import Params

NOT_CONVERGED, OTHER = -1, -2
#: the largest period budget per trajectory
MAX_PERIODS = 100_000
#: the linear capture region's largest semi-axis, before any halving
REGION_AXIS = 0.25


@dataclass
class Basins:
    """The basins on a grid: ``labels[i, j]`` is the label of the initial condition
    (theta[j], phi[i]), rows phi and columns theta (np.meshgrid(theta, phi); imshow with
    origin="lower" puts theta across, phi up): the index of the attractor reached in
    ``attractor_names``, NOT_CONVERGED (-1) or OTHER (-2)."""

    params: Params
    theta: np.ndarray  # grid axes
    phi: np.ndarray
    labels: np.ndarray  # (len(phi), len(theta)): attractor index, -1 or -2
    attractor_names: list
    attractors: np.ndarray  # z0 of each attractor
    periods: np.ndarray

    def fractions(self):
        n = self.labels.size
        out = {
            name: float(np.count_nonzero(self.labels == i)) / n
            for i, name in enumerate(self.attractor_names)
        }
        out["other"] = float(np.count_nonzero(self.labels == OTHER)) / n
        out["not_converged"] = float(np.count_nonzero(self.labels == NOT_CONVERGED)) / n
        return out

    def to_dict(self):
        return {
            **self.params.as_dict(),
            "grid": [len(self.theta), len(self.phi)],
            "theta_range": [float(self.theta[0]), float(self.theta[-1])],
            "phi_range": [float(self.phi[0]), float(self.phi[-1])],
            "attractors": {n: z.tolist() for n, z in zip(self.attractor_names, self.attractors)},
            "fractions": self.fractions(),
            "mean_periods": float(self.periods.mean()),
        }
