"""Maps over parameter and state space: the stability atlas (local or Dask), basins of
attraction, stable manifolds, and their plots. Uses bifurcations and everything below."""
