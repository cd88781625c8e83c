"""The fast paths against the reference paths they replace: the compiled
Newton against shooting.newton_python (every evaluation integrating everything), and
the integration levels against the full variational system."""

import math

import numpy as np
import pytest

from swimcore import Params, find_orbit
from swimcore.dynamics import shooting
from swimcore.dynamics.integrate import (
    FULL,
    I_LOGDET,
    I_MEAN,
    I_PHI,
    I_S,
    I_X,
    MONODROMY,
    QUADRATURES,
    SENSITIVITY,
    run,
)
from swimcore.dynamics.orbits import CENTERS
from swimcore.dynamics.shooting import kernel as shooting_newton

CASES = [
    (Params(1.1, 1.0, 2.5), "forward"),
    (Params(1.1, 1.0, 2.5), "backward"),
    (Params(10.0, 1.0, 10.0), "forward"),
    (Params(10.0, 1.0, 10.0), "backward"),
]


@pytest.mark.parametrize("params,branch", CASES)
@pytest.mark.parametrize("kind", ["symmetric", "periodic"])
def test_compiled_newton_matches_python_newton(params, branch, kind):
    center = CENTERS[branch]
    ref = find_orbit(params, branch)
    assert ref.converged
    guess = ref.z0 + np.array([0.02, -0.02])
    a = shooting.newton(params, guess, kind, center, shooting.SINGLE)
    b = shooting.newton_python(params, guess, kind, center, shooting.SINGLE)
    assert a.converged and b.converged
    assert np.abs(a.nodes - b.nodes).max() <= 1e-10
    assert a.iterations == b.iterations and a.message == b.message
    assert np.abs(a.segments.jacobians - b.segments.jacobians).max() <= 1e-9
    assert abs(a.segments.log_det - b.segments.log_det) <= 1e-9
    for name in ("x", "int_theta", "int_phi"):
        assert abs(getattr(a.segments, name) - getattr(b.segments, name)) <= 1e-10
    assert a.segments.sensitivities is None


def test_compiled_multiple_shooting_matches_python():
    p = Params(10.0, 0.06, 0.3)
    o = find_orbit(p, "backward")
    assert o.converged and o.segments > 1
    sol = o.shooting
    guess = sol.nodes + 1e-3
    a = shooting.newton(p, guess, "symmetric", math.pi, sol.mesh)
    b = shooting.newton_python(p, guess, "symmetric", math.pi, sol.mesh)
    assert a.converged and b.converged
    assert np.abs(a.nodes - b.nodes).max() <= 1e-10
    assert a.iterations == b.iterations


def test_compiled_newton_failures_match_python():
    p, center = Params(10.0, 1.0, 10.0), math.pi
    guess = np.array([math.pi + 0.5, 0.4])
    a = shooting.newton(p, guess, "symmetric", center, shooting.SINGLE, max_iter=1)
    b = shooting.newton_python(p, guess, "symmetric", center, shooting.SINGLE, max_iter=1)
    assert not a.converged and not b.converged
    assert a.message == b.message and a.iterations == b.iterations
    assert np.abs(a.nodes - b.nodes).max() <= 1e-12
    assert math.isfinite(a.segments.x) and abs(a.segments.x - b.segments.x) <= 1e-8
    # an explicit tolerance below the noise floor: a stall, reported, never accepted
    a = shooting.newton(p, guess, "symmetric", center, shooting.SINGLE, tol=1e-17)
    b = shooting.newton_python(p, guess, "symmetric", center, shooting.SINGLE, tol=1e-17)
    assert not a.converged and a.message == b.message and "stalled" in a.message
    with pytest.raises(shooting.IntegrationError, match="segment 1 of 1"):
        shooting.newton(p, guess, "symmetric", center, shooting.SINGLE, max_steps=3)
    with pytest.raises(shooting.IntegrationError, match="segment 1 of 1"):
        shooting.newton_python(p, guess, "symmetric", center, shooting.SINGLE, max_steps=3)


def test_levels_integrate_the_same_trajectory():
    """The error norm covers the state and the monodromy at every variational level, so
    every level takes the same steps: its components agree with the full system's."""
    p, z0 = Params(10.0, 1.0, 10.0), np.array([0.3, 0.1])
    full = run(p, z0, p.period, variational=FULL, rtol=1e-10, atol=1e-12)
    assert full["y"].size == 22
    for level, n in ((MONODROMY, 7), (QUADRATURES, 11), (SENSITIVITY, 17)):
        r = run(p, z0, p.period, variational=level, rtol=1e-10, atol=1e-12)
        assert r["y"].size == n and r["nfev"] == full["nfev"]
        assert np.array_equal(r["y"], full["y"][:n])
    y = full["y"]
    assert I_PHI == 2 and I_LOGDET == 6 and I_X == 7 and I_MEAN == 9 and I_S == 11
    # Liouville: the integrated log det is that of the integrated monodromy
    assert abs(np.log(np.linalg.det(y[2:6].reshape(2, 2))) - y[I_LOGDET]) < 1e-8


@pytest.mark.parametrize("params,branch", CASES)
def test_quadratures_call_site_gives_the_full_systems_bits(params, branch):
    """The QUADRATURES level has its own call site of rhs_variational (the compiler drops
    the outputs it does not use): its trajectory, x and the means are the full system's to
    the bit, from the converged orbit (find_orbit's final evaluation) and from a point off
    it, at the default tolerance and a loose one; find_orbit's X and monodromy are those of
    the full system's evaluation at its node."""
    o = find_orbit(params, branch)
    t1 = params.period / 2
    for z0, rtol in ((o.z0, 1e-11), (o.z0 + 0.3, 1e-11), (o.z0 - 0.2, 1e-6)):
        full = run(params, z0, t1, variational=FULL, rtol=rtol, atol=rtol * 1e-2)
        quad = run(params, z0, t1, variational=QUADRATURES, rtol=rtol, atol=rtol * 1e-2)
        assert quad["nfev"] == full["nfev"]
        assert np.array_equal(quad["y"], full["y"][:11])
    seg = shooting.evaluate(params, o.shooting.nodes, "symmetric", shooting.SINGLE)
    assert 2 * seg.x == o.X
    assert np.array_equal(o.shooting.segments.jacobians, seg.jacobians)
    assert o.shooting.segments.log_det == seg.log_det


def test_evaluate_needs():
    p, z = Params(10.0, 1.0, 10.0), np.array([[math.pi, 0.2]])
    full = shooting.evaluate(p, z, "symmetric", shooting.SINGLE)
    mono = shooting.evaluate(p, z, "symmetric", shooting.SINGLE, need="monodromy")
    sens = shooting.evaluate(p, z, "symmetric", shooting.SINGLE, need="sensitivities")
    assert np.array_equal(full.jacobians, mono.jacobians) and mono.sensitivities is None
    assert math.isnan(mono.x) and sens.x == full.x
    assert np.array_equal(sens.sensitivities, full.sensitivities)


def test_basin_labels_unchanged_against_a_tight_run():
    """Linear capture regions at the default tolerance: the same labels as trajectories
    followed at rtol 1e-11 into a 1e-5 ball, in fewer periods; one compiled chunk kernel
    for all chunks."""
    from swimcore.maps.basins import _basin_chunk, basins

    p = Params(10.0, 1.0, 10.0)
    fast = basins(p, 24, progress=False, chunks=5)
    tight = basins(
        p, 24, progress=False, linear_capture=False, rtol=1e-11, atol=1e-13, capture=1e-5
    )
    assert np.array_equal(fast.labels, tight.labels)
    assert fast.fractions()["not_converged"] == 0
    assert fast.periods.mean() < 0.6 * tight.periods.mean()
    assert len(_basin_chunk.signatures) == 1


def test_capture_region_is_inside_the_basin():
    """Points on the boundary of each capture region converge to its orbit."""
    from swimcore.dynamics.orbits import flow_map
    from swimcore.maps.basins import capture_region, stable_orbits

    p = Params(10.0, 1.0, 10.0)
    for _name, o in stable_orbits(p).items():
        P, R2 = capture_region(p, o)
        assert R2 > 0
        lam, vec = np.linalg.eigh(P)
        for a in np.linspace(0, 2 * math.pi, 7, endpoint=False):
            z = o.z0 + (vec / np.sqrt(lam)) @ (math.sqrt(R2) * np.array([math.cos(a), math.sin(a)]))
            for _ in range(30):
                z = flow_map(p, z, p.period, rtol=1e-11, atol=1e-13).z
            assert abs(math.remainder(z[0] - o.z0[0], 2 * math.pi)) < 1e-8
            assert abs(z[1] - o.z0[1]) < 1e-8


def test_one_specialisation_per_kernel():
    """Orbits, multiple shooting, maps at every level, basins and the atlas's compiled walk
    (with its distance to theta = +-pi/2 at gamma = 0, where it passes module constants)
    share one compiled copy of each kernel (a literal constant passed by a compiled caller
    would add one)."""
    from swimcore.dynamics import integrate
    from swimcore.maps import basins as B
    from swimcore.maps.atlas import atlas

    ds = atlas(
        0.0,
        beta=(2.0, 12.0),
        omega=(0.2, 2.0),
        grid=(3, 3),
        log=("beta", "omega"),
        workers=1,
        progress=False,
    )
    assert int(ds["backward_unresolved"].sum()) >= 1  # the distance's full path ran
    p = Params(10.0, 1.0, 10.0)
    find_orbit(p, "backward")
    find_orbit(Params(10.0, 0.06, 0.3), "backward")
    for level in (False, True, MONODROMY, QUADRATURES, SENSITIVITY):
        run(p, np.array([0.3, 0.1]), 1.0, variational=level)
    B.basins(p, 4, progress=False)
    for f in (
        integrate.integrate_level,
        integrate.derivative,
        shooting_newton._flow_nodes,
        shooting_newton._newton_kernel,
        shooting.solve_cyclic,
        B._follow_regions,
        B._decreases,
    ):
        assert len(f.signatures) <= 1, (f.__name__, f.signatures)  # 0: from the cache
