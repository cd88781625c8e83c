"""Outputs of every command: --out '' refused and a suffix in capitals written, the same in
every command that has --out; no JSON output holds NaN or Infinity (null, why in
``nulls``); a non-orbit's stability is unknown (null); one --grid convention over two
axes; a rerun of ``continue --out`` leaves none of its earlier branch files behind."""

import contextlib
import io
import json
import math

import numpy as np
import pytest

from swimcore import Params, find_orbit
from swimcore.bifurcations.branches import Branch
from swimcore.cli import build_parser, main
from swimcore.common import outputs
from swimcore.model import Model


def cli(*argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:
            code = exc.code
    return code, out.getvalue(), err.getvalue()


def _refuse(constant):
    raise ValueError(f"JSON holds {constant}")


def strict(text):
    """json.loads as other languages read JSON: NaN and Infinity are errors."""
    return json.loads(text, parse_constant=_refuse)


#: cheap arguments of every command that has --out (the value of --out added after)
WITH_OUT = {
    "continue": [
        *("--vary", "beta", "--from", "10", "--to", "10.1", "--gamma", "1", "--omega", "10"),
        *("--branch", "backward", "--max-points", "3"),
    ],
    "curve": [
        *("--vary", "beta", "--over", "omega", "--from", "10", "--to", "10.2", "--near", "4"),
        *("--gamma", "1", "--max-points", "3"),
    ],
    "basins": ["--beta", "10", "--gamma", "1", "--omega", "10", "--grid", "3"],
    "atlas": [
        *("--gamma", "1", "--beta", "9.9", "10", "--omega", "9.9", "10", "--grid", "2"),
        *("--workers", "1"),
    ],
    "reproduce": ["--quick"],
    "animate": ["--beta", "10", "--gamma", "1", "--omega", "10", "--branch", "backward"],
    "explore": [],
}


def test_every_command_with_out_is_listed():
    parser = build_parser()
    have = {
        name
        for name, p in parser.commands.items()
        if any("--out" in a.option_strings for a in p._actions)
    }
    assert have == set(WITH_OUT)


@pytest.mark.parametrize("command", sorted(WITH_OUT))
def test_an_empty_out_is_a_usage_error(command):
    """--out '' is a usage error in every command that writes one (never exit 0 writing
    nothing)."""
    code, out, err = cli(command, *WITH_OUT[command], "--out", "")
    assert code == 2 and out == "" and "--out" in err, (code, out, err)
    assert len(err.strip().splitlines()) == 1


def test_an_empty_plot_is_a_usage_error(tmp_path):
    code, _, err = cli("atlas", *WITH_OUT["atlas"], "--out", tmp_path / "a.nc", "--plot", "")
    assert code == 2 and "--plot" in err and not (tmp_path / "a.nc").exists()


@pytest.mark.parametrize(
    "command,suffix", [("continue", ".JSON"), ("continue", ".NPZ"), ("continue", ".Json")]
)
def test_a_suffix_in_capitals_is_written(tmp_path, command, suffix):
    """--out x.JSON failed after the work was done (the branch's suffix compared as is)."""
    path = tmp_path / f"branch{suffix}"
    code, _, err = cli(command, *WITH_OUT[command], "--out", path)
    assert code == 0, err
    b = Branch.load(path)
    assert len(b) >= 2 and b.vary == "beta"
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]


@pytest.mark.slow
@pytest.mark.parametrize(
    "command,suffix", [("curve", ".JSON"), ("basins", ".PNG"), ("basins", ".Svg"), ("atlas", ".NC")]
)
def test_a_suffix_in_capitals_is_written_by_every_command(tmp_path, command, suffix):
    path = tmp_path / f"out{suffix}"
    code, _, err = cli(command, *WITH_OUT[command], "--out", path)
    assert code == 0, err
    assert path.stat().st_size > 0
    if suffix.lower() == ".json":
        strict(path.read_text())
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]


def test_a_wrong_suffix_is_refused_before_computing(tmp_path):
    for command, suffix in (("continue", ".txt"), ("curve", ".npz"), ("basins", ".jpg")):
        code, _, err = cli(command, *WITH_OUT[command], "--out", tmp_path / f"x{suffix}")
        assert code == 2 and "--out must end in" in err, (command, err)


# ----------------------------------------------------------------- JSON without NaN


def test_dumps_makes_every_non_finite_number_null_and_says_why():
    obj = {
        "a": math.nan,
        "b": [1.0, np.float64(np.inf), {"c": -math.inf}],
        "d": np.array([1.0, np.nan]),
        "e": np.int64(3),
        "f": True,
        "g": "nan",
    }
    d = strict(outputs.dumps(obj))
    assert d["a"] is None and d["b"][1] is None and d["b"][2]["c"] is None
    assert d["d"] == [1.0, None] and d["e"] == 3 and d["f"] is True and d["g"] == "nan"
    why = d[outputs.NULLS]
    assert set(why) == {"a", "b[1]", "b[2].c", "d[1]"}
    assert "not a number" in why["a"] and "+inf" in why["b[1]"] and "-inf" in why["b[2].c"]
    assert strict(outputs.dumps({"x": 1.0})) == {"x": 1.0}  # no nulls field where none


def test_a_not_converged_orbit_says_its_stability_is_unknown():
    """A non-orbit said "stable": false where nothing is known."""
    bwd = find_orbit(Params(10, 1, 10), "backward")
    o = find_orbit(Params(10, 1, 10), "forward", guess=bwd.z0, method="periodic")
    assert not o.converged and o.stable is None and o.stability is None
    code, out, _ = cli(
        *("orbit", "--beta", "10", "--gamma", "1", "--omega", "10", "--branch", "forward"),
        *("--method", "periodic", "--guess", *map(str, bwd.z0), "--json"),
    )
    d = strict(out)
    assert code == 1 and d["converged"] is False and d["stable"] is None
    assert d["stability"] is None


def test_a_stiff_three_link_orbit_has_no_nan_beside_its_verdict():
    """stiffness = [1, 1e4]: a multiplier of modulus e^-55798 underflows; it printed as
    NaN beside "stable".  Its JSON has null, and says why; its log is finite."""
    model = Model(lengths=[1.0, 1.0, 1.0]).with_values({"stiffness[1]": 1e4})
    o = find_orbit(Params(10, 1, 10), "backward", model=model)
    assert o.converged and o.stability == "stable" and o.stable is True
    assert np.all(np.isfinite(o.log_multipliers)) and o.log_multipliers[-1] < -708
    d = strict(outputs.dumps(o.to_dict()))
    assert d["multipliers"] is None and "multipliers" in d[outputs.NULLS]
    assert all(math.isfinite(v) for v in d["log_multipliers"])
    assert d["stable"] is True
    from swimcore.cli import _format_orbit

    text = _format_orbit(o)
    assert "nan" not in text.lower() and "-> stable" in text, text


#: cheap runs of every command with --json (the paper's model)
JSON_RUNS = {
    "orbit": ["--beta", "10", "--gamma", "1", "--omega", "10", "--branch", "backward"],
    "continue": WITH_OUT["continue"],
    "transition": [
        *("--vary", "omega", "--beta", "1", "--gamma", "0.06", "--near", "2"),
        *("--method", "asymptotic"),
    ],
    "hb": ["--beta", "1", "--gamma", "0.1", "--omega", "2", "--branch", "backward"],
    "basins": WITH_OUT["basins"],
}


@pytest.mark.parametrize("command", sorted(JSON_RUNS))
def test_every_commands_json_is_strict_json(command):
    code, out, err = cli(command, *JSON_RUNS[command], "--json")
    assert code in (0, 1), err
    strict(out)


@pytest.mark.slow
@pytest.mark.parametrize(
    "argv",
    [
        ["curve", *WITH_OUT["curve"]],
        [
            *("optimize", "--objective", "speed", "--over", "omega", "--bounds", "1", "10"),
            *("--beta", "1", "--gamma", "0.1", "--branch", "backward", "--grid", "3"),
            *("--starts", "1"),
        ],
        [
            *("attractors", "--beta", "10", "--gamma", "1", "--omega", "10", "--grid", "3"),
            *("--transient", "50"),
        ],
    ],
    ids=["curve", "optimize", "attractors"],
)
def test_every_slow_commands_json_is_strict_json(argv):
    code, out, err = cli(*argv, "--json")
    assert code in (0, 1), err
    strict(out)


def test_atlas_json_is_strict_json(tmp_path):
    code, out, err = cli("atlas", *WITH_OUT["atlas"], "--out", tmp_path / "a.nc", "--json")
    assert code == 0, err
    strict(out)


def test_a_branch_file_holds_no_nan(tmp_path):
    path = tmp_path / "b.json"
    assert cli("continue", *WITH_OUT["continue"], "--out", path)[0] == 0
    strict(path.read_text())
    b = Branch.load(path)
    b.X_error[:] = np.nan  # a value not computed
    b.save(path)
    d = strict(path.read_text())
    assert all(p["X_error"] is None for p in d["points"])
    assert np.isnan(Branch.load(path).X_error).all()


# ---------------------------------------------------------------- stale branch files


def test_a_rerun_removes_its_own_stale_asymmetric_files_only(tmp_path):
    """continue --switch --out b.json wrote b.asymmetric+-1.json ...; a later run to b.json
    that finds fewer (or no --switch) left the earlier ones beside it, as if its own."""
    out = tmp_path / "b.json"
    stale = ["b.asymmetric+-1.json", "b.asymmetric--1.json", "b.asymmetric+-12.json"]
    kept = [
        "b.asymmetric+-1.npz",  # another suffix: another --out
        "c.asymmetric+-1.json",  # another stem
        "b.asymmetric+-1.json.bak",
        "b.asymmetric-1.json",
        "notes.txt",
    ]
    for name in stale + kept:
        (tmp_path / name).write_text("{}")
    code, _, err = cli("continue", *WITH_OUT["continue"], "--out", out)
    assert code == 0, err
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["b.json", *kept])


# ------------------------------------------------------------------ grid convention


@pytest.mark.parametrize(
    "argv",
    [
        pytest.param(["basins", "--beta", "10", "--gamma", "1", "--omega", "10"], id="basins"),
        pytest.param(
            ["attractors", "--beta", "10", "--gamma", "1", "--omega", "10", "--transient", "40"],
            id="attractors",
            marks=pytest.mark.slow,
        ),
    ],
)
def test_grid_n_is_the_square_grid_n_n(argv):
    code1, one, err = cli(*argv, "--grid", "3", "--json")
    assert code1 in (0, 1), err
    code2, two, _ = cli(*argv, "--grid", "3", "3", "--json")
    one, two = ({k: v for k, v in strict(t).items() if k != "seconds"} for t in (one, two))
    assert code1 == code2 and one == two
    code3, rect, err = cli(*argv, "--grid", "3", "4", "--json")
    assert code3 in (0, 1), err
    rect = strict(rect)
    assert rect.get("grid", rect.get("coverage", {}).get("grid")) == [3, 4]
    for bad in (["3", "4", "5"], ["1"], ["3", "1"]):
        code, out, err = cli(*argv, "--grid", *bad)
        assert code == 2 and "--grid" in err and out == "", (bad, err)


def test_atlas_grid_n_is_the_square_grid_n_n(tmp_path):
    base = [a for a in WITH_OUT["atlas"] if a not in ("--grid", "2")] + ["--json"]
    code, _, err = cli("atlas", *base, "--grid", "2", "--out", tmp_path / "a.nc")
    assert code == 0, err
    import xarray as xr

    with xr.open_dataset(tmp_path / "a.nc") as ds:
        assert (ds.sizes["beta"], ds.sizes["omega"]) == (2, 2)
    code, _, err = cli("atlas", *base, "--grid", "2", "3", "--out", tmp_path / "b.nc")
    assert code == 0, err
    with xr.open_dataset(tmp_path / "b.nc") as ds:
        assert (ds.sizes["beta"], ds.sizes["omega"]) == (2, 3)


def test_basins_api_takes_a_rectangular_grid():
    from swimcore.maps.basins import basins

    b = basins(Params(10, 1, 10), (3, 5), progress=False)
    assert b.labels.shape == (5, 3) and len(b.theta) == 3 and len(b.phi) == 5
