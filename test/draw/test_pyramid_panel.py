"""The pyramid panels of plan pictures: each state's F-path in Pyr_n (prop:model2)."""
from __future__ import annotations

import pytest

pytest.importorskip("matplotlib")
PIL = pytest.importorskip("PIL")

import itertools

from PIL import Image

from robot_pip_planner.cli import main
from robot_pip_planner.draw import render
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.paper.pyramid import in_pyramid, is_f_path, unfold
from robot_pip_planner.planning.planner import plan


def pyramid_axes(fig):
    return [ax for ax in fig.axes if ax.get_gid() == "pyramid"]


def drawn_fpath(ax) -> str:
    """The N/E word of the polyline with gid "fpath", read back from its points."""
    (line,) = [ln for ln in ax.lines if ln.get_gid() == "fpath"]
    pts = line.get_xydata()
    assert tuple(pts[0]) == (0, 0)
    word = ""
    for (x0, y0), (x1, y1) in itertools.pairwise(pts):
        assert (x1 - x0, y1 - y0) in ((1, 0), (0, 1)), "a lattice step"
        word += "E" if x1 > x0 else "N"
    return word


def test_each_state_has_its_f_path_under_its_panel():
    p = plan(make_arm("strip", 9), "home", "{1,4,7,9}")
    fig = render.plan_figure(p, pyramid=True)
    pyr = pyramid_axes(fig)
    assert len(fig.axes) == 2 * len(p.states) and len(pyr) == len(p.states)
    for word, ax in zip(p.states, pyr, strict=True):
        fpath = drawn_fpath(ax)
        assert fpath == unfold(word)
        assert is_f_path(fpath, 9) and in_pyramid(fpath, 9)
    assert len(render.plan_figure(p).axes) == len(p.states)  # without: as before


def test_compact_view_gets_a_row_of_start_and_goal():
    p = plan(make_arm("strip", render.MAX_PANEL_LINKS + 1), "home", "{2,29}")
    fig = render.plan_figure(p, pyramid=True)
    pyr = pyramid_axes(fig)
    assert len(fig.axes) == 3 + 2 and len(pyr) == 2
    assert [drawn_fpath(ax) for ax in pyr] == [unfold(p.start), unfold(p.goal)]


def test_cli_writes_the_picture_with_the_panels(tmp_path, capsys):
    out = tmp_path / "pyr.png"
    rc = main(["plan", "--arm", "strip", "--links", "5", "--goal", "{2,5}", "--view", "pyramid",
               "--render", str(out)])
    assert rc == 0
    captured = capsys.readouterr()
    assert f"wrote {out}" in captured.err and "ENEEN" in captured.out
    p = plan(make_arm("strip", 5), "home", "{2,5}")
    fig = render.plan_figure(p, pyramid=True)
    with Image.open(out) as im:  # the file is the figure with the extra axes
        assert im.format == "PNG"
        assert abs(im.size[1] - fig.get_figheight() * 100) <= 1
    assert fig.get_figheight() > render.plan_figure(p).get_figheight()


@pytest.mark.parametrize("arm", ["quadrant", "tunnel"])
def test_other_arms_are_one_error_line(arm, tmp_path, capsys):
    out = tmp_path / "no.png"
    rc = main(["plan", "--arm", arm, "--links", "4", "--goal", "NEEE", "--view", "pyramid", "--render", str(out)])
    assert rc == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error:") and "strip" in err[0]
    assert not out.exists()
    with pytest.raises(ValueError, match="strip arm"):
        render.plan_figure(plan(make_arm(arm, 4), "home", "NEEE"), pyramid=True)


def test_no_pyramid_animation(tmp_path, capsys):
    rc = main(["plan", "--arm", "strip", "--links", "4", "--goal", "{1}", "--view", "pyramid",
               "--render", str(tmp_path / "a.gif")])
    assert rc == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error:") and "animation" in err[0]
