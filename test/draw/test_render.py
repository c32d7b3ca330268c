"""Pictures, headless: plan panels, compact view, GIF frames, Hasse diagrams, CLI."""
from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

PIL = pytest.importorskip("PIL")
pytest.importorskip("matplotlib")

from PIL import Image  # noqa: E402

from robot_pip_planner.draw import animation, pip_figure as pip_drawing, render  # noqa: E402
from robot_pip_planner.models.arms import make_arm  # noqa: E402
from robot_pip_planner.cli import main  # noqa: E402
from robot_pip_planner.models.geometry import ArmGeometry, interpolated_points, moving_links  # noqa: E402
from robot_pip_planner.poset.intervals import interval, normal_cube_path  # noqa: E402
from robot_pip_planner.poset.reroot import reroot  # noqa: E402
from robot_pip_planner.planning.planner import plan  # noqa: E402

DPI = 40  # small images keep the tests fast


@pytest.fixture(scope="module")
def strip_plan():
    return plan(make_arm("strip", 9), "home", "{1,4,7,9}")


def png_ok(path, fig_size, dpi=DPI):
    """The PNG has exactly the figure's size in pixels and is not blank."""
    with Image.open(path) as im:
        assert im.format == "PNG"
        w, h = fig_size[0] * dpi, fig_size[1] * dpi  # pixels: the size times the dpi, to one pixel
        assert abs(im.size[0] - w) <= 1 and abs(im.size[1] - h) <= 1, (im.size, (w, h))
        grey = np.asarray(im.convert("L"))
    assert (grey < 200).mean() > 0.005, "the picture is (almost) blank"


def by_gid(ax, gid):
    return [c for c in ax.collections if c.get_gid() == gid]


def test_plan_picture_has_a_panel_per_state(strip_plan, tmp_path):
    p = strip_plan
    fig = render.plan_figure(p)
    assert len(fig.axes) == len(p.states) == p.num_steps + 1 == 11
    size = tuple(fig.get_size_inches())
    out = render.save_figure(fig, tmp_path / "plan.png", dpi=DPI)
    png_ok(out, size)


def test_panels_highlight_the_next_steps_links(strip_plan):
    p = strip_plan
    fig = render.plan_figure(p)
    for k, ax in enumerate(fig.axes):
        (moving,) = by_gid(ax, "moving")
        step = p.steps[k] if k < len(p.steps) else ()
        assert len(moving.get_segments()) == len(moving_links(step))
        (parts,) = by_gid(ax, "particles")
        assert len(parts.get_offsets()) == len(make_arm("strip", 9).vertical(p.states[k]))


def test_quadrant_and_rerooted_plan(tmp_path):
    p = plan(make_arm("quadrant", 6), "{2,4,5}", "{1,3,6}")
    assert any(m.from_dirs[0] != "E" for step in p.steps for m in step if len(m.links) == 2)
    out = render.render_plan(p, tmp_path / "q.png", dpi=DPI)
    png_ok(out, render.plan_figure(p).get_size_inches())


def test_tunnel_plans_draw_in_their_grid(strip_plan):
    p = dataclasses.replace(strip_plan, model_name="tunnel", geometry=ArmGeometry(strip_plan.size, 3))
    fig = render.plan_figure(p)
    assert len(fig.axes) == len(p.states)
    assert fig.axes[0].get_ylim()[1] > 3  # the grid is 3 high


def test_compact_view_beyond_the_limits(tmp_path):
    many_steps = plan(make_arm("quadrant", 7), "home", "{1,2,3,4,5,6,7}", "moves")
    assert len(many_steps.states) > render.MAX_PANELS
    fig = render.plan_figure(many_steps)
    assert len(fig.axes) == 3
    out = render.render_plan(many_steps, tmp_path / "c.png", dpi=DPI)
    png_ok(out, fig.get_size_inches())
    long_arm = plan(make_arm("strip", render.MAX_PANEL_LINKS + 1), "home", "{29}")
    assert len(render.plan_figure(long_arm).axes) == 3
    assert len(render.plan_figure(long_arm, compact=False).axes) == len(long_arm.states)


def test_gif_frames_schedule(strip_plan):
    p = strip_plan
    frames = render.gif_frames(p, fps=5)
    assert len(frames) == 1 + 5 * p.num_steps
    assert [f.fraction for f in frames[1:6]] == [0.2, 0.4, 0.6, 0.8, 1.0]
    assert {f.step for f in frames[1:]} == set(range(p.num_steps))
    moving = sum(f.duration_ms for f in frames) - 2 * 800 - 400
    assert moving == pytest.approx(1000 * p.duration, abs=5)  # one step per move_duration
    slow = dataclasses.replace(p, move_duration=2.0)
    assert len(render.gif_frames(slow, fps=5)) == 1 + 10 * p.num_steps
    capped = render.gif_frames(p, fps=10, max_frames=35)
    assert len(capped) == 1 + 3 * p.num_steps


def test_gif_animation(tmp_path):
    p = plan(make_arm("strip", 5), "home", "{2,5}", "time", move_duration=0.5)
    out = render.render_plan(p, tmp_path / "plan.gif", fps=6, dpi=30)
    expected = render.gif_frames(p, fps=6)
    with Image.open(out) as im:
        assert im.format == "GIF"
        assert im.n_frames == len(expected) == 1 + 3 * p.num_steps
        assert im.info.get("loop") == 0
        im.seek(1)
        assert im.info["duration"] == expected[1].duration_ms
        small = im.size
    with Image.open(render.render_plan(p, tmp_path / "big.gif", fps=6, dpi=60)) as big:
        assert all(abs(b - 2 * s) <= 1 for s, b in zip(small, big.size)), (small, big.size)


def test_geodesic_animation_is_continuous(tmp_path):
    p = plan(make_arm("strip", 6), "home", "{2,4,6}", "euclidean", move_duration=0.5)
    e = p.euclidean
    frames = render.gif_frames(p, fps=4)
    assert len(frames) == 1 + round(4 * e.length * 0.5)
    assert frames[-1].time == pytest.approx(e.length * 0.5)  # unit speed along the geodesic
    assert animation._pose(p, frames[-1])[0] == p.goal
    # where one piece of the geodesic ends, the next begins: the drawn arm does not jump
    for k in range(len(e.times) - 2):
        end = animation._pose(p, render.GifFrame(k, 1.0, 10, 1.0))
        begin = animation._pose(p, render.GifFrame(k + 1, 0.0, 10, 1.0))
        a = interpolated_points(end[0], end[1], end[2])
        b = interpolated_points(begin[0], begin[1], begin[2])
        assert np.allclose(a, b), k
    out = render.render_plan(p, tmp_path / "geodesic.gif", fps=2, dpi=30)
    with Image.open(out) as im:
        assert im.n_frames == len(render.gif_frames(p, fps=2))


def test_pip_diagram(tmp_path):
    arm = make_arm("quadrant", 6)
    fig = render.pip_figure(arm)
    assert len(fig.axes) == 1
    ax = fig.axes[0]
    (nodes,) = by_gid(ax, "elements")
    assert len(nodes.get_offsets()) == 21
    (covers,) = by_gid(ax, "covers")
    assert len(covers.get_segments()) == len(arm.pip.covers())
    (pairs,) = by_gid(ax, "inconsistent")
    assert len(pairs.get_segments()) == 0  # QP_n has no inconsistent pairs
    out = render.save_figure(fig, tmp_path / "pip.png", dpi=DPI)
    png_ok(out, fig.get_size_inches())


def test_rerooted_pip_highlights_B_by_steps(tmp_path):
    arm = make_arm("strip", 9)
    root, goal = "{2,5,8}", "{1,4,7,9}"
    fig = render.pip_figure(arm, root, goal)
    ax = fig.axes[0]
    rerooted = reroot(arm.pip, arm.ideal(arm.parse_state(root)))
    (pairs,) = by_gid(ax, "inconsistent")
    assert len(pairs.get_segments()) == len(rerooted.minimal_inconsistent_pairs()) > 0
    iv = interval(arm.pip, arm.ideal(arm.parse_state(root)), arm.ideal(arm.parse_state(goal)))
    (inside,) = by_gid(ax, "covers")
    (outside,) = by_gid(ax, "covers-outside-B")
    assert len(inside.get_segments()) == len(iv.covers())
    assert len(inside.get_segments()) + len(outside.get_segments()) == len(rerooted.covers())
    (nodes,) = by_gid(ax, "elements")
    ys = nodes.get_offsets()[:, 1]
    for s, layer in enumerate(normal_cube_path(iv)):
        assert all(ys[x] == s for x in layer)
    texts = " ".join(t.get_text() for t in fig.texts)
    assert f"{len(iv)} moves in {len(normal_cube_path(iv))} steps" in texts
    out = render.render_pip(arm, tmp_path / "pip.png", root=root, goal=goal, dpi=DPI)
    png_ok(out, fig.get_size_inches())


def test_generic_pips_are_laid_out_by_rank():
    from robot_pip_planner.poset.pip import PIP

    P = PIP.from_relations("abcde", [("a", "c"), ("b", "c"), ("c", "d")], [("d", "e")])
    rank = pip_drawing._ranks(P)
    pos = pip_drawing._pip_positions(make_arm("tunnel", 3, 2), P, rank)  # elements not particle moves
    assert [pos[P.index(x)][1] for x in "abcde"] == [0, 0, 1, 2, 0]
    assert len(set(pos.values())) == 5  # no two elements on one spot


def test_bad_file_names(strip_plan, tmp_path):
    with pytest.raises(ValueError, match="must end in"):
        render.render_plan(strip_plan, tmp_path / "plan.jpg")
    with pytest.raises(ValueError, match="must end in"):
        render.render_pip(make_arm("strip", 3), tmp_path / "pip.gif")
    with pytest.raises(ValueError, match="does not exist"):
        render.render_plan(strip_plan, tmp_path / "nowhere" / "plan.png")


def test_cli_plan_render(tmp_path, capsys):
    out = tmp_path / "plan.png"
    rc = main(["plan", "--arm", "strip", "--links", "5", "--goal", "{1,4}", "--json", "--render", str(out)])
    assert rc == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["goal"] == "NEESE"
    assert f"wrote {out}" in captured.err
    assert out.stat().st_size > 1000
    assert main(["plan", "--links", "5", "--goal", "{1,4}", "--render", str(tmp_path / "p.bmp")]) == 2
    assert "must end in" in capsys.readouterr().err


def test_cli_pip_render(tmp_path, capsys):
    out = tmp_path / "pip.png"
    rc = main(["pip", "--arm", "quadrant", "--links", "4", "--root", "{2,3}", "--goal", "{1,4}",
               "--render", str(out)])
    assert rc == 0
    assert f"wrote {out}" in capsys.readouterr().err
    assert out.stat().st_size > 1000
    assert main(["pip", "--links", "4", "--goal", "{1,4}"]) == 2
    assert "--render" in capsys.readouterr().err


def test_the_core_does_not_import_matplotlib():
    code = ("import sys; import robot_pip_planner.cli as c, robot_pip_planner.models.geometry, robot_pip_planner.planning.planner; "
            "c.build_parser(); assert 'matplotlib' not in sys.modules, 'matplotlib imported'")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)
