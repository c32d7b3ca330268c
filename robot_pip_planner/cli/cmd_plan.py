"""``robot-pip-planner plan``: an optimal plan between two states.

With ``--durations SPEC`` or ``--durations-file FILE`` (the forms of
:mod:`robot_pip_planner.planning.duration_forms`; ``--metric time`` only, instead of
``--move-duration``) the plan carries the earliest-start schedule of its moves
(:attr:`~robot_pip_planner.planning.planner.Plan.timed`): the text output adds the
schedule after the steps, ``--json`` its keys, and ``--render`` draws its Gantt chart
instead of the plan's picture.
"""
from __future__ import annotations

import argparse
import itertools
import sys
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

from ..app.requests import PlanRequest, plan_request
from ..errors import InvalidInputError
from ..models.base import AnyModel, Feature, Move
from ..planning.duration_forms import load_durations, parse_durations
from ..planning.durations import Durations
from ..planning.euclidean import MAX_EUCLIDEAN_MOVES
from ..planning.planner import METRICS, TIMED_METRIC, Plan
from ..planning.timed import TimedPlan
from ..text import excerpt
from .common import add_model_arguments, model_from_args
from .progress import add_quiet_argument


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser("plan", help="plan an optimal motion between two states")
    add_model_arguments(p, pip=True)
    p.add_argument("--start", default=None,
                   help="start state: word, vertical set like {1,4} or 'home'; a PIP's: names like {a,b} or 'root' "
                        "(default: home, the root)")
    p.add_argument("--goal", required=True, help="goal state, same notations as --start")
    p.add_argument("--metric", default="steps", help=f"what to minimise: {' | '.join(METRICS)} (default: steps; euclidean: "
                                                    f"at most {MAX_EUCLIDEAN_MOVES} moves)")
    p.add_argument("--move-duration", type=float, default=None,
                   help=f"seconds per move (default: {DEFAULT_MOVE_DURATION})")
    timing = p.add_mutually_exclusive_group()
    timing.add_argument("--durations", metavar="SPEC", default=None,
                        help=f"with --metric {TIMED_METRIC}: every move's own seconds instead of --move-duration, "
                             "a number or a product of terms like linear:3..1*kind:corner=1,flip=0.5 (also links:, "
                             "element:, generator:; README); prints the earliest-start schedule")
    timing.add_argument("--durations-file", metavar="FILE", default=None,
                        help="--durations read from a JSON file (YAML for .yaml, .yml)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--no-states", dest="states", action="store_false",
                   help="leave the states out (JSON: no 'states' key; text: moves only)")
    p.add_argument("--render", metavar="FILE", default=None,
                   help="also draw the plan: a picture (.png, .svg, .pdf) or an animation (.gif); with "
                        "--durations the Gantt chart of the schedule (a picture); an existing FILE only with --force")
    p.add_argument("--force", action="store_true", help="with --render: replace an existing file")
    p.add_argument("--view", choices=VIEWS, default="arm",
                   help="text output: the arm's states (arm, the default), or for the strip arm the "
                        "F-paths of the positive arm in the pyramid Pyr_n the states unfold to (pyramid; "
                        "with --render FILE.png also drawn under each state)")
    add_quiet_argument(p)
    p.set_defaults(func=run)


#: The views of ``plan --view``.
VIEWS = ("arm", "pyramid")
#: Seconds of every move without ``--move-duration`` or ``--durations``.
DEFAULT_MOVE_DURATION = 1.0


def _unfolded_move(m: Move) -> str:
    """A strip arm's move with its directions unfolded as in the pyramid view.

    >>> _unfolded_move(Move((3, 4), "SE", "ES"))
    'links 3,4 NE->EN'
    """
    from ..paper.pyramid import unfold

    return str(Move(m.links, unfold(m.from_dirs), unfold(m.to_dirs)))


def _note(arm: AnyModel, view: str) -> str | None:
    if view == "pyramid":
        return (f"pyramid view: each state unfolded to its F-path, the positive arm in Pyr_{arm.size} "
                "(every vertical link turned N; Proposition prop:model2)")
    return None


def durations_from_args(args: argparse.Namespace) -> Durations | None:
    """The duration model of ``--durations`` or ``--durations-file`` (``None``: neither),
    refused with ``--move-duration`` and, for ``--render``, with an animation or the
    pyramid view (the Gantt chart is a picture of times, not of states)."""
    if args.durations is None and args.durations_file is None:
        return None
    if args.move_duration is not None:
        raise InvalidInputError("--durations replaces --move-duration: give one of them (a common factor goes "
                                "into the durations, as in 0.5*linear:2..1)")
    if args.render and Path(args.render).suffix.lower() == ".gif":
        raise InvalidInputError("with --durations, --render draws the Gantt chart of the schedule into a picture "
                                "(.png, .svg, .pdf); animations show the plan step by step, without --durations")
    if args.render and args.view == "pyramid":
        raise InvalidInputError("with --durations, --render draws the Gantt chart of the schedule, not the "
                                "pyramid view (draw that without --durations)")
    if args.durations is not None:
        return parse_durations(args.durations)
    return load_durations(args.durations_file)


def run(args: argparse.Namespace) -> int:
    model = model_from_args(args)
    if args.view == "pyramid":
        _shown(model, args.view)  # refuse other arms before planning
    seconds = DEFAULT_MOVE_DURATION if args.move_duration is None else args.move_duration
    request = PlanRequest(goal=args.goal, start=args.start, metric=args.metric, move_duration=seconds,
                          durations=durations_from_args(args))
    result = plan_request(model, request, current=model.home)
    if args.render:
        from .render import cli_render_plan  # matplotlib only when a picture is asked for

        cli_render_plan(result, args.render, force=args.force, quiet=args.quiet, model=model,
                        pyramid=args.view == "pyramid")
    if args.json:
        pieces = result.iter_json(states=args.states)
    else:
        pieces = plan_lines(result, states=args.states, title=model.title, note=_note(model, args.view),
                            show=_shown(model, args.view),
                            show_move=_unfolded_move if args.view == "pyramid" else None)
    write_pieces(pieces, "\n" if args.json else None)
    return 0


def _shown(arm: AnyModel, view: str = "arm") -> Callable[[str], str] | None:
    """How the text output writes a state: an arm's as its word, other models' in their
    readable form (:meth:`~robot_pip_planner.models.base.Model.describe_state`); with
    ``view == "pyramid"`` a state of an arm in a strip (a grid of width 1: SR_n) as the
    F-path it unfolds to (:func:`~robot_pip_planner.paper.pyramid.unfold`, Proposition
    ``prop:model2``)."""
    if view == "pyramid":
        if Feature.GRID not in arm.features or arm.width != 1:
            raise InvalidInputError(f"--view pyramid unfolds the strip arm into the pyramid, not the "
                                    f"{excerpt(arm.title)} (Proposition prop:model2)")
        from ..paper.pyramid import unfold

        return unfold
    return None if Feature.GRID in arm.features else arm.describe_state


def write_pieces(pieces: Iterable[str], end: str | None) -> None:
    """Write text pieces to stdout as they come (``end`` after the last; ``None``:
    each piece is a line)."""
    out = sys.stdout
    if end is None:
        for line in pieces:
            out.write(line + "\n")
    else:
        for piece in pieces:
            out.write(piece)
        out.write(end)
    out.flush()


def plan_lines(p: Plan, *, states: bool = True, title: str | None = None,
               show: Callable[[str], str] | None = None, note: str | None = None,
               show_move: Callable[[Move], str] | None = None) -> Iterator[str]:
    """The plan as text for people, line by line (``title``: the model's, default: an
    arm's; ``states=False``: no state words;
    ``show``: how a state is written; ``show_move``: how an arm's move is (with
    ``show``'s :func:`~robot_pip_planner.paper.pyramid.unfold`: :func:`_unfolded_move`);
    default: as they are; ``note``: a second header line)."""
    show = show or str
    count = "unknown (too many to count)" if p.optimal_move_sequences is None else str(p.optimal_move_sequences)
    grid = f" (width {p.width})" if Feature.GRID in p.features else ""
    yield (title or f"{p.model_name} arm, {p.size} {p.size_unit}") + grid + f", metric {p.metric}"
    if note:
        yield note
    yield f"start {show(p.start)}  ->  goal {show(p.goal)}"
    yield (f"{p.num_moves} moves, {p.num_steps} steps of simultaneous moves, {p.duration:g} s; "
           f"optimal move sequences: {count}")
    words = map(show, p.states) if states else itertools.repeat("", len(p.states))
    yield f"  0  {next(words)}".rstrip()
    width = max(len(str(len(p.steps))), 3)
    for k, (step, state) in enumerate(zip(p.steps, words, strict=True), 1):
        moves = "; ".join(str(m) if show_move is None else show_move(m) for m in step)
        yield f"{k:>{width}}  {state}  {moves}" if states else f"{k:>{width}}  {moves}"
    if p.euclidean is not None:
        yield from p.euclidean.summary_lines()
    if p.timed is not None:
        yield from schedule_lines(p.timed, show_move=show_move)


def schedule_lines(tp: TimedPlan, *, show_move: Callable[[Move], str] | None = None) -> Iterator[str]:
    """The earliest-start schedule as text: the durations, the least time against the
    plan step by step, then every move in order of start with its start and end in
    seconds, ``*`` on the critical chain (lines of one chunk of moves come as one piece)."""
    yield f"durations {tp.durations}"
    yield from tp.summary_lines()
    yield "schedule: each move starts as soon as the moves it waits for have ended (* the critical chain)"
    yield f"{'start':>{TIME_WIDTH}}  {'end':>{TIME_WIDTH}}  move"
    for rows in tp.iter_rows(show_move or str):
        yield "\n".join(f"{r.start:>{TIME_WIDTH}.6g}  {r.end:>{TIME_WIDTH}.6g}  {r.text}{' *' if r.critical else ''}"
                        for r in rows)


#: Characters of a time in the text of a schedule.
TIME_WIDTH = 9
