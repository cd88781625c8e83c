"""Pitchforks of a model of the family in N dimensions (bifurcations/
normal_form.chain_pitchfork_coefficient, asymmetric.py): the criticality, the normal-form
coefficient of the half-period map,
against the paper's path on the paper's model and against the amplitude of the switched
asymmetric branch (eta^2 = mu / c); branch switching at the three-link pitchfork
(beta = 5.3127285806, gamma 1, omega 10, backward) against cold full-period shooting from
its points, its emanation from the pitchfork and the mirror symmetry of its two halves."""

import math
from pathlib import Path

import numpy as np
import pytest

from swimcore.bifurcations import chain
from swimcore.bifurcations.asymmetric import switch_branches
from swimcore.bifurcations.branches import continue_branch
from swimcore.bifurcations.crossing import crossing
from swimcore.dynamics import nlink, nshooting
from swimcore.model import Model
from swimcore.model.params import Params

THREE_LINK = str(Path(__file__).resolve().parents[1] / "models" / "three_link.toml")
FIELD = Params(5.2, 1.0, 10.0)


@pytest.fixture(scope="module")
def three():
    return Model(THREE_LINK)


@pytest.fixture(scope="module")
def symmetric(three):
    b = continue_branch(FIELD, "beta", 5.5, "backward", model=three)
    (sp,) = b.special_points
    assert sp["type"] == "pitchfork"
    return b, sp


@pytest.fixture(scope="module")
def switched(three, symmetric):
    b, sp = symmetric
    sp = dict(sp)
    plus, minus, criticality = switch_branches(b, sp, max_points=12, model=three)
    return sp, plus, minus, criticality


def test_paper_model_criticality_through_the_chain_path_agrees():
    """The paper's Model down the N-link path: the normal-form coefficient at the paper's
    pitchfork equals the paper path's (normal_form.pitchfork_coefficient) within its
    error estimate."""
    p = Params(4.3, 1.0, 10.0)
    (sp,) = continue_branch(p, "beta", 4.7, "backward", step_max=0.05).special_points
    at = p.replace(beta=sp["value"])
    paper = crossing(at, sp, "backward")
    forced = chain.crossing(Model(), at, sp, "symmetric", 1e-4, "backward")
    c, err = forced["criticality_coefficient"], forced["criticality_coefficient_error"]
    assert forced["normal_form_criticality"] == paper["normal_form_criticality"]
    assert abs(c - paper["criticality_coefficient"]) < err + paper["criticality_coefficient_error"]
    assert 0 < err < 0.01 * abs(c)


def _half(three, beta, z):
    """F_half(z) and its monodromy at beta (gamma 1, omega 10), one integration."""
    m = nlink.flow_map(
        FIELD.replace(beta=beta),
        z,
        FIELD.period / 2,
        1e-12,
        1e-14,
        model=three,
        sensitivities=False,
    )
    return m.z, m.monodromy


def test_criticality_agrees_with_the_switched_branch_amplitude(three, switched):
    """On the centre manifold of H = S F_half (a flip: H^2 has the pitchfork),
    H^2: eta -> (1 + 2 mu) eta - 2 c eta^3, so the asymmetric orbit's two points eta_+-
    (z0 and H(z0)) have eta_+ eta_- = -mu / c + O(eta^4), mu = m - 1 with m the half-period
    multiplier of the symmetric orbit nearest +1 at the same beta, eta = <p, z - z_sym>
    (p, q the Floquet vectors of M_half at the pitchfork, |q| = 1, <p, q> = 1): c from
    the first point of the switched branch against the coefficient of the normal form,
    and the verdict against the side the branch lies on."""
    sp, plus, _, criticality = switched
    _, Mh = _half(three, sp["value"], np.array(sp["z0"]))
    vals, vecs = np.linalg.eig(Mh)
    q = np.real(vecs[:, np.argmin(np.abs(vals - 1))])
    q /= np.linalg.norm(q)
    lvals, lvecs = np.linalg.eig(Mh.T)
    p = np.real(lvecs[:, np.argmin(np.abs(lvals - 1))])
    p /= p @ q
    beta = plus.values[1]
    sym = nlink.find_orbit(FIELD.replace(beta=beta), "backward", model=three)
    assert sym.converged and sym.method == "symmetric"
    _, Mh_sym = _half(three, beta, sym.z0)
    mu = np.real(np.linalg.eigvals(Mh_sym))
    mu = mu[np.argmin(np.abs(mu - 1))] - 1
    z = plus.z0[1]
    end, _ = _half(three, beta, z)
    Hz = nlink._reflect(end, math.pi)
    eta_plus, eta_minus = p @ (z - sym.z0), p @ (Hz - sym.z0)
    assert eta_plus * eta_minus < 0 and 1e-3 < abs(eta_plus) < 0.05
    c_amplitude = -mu / (eta_plus * eta_minus)
    c = sp["criticality_coefficient"]
    assert sp["criticality_coefficient_error"] < 1e-2 * abs(c)
    assert abs(c_amplitude - c) < 1e-3 * abs(c), (c_amplitude, c)
    assert sp["normal_form_criticality"] == criticality == "subcritical"


def test_switched_points_are_genuine_full_period_orbits(three, switched):
    """Cold full-period shooting (nshooting.find_orbit, from near the branch's z0) at a
    point of each asymmetric branch converges to that orbit, which is not symmetric:
    its theta mean is off pi, F_half(z0) != S z0, and the symmetric orbit there is
    another."""
    _sp, plus, minus, _ = switched
    for br in (plus, minus):
        assert br.model["n_links"] == 3 and br.kind == "periodic" and len(br) > 5
        i = len(br) // 2
        p = FIELD.replace(beta=float(br.values[i]))
        guess = br.z0[i] + 1e-3 * np.array([1.0, -1.0, 1.0])  # not the orbit itself
        o = nshooting.find_orbit(p, "backward", guess=guess, method="periodic", model=three)
        assert o.converged and o.method == "periodic"
        assert np.allclose(o.z0, br.z0[i], atol=1e-8)
        assert abs(o.theta_mean - br.theta_mean[i]) < 1e-8
        assert abs(o.theta_mean - math.pi) > 0.05
        assert np.allclose(o.log_multipliers, br.log_multipliers[i], atol=1e-6)
        end, _ = _half(three, p.beta, o.z0)
        assert np.max(np.abs(end - nlink._reflect(o.z0, math.pi))) > 0.05
        sym = nlink.find_orbit(p, "backward", model=three)
        assert sym.converged and np.max(np.abs(sym.z0 - o.z0)) > 0.05


def test_switched_branch_emanates_from_the_pitchfork(symmetric, switched):
    """Each branch starts on the symmetric orbit at the pitchfork; its asymmetry grows as
    sqrt(beta - beta_c) (asymmetry^2 / (beta - beta_c) the same at the first points) on
    the stable side of the symmetric orbit (a subcritical pitchfork), and the two
    branches are mirror images (theta_mean - pi opposite at the same beta)."""
    b, _ = symmetric
    sp, plus, minus, _ = switched
    k = sp["index"]
    for br in (plus, minus):
        assert br.values[0] == sp["value"] and br.stability[0] == "marginal"
        assert np.allclose(br.z0[0], sp["z0"], atol=1e-12)
        a2 = (br.theta_mean[1:4] - math.pi) ** 2 / (br.values[1:4] - sp["value"])
        assert np.all(br.values[1:] > sp["value"])  # sp["stable_side"] "above"
        assert np.ptp(a2) < 0.02 * np.mean(a2), a2
        assert not br.stable[1:].any()
    assert sp["stable_side"] == "above" and b.stable[k] and not b.stable[k - 1]
    assert abs(plus.values[1] - minus.values[1]) < 1e-10
    assert abs((plus.theta_mean[1] - math.pi) + (minus.theta_mean[1] - math.pi)) < 1e-8
    assert plus.theta_mean[1] > math.pi > minus.theta_mean[1]


def test_switch_errors_name_the_argument(three, symmetric):
    b, sp = symmetric
    with pytest.raises(ValueError, match=r"^model is required .*paper's model's only"):
        switch_branches(b, dict(sp))
    with pytest.raises(ValueError, match=r"^model is not the branch's model"):
        switch_branches(b, dict(sp), model=Model())
    off = {**sp, "value": sp["value"] - 0.05}
    with pytest.raises(ValueError, match=r"^special_point is not a pitchfork"):
        switch_branches(b, off, model=three)
    with pytest.raises(
        ValueError,
        match=r"^special_point\['nodes'\] must be finite numbers, "
        r"3 per node",
    ):
        switch_branches(b, {**sp, "nodes": sp["nodes"][:2]}, model=three)
