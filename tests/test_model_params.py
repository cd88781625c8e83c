"""Model parameters at run time: the parametric package of N links
(derive/core/family.py's parametric_package) against a model's own package and the paper's
path, the flow's sensitivities dz/dq, dx/dq against central differences of the flow at
changed values, the orbit's dz0/dq and dV/dq by the implicit function theorem against
central differences of orbits found at changed values, and Model.with_values' errors."""

import numpy as np
import pytest

from swimcore import find_orbit
from swimcore.dynamics import nlink
from swimcore.model import Model
from swimcore.model.params import Params

P = Params(1.0, 0.1, 3.0)
#: the paper's model with a longer, magnetised tail (a parametric model: no derivation)
VARIED = {"lengths[1]": 1.3, "magnetization[1]": 0.2}


def test_parametric_model_at_the_papers_values_matches_the_papers_path():
    """The paper's model through the parametric package (kernel solve, q at run time)
    against generated/ (closed form, the paper's path): the same orbit."""
    paper = find_orbit(P, "backward")
    par = Model().with_values({})
    assert par.parametric and not par.is_paper and par.spec == Model().spec
    o = find_orbit(P, "backward", model=par)
    assert isinstance(o, nlink.ChainOrbit)
    assert np.max(np.abs(o.z0 - paper.z0)) < 1e-9
    assert abs(o.V - paper.V) < 1e-10
    assert np.max(np.abs(o.log_multipliers - paper.log_multipliers)) < 1e-8


@pytest.mark.slow
def test_parametric_model_matches_the_models_own_package():
    """A model at changed values (parametric) against the same model derived on its own
    (its values compiled in): the same orbit to 1e-12."""
    par = Model().with_values(VARIED)
    own = Model(lengths=[1.0, 1.3], magnetization=[1.0, 0.2])
    assert par.spec.content_hash() == own.content_hash and not own.parametric
    a, b = (find_orbit(P, "backward", model=m) for m in (par, own))
    assert a.converged and b.converged
    assert np.max(np.abs(a.z0 - b.z0)) < 1e-12 and abs(a.V - b.V) < 1e-12
    assert np.max(np.abs(a.log_multipliers - b.log_multipliers)) < 1e-10


def _changed(model, name, h):
    return model.with_values({name: model.value(name) + h})


def test_flow_model_sensitivities_against_central_differences():
    """dz/dq and dx/dq at fixed t1 (the flow's MODEL level) against central differences of
    the flow at changed values, for every model parameter of two links."""
    model = Model().with_values(VARIED)
    z0, t1, h = np.array([3.0, 0.4]), 0.8, 1e-5
    m = nlink.flow_map(P, z0, t1, model=model, model_sensitivities=True)
    plain = nlink.flow_map(P, z0, t1, model=model)
    assert np.array_equal(m.z, plain.z) and m.x == plain.x  # the same steps
    assert m.dz_dq.shape == (2, len(model.model_parameter_names))
    for k, name in enumerate(model.model_parameter_names):
        up, down = (nlink.flow_map(P, z0, t1, model=_changed(model, name, s)) for s in (h, -h))
        assert np.max(np.abs(m.dz_dq[:, k] - (up.z - down.z) / (2 * h))) < 1e-7, name
        assert abs(m.dx_dq[k] - (up.x - down.x) / (2 * h)) < 1e-7, name


@pytest.mark.parametrize(
    "name", ["lengths[1]", "magnetization[1]", "drag_ratio", "magnetization_angle[0]", "omega"]
)
def test_orbit_derivatives_against_central_differences(name):
    """dz0/dq and dV/dq (and a field parameter's) by the implicit function theorem against
    central differences of orbits found at changed values; a magnetisation angle breaks
    the half-period symmetry (the orbits beside are shot on the full period)."""
    model = Model().with_values(VARIED)
    o = find_orbit(P, "backward", model=model)
    d = nlink.orbit_derivatives(o)
    k, h = d.names.index(name), 1e-5
    if name == "omega":
        near = [
            find_orbit(P.replace(omega=P.omega + s), "backward", guess=o.z0, model=model)
            for s in (h, -h)
        ]
    else:
        near = [
            find_orbit(P, "backward", guess=o.z0, model=_changed(model, name, s)) for s in (h, -h)
        ]
    assert all(x.converged for x in near)
    fd_z0 = (near[0].z0 - near[1].z0) / (2 * h)
    fd_V = (near[0].V - near[1].V) / (2 * h)
    assert np.max(np.abs(d.dz0[:, k] - fd_z0)) < 1e-6
    assert abs(d.dV[k] - fd_V) < 1e-7 * max(1.0, abs(fd_V))
    assert abs(d.dX[k] - (near[0].X - near[1].X) / (2 * h)) < 1e-6


@pytest.mark.parametrize(
    "values, message",
    [
        (
            {"length[1]": 2.0},
            r"^values: unknown model parameter 'length\[1\]' \(the model "
            r"parameters of 2 links: lengths\[1\], magnetization\[0\]",
        ),
        (
            {"lengths[0]": 2.0},
            r"^values: unknown model parameter 'lengths\[0\]' \(lengths\[0\] "
            r"is the unit, 1\)$",
        ),
        ({"lengths[2]": 2.0}, r"^values: unknown model parameter 'lengths\[2\]'"),
        ({"lengths[1]": -1.0}, r"^lengths\[1\] must be"),
        ({"drag_ratio": 0.0}, r"^drag_ratio must be"),
        ({"magnetization[0]": 0.0}, r"^magnetization must not be all 0"),
        ({"ellipticity": float("nan")}, r"^ellipticity must be"),
    ],
)
def test_with_values_errors_name_the_key(values, message):
    with pytest.raises(ValueError, match=message) as err:
        Model().with_values(values)
    assert "\n" not in str(err.value)


def test_replace_and_with_values_agree():
    a = Model().replace(lengths=[1, 2])
    b = Model().with_values({"lengths[1]": 2})
    assert a == b and a.parametric and a.q[0] == 2.0
    assert Model(a).parametric  # a Model of a Model keeps its code path
    assert a.value("lengths[1]") == 2.0
    assert np.array_equal(Model().q, Model().with_values({}).q)
