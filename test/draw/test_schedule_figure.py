"""The Gantt chart of a schedule: bars per move on their rows, the critical chain, the
step-by-step strip, the compact view's busy fractions against a brute force, and the
safe output path."""
from __future__ import annotations

import numpy as np
import pytest

PIL = pytest.importorskip("PIL")
pytest.importorskip("matplotlib")

from matplotlib.colors import to_hex
from PIL import Image

from robot_pip_planner.draw import schedule_figure as gantt
from robot_pip_planner.errors import InvalidInputError
from robot_pip_planner.models.arms import make_arm
from robot_pip_planner.models.pip_file import load_pip_file
from robot_pip_planner.planning.duration_forms import parse_durations
from robot_pip_planner.planning.timed import plan_least_time
from robot_pip_planner.systems.library import hopping_particles
from robot_pip_planner.systems.system_model import SystemModel

DPI = 40


@pytest.fixture(scope="module")
def strip_plan():
    return plan_least_time(make_arm("strip", 9), "home", "{1,4,7,9}", parse_durations("linear:2..1*kind:corner=1,flip=0.5"))


def axes(fig, gid):
    (ax,) = [a for a in fig.axes if a.get_gid() == gid]
    return ax


def collection(ax, gid):
    (c,) = [c for c in ax.collections if c.get_gid() == gid]
    return c


def test_one_bar_per_move_on_its_links(strip_plan):
    tp, s = strip_plan, strip_plan.schedule
    fig = gantt.schedule_figure(tp)
    bars = collection(axes(fig, "gantt"), "bars")
    assert len(bars.get_paths()) == s.num_moves == 19
    faces = [to_hex(c) for c in bars.get_facecolors()]
    assert faces.count(gantt.CRITICAL_COLOR) == len(s.critical_chain) == 9
    for p, path in enumerate(bars.get_paths()):  # x: the move's time; y: its links (row 0 = link 1)
        (x0, y0), (x1, y1) = path.vertices.min(axis=0), path.vertices.max(axis=0)
        m = tp.move(p)
        assert (x0, x1) == pytest.approx((s.starts[p], s.ends[p]))
        assert m.links[0] - 1 < y0 < y1 < m.links[-1]
    links = collection(axes(fig, "gantt"), "critical")
    assert len(links.get_segments()) == len(s.critical_chain) - 1
    assert len(collection(axes(fig, "steps"), "step_bars").get_paths()) == s.num_steps


def test_rows_of_models_without_links():
    pip = load_pip_file("example_pip")
    tp = plan_least_time(pip, "{a,c}", "{a,b,d,e}", parse_durations("element:b=2,c=0.5,0.25"))
    rows = gantt.gantt_rows(tp)
    assert rows.noun == "element" and sorted(rows.labels) == ["b", "c", "d", "e"] and rows.span.tolist() == [1] * 4
    assert rows.labels[-1] == "d"  # rows in order of start: d starts last, when b ends
    assert rows.kind[tp.interval.elements.index(pip.pip.index("c"))] == 1  # c is removed
    system = plan_least_time(SystemModel(hopping_particles(4)), "0000", "1111", parse_durations("generator:enter 4=1,2"))
    fig = gantt.schedule_figure(system)
    assert len(collection(axes(fig, "gantt"), "bars").get_paths()) == system.schedule.num_moves


def brute_busy(rows, s, columns):
    """Overlap of every move with every slice, row by row, slice by slice."""
    out = np.zeros((len(rows.labels), columns))
    w = s.length / columns
    for p in range(s.num_moves):
        for r in range(rows.first[p], rows.first[p] + rows.span[p]):
            for c in range(columns):
                out[r, c] += max(0.0, min(s.ends[p], (c + 1) * w) - max(s.starts[p], c * w)) / w
    return out


@pytest.mark.parametrize("columns", [1, 7, 13, 50, 333])
def test_busy_fractions_against_a_brute_force(strip_plan, columns):
    rows, s = gantt.gantt_rows(strip_plan), strip_plan.schedule
    got = gantt.busy_fractions(rows, s, columns=columns)
    assert got == pytest.approx(brute_busy(rows, s, columns), abs=1e-9)
    pooled = gantt.busy_fractions(rows, s, columns=columns, max_rows=4)
    groups = np.arange(9) * 4 // 9
    assert pooled == pytest.approx(np.array([got[groups == g].mean(axis=0) for g in range(4)]))


def test_large_plans_are_drawn_compact(monkeypatch, strip_plan):
    tp = plan_least_time(make_arm("quadrant", 70), "home", "N" * 70, parse_durations("linear:3..1"))
    assert tp.schedule.num_moves > gantt.MAX_GANTT_BARS and len(gantt.gantt_rows(tp).labels) > gantt.MAX_GANTT_ROWS
    fig = gantt.schedule_figure(tp)
    ax = axes(fig, "gantt")
    (image,) = ax.images
    assert image.get_array().shape == (70, gantt.COMPACT_COLUMNS)
    assert not [c for c in ax.collections if c.get_gid() == "bars"]
    assert len(collection(ax, "critical_moves").get_segments()) == len(tp.schedule.critical_chain)
    monkeypatch.setattr(gantt, "MAX_GANTT_ROWS", 8)  # 9 links: compact too
    assert axes(gantt.schedule_figure(strip_plan), "gantt").images
    monkeypatch.setattr(gantt, "MAX_GANTT_ROWS", 60)
    monkeypatch.setattr(gantt, "MAX_GANTT_BARS", 18)  # 19 moves
    assert axes(gantt.schedule_figure(strip_plan), "gantt").images
    monkeypatch.setattr(gantt, "COMPACT_ROWS", 5)
    (image,) = axes(gantt.schedule_figure(tp), "gantt").images
    assert image.get_array().shape == (5, gantt.COMPACT_COLUMNS)


def test_render_writes_safely(strip_plan, tmp_path):
    out = gantt.render_schedule(strip_plan, tmp_path / "gantt.png", dpi=DPI)
    size = gantt.schedule_figure(strip_plan).get_size_inches() * DPI
    with Image.open(out) as im:
        assert im.format == "PNG" and abs(im.size[0] - size[0]) <= 1 and abs(im.size[1] - size[1]) <= 1
        assert (np.asarray(im.convert("L")) < 200).mean() > 0.01
    with pytest.raises(InvalidInputError, match=r"exists already \(give --force to replace it\)"):
        gantt.render_schedule(strip_plan, out, dpi=DPI)
    target = tmp_path / "elsewhere.png"
    target.write_bytes(b"keep")
    (tmp_path / "link.png").symlink_to(target)
    gantt.render_schedule(strip_plan, tmp_path / "link.png", dpi=DPI, force=True)
    assert target.read_bytes() == b"keep" and not (tmp_path / "link.png").is_symlink()
    with pytest.raises(InvalidInputError, match=r"must end in \.png, \.svg, \.pdf"):
        gantt.render_schedule(strip_plan, tmp_path / "gantt.gif")
    gantt.render_schedule(strip_plan, tmp_path / "gantt.svg")
    assert (tmp_path / "gantt.svg").read_text().lstrip().startswith("<?xml")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["elsewhere.png", "gantt.png", "gantt.svg", "link.png"]


def test_small_charts_label_their_bars(monkeypatch, strip_plan):
    s = strip_plan.schedule
    texts = [t.get_text() for t in axes(gantt.schedule_figure(strip_plan), "gantt").texts]
    wide = [p for p in range(s.num_moves) if s.durations[p] >= s.step_by_step_time / 25]  # the end flips are not
    assert sorted(texts) == sorted(f"{m.from_dirs}\u2192{m.to_dirs}" for m in map(strip_plan.move, wide))
    assert "EN\u2192NE" in texts and len(wide) == 15  # of 19 moves
    monkeypatch.setattr(gantt, "LABELLED_BARS", strip_plan.schedule.num_moves - 1)
    assert not axes(gantt.schedule_figure(strip_plan), "gantt").texts
