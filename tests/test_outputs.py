"""Output folders and files of reproduce and atlas.

A folder that is not empty and not an earlier output of the same command is refused, exit
2, before anything is computed, and its files survive; an earlier output is replaced; the
current folder is never replaced; folders and files get the user's umask; output paths
are checked before computing, and a failed run leaves nothing behind.  Computations are
replaced by stubs that fail the test when called (the checks must come first) or by a
fast fake, except in the two script runs at the end.
"""

import contextlib
import importlib
import io
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from swimcore.cli import main
from swimcore.common import outputs
from swimcore.paper import reproduce

A = importlib.import_module("swimcore.maps.atlas")  # the module (swimcore.atlas is the function)
T = importlib.import_module("swimcore.maps.tiles")  # one tile's computation

ROOT = Path(__file__).resolve().parents[1]
#: a window where both symmetric orbits converge at once (Fig. 2(b))
FAST = [
    "--gamma",
    "1",
    "--beta",
    "9.9",
    "10",
    "--omega",
    "9.9",
    "10",
    "--grid",
    "2",
    "2",
    "--workers",
    "1",
]


def cli(*argv):
    """main(argv) in this process: (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:
            code = exc.code
    return code, out.getvalue(), err.getvalue()


def usage_error(result, *words):
    code, out, err = result
    assert code == 2 and not out, result
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    for w in words:
        assert w in err, (w, err)
    return err


def _never(*args, **kwargs):
    raise AssertionError("computed before the outputs were checked")


def _block_tiles(monkeypatch):
    """Every tile of the atlas fails the test when called."""
    for kind in A.TILE_FUNCTIONS:
        monkeypatch.setitem(A.TILE_FUNCTIONS, kind, _never)


@pytest.fixture
def no_computing(monkeypatch):
    """Every step of reproduce and every tile of the atlas fail the test when called."""
    for name in reproduce.STEP_NAMES:
        monkeypatch.setattr(reproduce, name, _never)
    _block_tiles(monkeypatch)


def _fake_figures(out, cfg, data):
    for name in reproduce.FIGURES:
        for ext in ("png", "pdf"):
            (out / f"{name}.{ext}").write_text(f"{name} {data['mode']}")


@pytest.fixture
def fake_reproduce(monkeypatch):
    """reproduce with its figure steps, claims and report replaced by fast fakes."""
    monkeypatch.setattr(reproduce, "fig2", _fake_figures)
    for name in reproduce.STEP_NAMES[1:]:  # all but fig2
        monkeypatch.setattr(reproduce, name, lambda out, cfg, data: None)
    monkeypatch.setattr(
        reproduce,
        "claims",
        lambda data: [{"id": "c1", "claim": "one", "verdict": "supported", "evidence": "e"}],
    )
    monkeypatch.setattr(reproduce, "_report", lambda *a: "# report\n")


def _tree(folder):
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for p in Path(folder).rglob("*")
        if p.is_file()
    }


# ------------------------------------------------------------- class 1: data loss


def _user_folders(tmp_path):
    """Folders holding a user's files, each a way of not being an earlier output."""
    plain = tmp_path / "userdata"
    plain.mkdir()
    (plain / "thesis.tex").write_text("months of work")
    nested = tmp_path / "nested"
    (nested / "sub").mkdir(parents=True)
    (nested / "sub" / "data.csv").write_text("1,2")
    other = tmp_path / "other"
    other.mkdir()
    (other / "manifest.json").write_text(json.dumps({"command": "make", "files": {}}))
    (other / "a.txt").write_text("a")
    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "manifest.json").write_text("{not json")
    hidden = tmp_path / "hidden"
    hidden.mkdir()
    (hidden / ".config").write_text("x")
    return [plain, nested, other, broken, hidden]


def test_reproduce_refuses_a_folder_that_is_not_its_output(tmp_path, no_computing):
    # reproduce --out userdata must not delete the user's files (and exit 0)
    for folder in _user_folders(tmp_path):
        before = _tree(folder)
        t0 = time.perf_counter()
        usage_error(
            cli("reproduce", "--quick", "--out", folder), "--out", "not empty", "left alone"
        )
        assert time.perf_counter() - t0 < 5
        assert _tree(folder) == before
        with pytest.raises(ValueError, match=r"^out .*not an earlier output of reproduce"):
            reproduce.reproduce(folder, quick=True, progress=False)
        assert _tree(folder) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["userdata", "nested", "other", "broken", "hidden"]
    )  # no temporary left


def test_reproduce_replaces_its_earlier_output_only(tmp_path, fake_reproduce):
    out = tmp_path / "rep"
    assert cli("reproduce", "--quick", "--out", out)[0] == 0
    first = outputs.read_manifest(out)
    assert first["command"] == "python -m swimcore reproduce --quick"
    (out / "fig2a.png").write_text("edited by hand")  # still one of its files
    assert cli("reproduce", "--out", out)[0] == 0  # a full run over a quick one
    assert outputs.read_manifest(out)["mode"] == "full"
    assert (out / "fig2a.png").read_text() == "fig2a full"
    (out / "my notes.txt").write_text("mine")  # a file it did not write
    before = _tree(out)
    usage_error(cli("reproduce", "--quick", "--out", out), "my notes.txt")
    assert _tree(out) == before
    empty = tmp_path / "empty"
    empty.mkdir()
    assert cli("reproduce", "--quick", "--out", empty)[0] == 0
    assert outputs.read_manifest(empty)["complete"]


def test_current_folder_is_never_replaced(tmp_path, monkeypatch, fake_reproduce):
    # cd dir && reproduce --out . must not empty the folder, nor leave it mode 0700
    work = tmp_path / "work"
    (work / "inner").mkdir(parents=True)
    (work / "keep.txt").write_text("keep")
    monkeypatch.chdir(work)
    for out in (".", "./", str(work), ".."):
        usage_error(cli("reproduce", "--quick", "--out", out), "--out", "left alone")
        assert (work / "keep.txt").read_text() == "keep" and Path.cwd() == work
    monkeypatch.chdir(work / "inner")  # empty, but the current one
    usage_error(cli("reproduce", "--quick", "--out", "."), "the current folder")
    assert Path.cwd() == work / "inner" and not any((work / "inner").iterdir())
    # an earlier output that is the current folder is not replaced either
    assert cli("reproduce", "--quick", "--out", work / "rep")[0] == 0
    monkeypatch.chdir(work / "rep")
    usage_error(cli("reproduce", "--quick", "--out", "."), "the current folder")
    assert outputs.read_manifest(work / "rep")["complete"]


@pytest.fixture
def umask():
    def set_mask(mask):
        os.umask(mask)

    old = os.umask(0o022)
    yield set_mask
    os.umask(old)


@pytest.mark.parametrize("mask", [0o022, 0o027, 0o002])
def test_outputs_follow_the_umask(tmp_path, fake_reproduce, umask, mask):
    # reproduce's folder and files follow the umask, not 0700 whatever it is
    umask(mask)
    out = tmp_path / "rep"
    reproduce.reproduce(out, quick=True, progress=False)
    assert out.stat().st_mode & 0o777 == 0o777 & ~mask
    for f in out.iterdir():
        assert f.stat().st_mode & 0o777 == 0o666 & ~mask, f
    ds = A.atlas(
        1.0,
        beta=(9.9, 10.0),
        omega=(9.9, 10.0),
        grid=(2, 2),
        workers=1,
        progress=False,
        out=tmp_path / "a.nc",
        keep_tiles=True,
    )
    ds.close()
    tiles = tmp_path / "a.nc.tiles"
    assert tiles.stat().st_mode & 0o777 == 0o777 & ~mask
    for f in [tmp_path / "a.nc", *tiles.iterdir()]:
        assert f.stat().st_mode & 0o777 == 0o666 & ~mask, f


def test_atlas_refuses_a_tiles_folder_that_is_not_its_checkpoint(tmp_path, no_computing):
    # a checkpoint folder's *.npz files are not deleted unless they are the atlas's own
    out = tmp_path / "a.nc"
    tiles = tmp_path / "a.nc.tiles"
    tiles.mkdir()
    np.savez(tiles / "g0-b0-o0.npz", mine=np.arange(3))  # a tile's name, not ours
    before = _tree(tiles)
    for extra in ([], ["--resume"]):
        usage_error(cli("atlas", *FAST, "--out", out, *extra), "tiles folder", "no atlas.json")
    with pytest.raises(ValueError, match=r"^checkpoint .*no atlas.json"):
        A.atlas(1.0, grid=(2, 2), workers=1, progress=False, checkpoint=tiles)
    with pytest.raises(ValueError, match=r"^basin_grid"):  # the argument first
        A.basin_atlas(1.0, grid=(2, 2), basin_grid=1, progress=False, checkpoint=tiles)
    with pytest.raises(ValueError, match=r"^checkpoint .*no atlas.json"):
        A.basin_atlas(1.0, grid=(2, 2), workers=1, progress=False, checkpoint=tiles)
    assert _tree(tiles) == before and not out.exists()
    # a checkpoint of ours with a user's file beside its tiles
    other = tmp_path / "b.nc.tiles"
    A.Checkpoint(other, {"key": "k", "spec": {}}, resume=False)
    (other / "README").write_text("mine")
    usage_error(cli("atlas", *FAST, "--out", tmp_path / "b.nc"), "README")
    assert (other / "README").read_text() == "mine"


@pytest.mark.parametrize("text", ["", "{not json", "[1, 2]", '{"spec": {}}'])
def test_corrupt_checkpoint_marker_names_the_file(tmp_path, no_computing, text):
    tiles = tmp_path / "a.nc.tiles"
    tiles.mkdir()
    (tiles / "atlas.json").write_text(text)
    for extra in ([], ["--resume"]):
        err = usage_error(cli("atlas", *FAST, "--out", tmp_path / "a.nc", *extra))
        assert str(tiles / "atlas.json") in err
    assert (tiles / "atlas.json").read_text() == text


#: the atlas of FAST through the API
FAST_API = dict(gamma=1.0, beta=(9.9, 10.0), omega=(9.9, 10.0), grid=(2, 2), workers=1)


def _interrupted(tmp_path, **changes):
    """The tiles folder an interrupted atlas run to a.nc leaves (FAST_API with
    ``changes``): its own atlas.json and tiles (kept by keep_tiles, the .nc removed)."""
    A.atlas(
        **{**FAST_API, **changes},
        progress=False,
        out=tmp_path / "a.nc",
        keep_tiles=True,
    ).close()
    (tmp_path / "a.nc").unlink()
    return tmp_path / "a.nc.tiles"


def test_atlas_replaces_its_own_checkpoint(tmp_path):
    tiles = _interrupted(tmp_path)
    np.savez(tiles / "g0-b5-o5.npz", x=np.zeros(2))  # a stale tile of its own name pattern
    rc, _, err = cli("atlas", *FAST, "--out", tmp_path / "a.nc")
    assert rc == 0 and (tmp_path / "a.nc").exists() and not tiles.exists(), err


@pytest.mark.parametrize(
    "other",
    [dict(grid=(2, 3)), dict(gamma=0.9), dict(omega=(9.8, 10.0)), dict(log=("beta",))],
    ids=["grid", "gamma", "omega", "log"],
)
def test_atlas_leaves_another_runs_checkpoint_alone(tmp_path, monkeypatch, other):
    """A new run to the same --out with other settings: the interrupted run's tiles are
    refused (one line, exit 2) before anything is computed, not deleted; resuming that
    run still finds every one of them."""
    tiles = _interrupted(tmp_path, **other)
    before = _tree(tiles)
    _block_tiles(monkeypatch)
    err = usage_error(cli("atlas", *FAST, "--out", tmp_path / "a.nc"), "another atlas run")
    assert str(tiles) in err and _tree(tiles) == before
    monkeypatch.undo()
    ds = A.atlas(
        **{**FAST_API, **other},
        progress=False,
        out=tmp_path / "a.nc",
        resume=True,
    )
    assert ds.attrs["tiles_reused"] == ds.attrs["tiles"]


# --------------------------------------- class 5: outputs checked before computing


def test_atlas_outputs_checked_before_computing(tmp_path, no_computing):
    # each of these fails before the atlas is computed, and creates no folder
    (tmp_path / "dir.nc").mkdir()
    (tmp_path / "dir.png").mkdir()
    (tmp_path / "dir.png" / "f").write_text("a file")
    missing = tmp_path / "missing"
    cases = [
        (["--out", tmp_path / "dir.nc"], "is a folder"),
        (["--out", missing / "a.nc"], "does not exist"),
        (["--out", tmp_path / "a.txt"], "--out must end in .nc"),
        (["--out", tmp_path / "a.nc", "--plot", missing / "p.png"], "--plot"),
        (["--out", tmp_path / "a.nc", "--plot", tmp_path / "dir.png"], "--plot"),
        (["--out", tmp_path / "a.nc", "--plot", tmp_path / "p.jpg"], "--plot"),
        (["--out", tmp_path / "a.nc", "--basins", "16", "--plot", tmp_path / "b.png"], "--plot"),
        (["--out", tmp_path / "a.nc", "--basins", "3000"], "2048"),
        (["--out", tmp_path / "a.nc", "--grid", "100000", "100000"], "4,000,000"),
        (["--out", tmp_path / "a.nc", "--grid", "2000", "2001"], "4,000,000"),
    ]
    for argv, words in cases:
        t0 = time.perf_counter()
        usage_error(cli("atlas", *FAST, *argv), words)
        assert time.perf_counter() - t0 < 5, argv
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dir.nc", "dir.png"]
    # the API alike, naming its arguments
    for kw, words in [
        ({"out": tmp_path / "dir.nc"}, "out "),
        ({"out": "x.txt"}, "out "),
        ({"plot": missing / "p.png"}, "plot "),
        ({"plot": tmp_path / "dir.png"}, "plot "),
        ({"checkpoint": tmp_path / "dir.png" / "f"}, "checkpoint "),
    ]:
        with pytest.raises(ValueError, match=f"^{words}"):
            A.atlas(1.0, grid=(2, 2), workers=1, progress=False, **kw)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dir.nc", "dir.png"]


def test_unreachable_scheduler_leaves_nothing(tmp_path, no_computing):
    # a failed --scheduler tcp://127.0.0.1:1 must not leave a.nc.tiles/atlas.json behind
    pytest.importorskip("distributed")
    import dask

    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        usage_error(
            cli("atlas", *FAST, "--out", tmp_path / "a.nc", "--scheduler", "tcp://127.0.0.1:1"),
            "--scheduler tcp://127.0.0.1:1",
            "cannot connect",
        )
        with pytest.raises(ValueError, match=r"^scheduler tcp://127.0.0.1:1: cannot connect"):
            A.basin_atlas(
                1.0,
                grid=(2, 2),
                progress=False,
                out=tmp_path / "b.nc",
                scheduler="tcp://127.0.0.1:1",
            )
    assert list(tmp_path.iterdir()) == []


def test_failed_first_tile_leaves_nothing(tmp_path, monkeypatch):
    # a run that fails in its first tile leaves no tiles folder (nor atlas.json)
    def fails(task):
        raise RuntimeError("this tile failed")

    monkeypatch.setitem(A.TILE_FUNCTIONS, "orbits", fails)
    code, _, err = cli("atlas", *FAST, "--out", tmp_path / "a.nc", "--plot", tmp_path / "a.png")
    assert code == 1 and "this tile failed" in err
    assert list(tmp_path.iterdir()) == []


def test_plot_is_written_where_it_says(tmp_path):
    # atlas --basins N --plot b.png must not say "wrote b.png" and write nothing
    code, out, _ = cli("atlas", *FAST, "--out", tmp_path / "a.nc", "--plot", tmp_path / "a.svg")
    assert code == 0 and f"wrote {tmp_path / 'a.svg'}" in out
    assert (tmp_path / "a.svg").read_text().lstrip().startswith("<?xml")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.nc", "a.svg"]  # no part files


# --------------------------------------------- scripts without a __main__ guard

SCRIPT = """import swimcore
ds = swimcore.atlas(1.0, beta=(9.9, 10.0), omega=(9.9, 10.0), grid=(2, 2), tile=(1, 2),
                    workers={workers}, progress=False)
print(int(ds.forward_converged.sum()))
"""


def _run_script(tmp_path, workers):
    script = tmp_path / f"s{workers}.py"
    script.write_text(SCRIPT.format(workers=workers))
    env = dict(
        os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])
    )
    proc = subprocess.Popen(
        [sys.executable, str(script)],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    children = set()  # multiprocessing's: spawn workers, resource tracker
    psutil = pytest.importorskip("psutil")
    try:
        while proc.poll() is None:
            with contextlib.suppress(psutil.Error):
                children |= {
                    " ".join(c.cmdline())
                    for c in psutil.Process(proc.pid).children(recursive=True)
                    if "multiprocessing" in " ".join(c.cmdline())
                }
            time.sleep(0.05)
        out, err = proc.communicate(timeout=120)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, 9)
    return proc.returncode, out, err, children


@pytest.mark.slow
def test_one_worker_runs_in_the_calling_process(tmp_path):
    # workers=1 starts no spawn worker, which would run the unguarded script again and
    # fail in multiprocessing's bootstrap
    code, out, err, children = _run_script(tmp_path, 1)
    assert code == 0 and out.split() == ["4"], err[-2000:]  # 2 x 2, all converged
    assert not children  # no worker process, no resource tracker


def test_more_workers_say_what_a_script_needs(tmp_path):
    code, out, err, children = _run_script(tmp_path, 2)
    assert code == 1 and not out and not children
    last = err.strip().splitlines()[-1]
    assert (
        last.startswith("ValueError: workers 2: worker processes run") and "if __name__ == " in last
    ), err[-2000:]
