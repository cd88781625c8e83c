"""The animations (swimcore.visual.animation): what each frame draws is the simulated
motion (the head's centre at the trajectory's x, y, each link at its angle and length),
the files are of their format with every frame, and bad input is one line, exit 2, before
any work."""

import dataclasses
import math

import numpy as np
import pytest
from matplotlib import animation as mpl_animation
from PIL import Image

from swimcore import Params, find_orbit, simulate
from swimcore.cli import main
from swimcore.model import Model
from swimcore.visual import animation, geometry

P = Params(10.0, 1.0, 10.0)
THREE = "models/three_link.toml"


def _drawn(anim, k, panel=0):
    """The links' ends as drawn in frame k: (N + 1, 2) from the link segments' data."""
    anim._draw_frame(k)
    links = anim.panel_artists[panel].links
    ends = [np.column_stack(line.get_data())[0] for line in links]
    ends.append(np.column_stack(links[-1].get_data())[1])
    return np.array(ends, dtype=float)


def test_chain_points_follow_the_geometry():
    """Three links of lengths 1, 0.7, 1.3: each link's centre is X_1 - (l_1/2) t_1 - ... -
    (l_i/2) t_i (docs/models.md, 'Geometry'), link i at theta - (phi_1 + ... + phi_{i-1})."""
    lengths = [1.0, 0.7, 1.3]
    z = np.array([0.4, -0.9, 0.5])
    x, y = 0.3, -0.2
    pts = geometry.chain_points(lengths, z, x, y)
    angles = [z[0], z[0] - z[1], z[0] - z[1] - z[2]]
    t = [np.array([math.cos(a), math.sin(a)]) for a in angles]
    centres = [
        np.array([x, y]),
        np.array([x, y]) - 0.5 * lengths[0] * t[0] - 0.5 * lengths[1] * t[1],
        np.array([x, y]) - 0.5 * lengths[0] * t[0] - lengths[1] * t[1] - 0.5 * lengths[2] * t[2],
    ]
    np.testing.assert_allclose(geometry.link_centres(pts), centres, atol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(np.diff(pts, axis=0), axis=1), lengths)


def test_each_frame_draws_the_simulated_motion():
    """Frame k of the backward orbit: the head link's midpoint is the simulated (x, y) at
    t_k (an independent simulate from the orbit's z0), its direction theta, the joint's
    angle phi, every link its length; the clock says t/T."""
    anim = animation.animate(P, "backward", periods=0.5, frames_per_period=8, dpi=40)
    assert isinstance(anim, mpl_animation.Animation)
    o = find_orbit(P, "backward")
    tr = simulate(P, o.z0, 0.5, samples_per_period=8)
    assert len(anim.motion.t) == len(tr.t) == 5
    for k in range(5):
        ends = _drawn(anim, k)
        np.testing.assert_allclose(0.5 * (ends[0] + ends[1]), [tr.x[k], tr.y[k]], atol=1e-9)
        head, tail = ends[0] - ends[1], ends[1] - ends[2]
        assert math.atan2(head[1], head[0]) == pytest.approx(
            geometry.wrap(tr.theta[k], math.atan2(head[1], head[0])), abs=1e-9
        )
        turn = math.atan2(head[1], head[0]) - math.atan2(tail[1], tail[0])
        assert geometry.wrap(turn, tr.phi[k]) == pytest.approx(tr.phi[k], abs=1e-9)
        np.testing.assert_allclose(np.linalg.norm([head, tail], axis=1), [1.0, 1.0])
        clock = anim.panel_artists[0].clock.get_text()
        assert float(clock.split("=")[1]) == pytest.approx(tr.t[k] / P.period, abs=0.006)
    # the field's arrow is B(t) of the last frame drawn
    u, v = anim.panel_artists[0].field.U[0], anim.panel_artists[0].field.V[0]
    assert (u, v) == pytest.approx((P.gamma, P.beta * math.sin(P.omega * tr.t[4])))


@pytest.mark.slow
def test_both_share_one_time_axis_and_three_links_draw():
    """``both`` draws the forward and backward orbits side by side at the same times; a
    three-link model draws three links whose head is at its simulated (x, y).  (Slow: the
    first use of the three-link model in a process loads its compiled flow, 7 to 40 s.)"""
    model = Model(THREE)
    anim = animation.animate(P, "both", model=model, periods=0.25, frames_per_period=8, dpi=40)
    forward, backward = anim.motion.panels
    assert (forward.branch, backward.branch) == ("forward", "backward")
    np.testing.assert_array_equal(forward.trajectory.t, backward.trajectory.t)
    o = find_orbit(P, "forward", model=model)
    tr = simulate(P, o.z0, 0.25, samples_per_period=8, model=model)
    ends = _drawn(anim, 2, panel=0)
    assert ends.shape == (4, 2)
    np.testing.assert_allclose(0.5 * (ends[0] + ends[1]), [tr.x[2], tr.y[2]], atol=1e-9)


def test_from_rest_starts_at_the_static_equilibrium():
    """From rest, frame 0 is the straight chain pointing along -x (backward) with the head
    at the origin; the motion is the simulation from there, not the orbit."""
    anim = animation.animate(P, "backward", periods=0.25, frames_per_period=8, from_rest=True)
    ends = _drawn(anim, 0)
    np.testing.assert_allclose(ends, [[-0.5, 0.0], [0.5, 0.0], [1.5, 0.0]], atol=1e-12)
    tr = simulate(P, (math.pi, 0.0), 0.25, samples_per_period=8)
    np.testing.assert_allclose(0.5 * (_drawn(anim, 2)[0] + _drawn(anim, 2)[1]), [tr.x[2], tr.y[2]])
    assert not anim.motion.panels[0].periodic


def test_an_orbit_that_does_not_converge(monkeypatch, tmp_path, capsys):
    """An orbit that does not converge animates nothing (exit 1, no file); from rest the
    motion is animated and the note says it is no periodic orbit."""
    real = animation.find_orbit

    def failing(params, branch, model=None):
        return dataclasses.replace(real(params, branch, model=model), converged=False)

    monkeypatch.setattr(animation, "find_orbit", failing)
    args = ["animate", "--beta", "10", "--gamma", "1", "--omega", "10", "--branch", "backward"]
    out = tmp_path / "a.gif"
    small = ["--periods", "0.25", "--frames-per-period", "8", "--dpi", "30"]
    assert main([*args, *small, "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "did not converge" in err[0] and "nothing animated" in err[0]
    assert not out.exists()
    assert main([*args, *small, "--from-rest", "--out", str(out)]) == 0
    assert "no periodic orbit" in capsys.readouterr().err
    assert Image.open(out).n_frames == 3


def test_gif_has_every_frame(tmp_path, capsys):
    """The command writes a GIF of 25 frames (one period at 24 a period, both ends), at the
    frame rate asked, atomically (no temporary file left)."""
    out = tmp_path / "swim.gif"
    args = ["animate", "--beta", "10", "--gamma", "1", "--omega", "10", "--branch", "forward"]
    args += ["--periods", "1", "--frames-per-period", "24", "--fps", "20", "--dpi", "30"]
    assert main([*args, "--out", str(out)]) == 0
    assert "25 frames" in capsys.readouterr().out
    im = Image.open(out)
    assert im.format == "GIF" and im.n_frames == 25
    assert im.info["duration"] == 50
    assert [p.name for p in tmp_path.iterdir()] == ["swim.gif"]


@pytest.mark.slow
def test_mp4_and_html(tmp_path):
    """MP4 by imageio-ffmpeg's ffmpeg (H.264, every frame) and a self-contained HTML page
    with every frame inlined and no external resource."""
    import imageio_ffmpeg

    anim = animation.animate(P, "both", periods=0.5, frames_per_period=16, dpi=40)
    mp4 = animation.save(anim, tmp_path / "a.mp4")
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(mp4))
    assert frames == 9
    page = animation.save(anim, tmp_path / "a.html").read_text()
    assert page.count("data:image/png;base64") == 9
    assert "<script src" not in page and "<link" not in page


@pytest.mark.parametrize(
    "extra, says",
    [
        (["--omega", "nan"], "--omega must be a positive finite number, got nan"),
        (["--beta", "inf"], "--beta"),
        (["--out", "{tmp}/a.png"], "--out must end in .gif, .mp4, .html"),
        (["--out", "{tmp}/missing/a.gif"], "does not exist"),
        (["--periods", "0"], "--periods must be"),
        (["--periods", "60"], "at most 2000"),
        (["--fps", "0"], "--fps must be"),
        (["--frames-per-period", "1"], "--frames-per-period must be"),
        (["--model", "{tmp}/none.toml"], "no such file"),
    ],
)
def test_bad_input_is_one_line_exit_2(tmp_path, capsys, extra, says):
    args = ["animate", "--beta", "10", "--gamma", "1", "--omega", "10", "--branch", "both"]
    args += ["--out", str(tmp_path / "a.gif")]
    code = main([*args, *(e.replace("{tmp}", str(tmp_path)) for e in extra)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and says in err[0], err
    assert list(tmp_path.iterdir()) == []
