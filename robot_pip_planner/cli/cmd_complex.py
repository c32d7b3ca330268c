"""``robot-pip-planner complex``: the explicit state complex and whether it is CAT(0).

Builds the state complex of the arm (``--arm quadrant | strip | tunnel | snake``) or of
a YAML system (``--system FILE.yaml``) by breadth-first search from the home state,
or ``X(P)`` of a PIP file (``--pip FILE``; CAT(0) by the theorem of Ardila, Owen and
Sullivant, so not tested),
decides CAT(0) in two independent ways (Gromov's link and simple-connectivity test,
and the paper's hyperplane/PIP test; they must agree) and prints the f-vector, the
Euler characteristic, ``cat0``, a ``witness`` when it is not CAT(0), the size of the
extracted PIP and the number of states.  On a terminal, a progress line (stderr) shows
the states found and the phase; ``--quiet`` turns it off.  With ``--count`` (the
quadrant, strip and tunnel arms only) it counts the states and cubes exactly without
listing states (:mod:`robot_pip_planner.models.counting`), up to the largest number of
links.
"""
from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, TypedDict

from ..errors import InvalidInputError
from ..models.counting import COUNTABLE_ARMS, count_complex
from ..systems.cat0 import decide, extract_pip
from ..systems.complex import MAX_SEARCH_PASSES, MAX_STATE_CELLS, explore
from ..app.model_options import SYSTEM_ONLY_ARMS
from .common import add_model_arguments, arm_system_from_args, print_json, system_from_args
from .progress import Progress, add_quiet_argument, progress_for

if TYPE_CHECKING:
    from ..systems.model import ReconfigurableSystem

#: Default bound on the number of states enumerated.
DEFAULT_MAX_STATES = 300_000


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser("complex", help="the state complex: f-vector, Euler characteristic, CAT(0) or not")
    add_model_arguments(p, pip=True)
    p.add_argument("--max-states", type=int, default=DEFAULT_MAX_STATES,
                   help=f"refuse to enumerate more states than this (default: {DEFAULT_MAX_STATES}); memory "
                        f"bounds it further to MAX_STATE_CELLS = {MAX_STATE_CELLS} labels (states x vertices), "
                        f"time to MAX_SEARCH_PASSES = {MAX_SEARCH_PASSES} generator passes")
    p.add_argument("--count", action="store_true",
                   help=f"count states and cubes exactly without enumerating ({', '.join(COUNTABLE_ARMS)} only)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_quiet_argument(p)
    p.set_defaults(func=run)


class ComplexSummary(TypedDict):
    """What ``complex`` finds, the last keys of its JSON object (after the model's)."""

    f_vector: list[int]
    euler_characteristic: int
    cat0: bool
    witness: str | None
    witnesses: dict[str, str | None]
    pip_size: int | None
    states: int


#: The title, the keys naming the model, and what ``complex`` finds.
Described = tuple[str, dict[str, object], ComplexSummary]


def describe(system: ReconfigurableSystem, max_states: int,
             progress: Progress | None = None) -> ComplexSummary:
    """What ``complex`` finds for a system (its phases shown on ``progress``)."""
    progress = progress or Progress("complex", quiet=True)
    x = explore(system, max_states=max_states, on_layer=lambda n: progress.count(n, what="states"))
    progress.show(f"{x.num_states} states; counting cubes", now=True)
    x.f_vector  # noqa: B018 - computed here, so that the progress line says what takes the time
    progress.show(f"{x.num_states} states; CAT(0) tests", now=True)
    gromov, hyper = decide(x)
    progress.show(f"{x.num_states} states; extracting the PIP", now=True)
    witness = gromov.witness or hyper.witness
    return {
        "f_vector": list(x.f_vector),
        "euler_characteristic": x.euler_characteristic,
        "cat0": gromov.cat0,
        "witness": None if witness is None else str(witness),
        "witnesses": {"gromov": None if gromov.witness is None else str(gromov.witness),
                      "hyperplanes": None if hyper.witness is None else str(hyper.witness)},
        "pip_size": len(extract_pip(x).pip) if gromov.cat0 else None,
        "states": x.num_states,
    }


def describe_pip(args: argparse.Namespace) -> Described:
    """``complex --pip FILE``: ``X(P)`` enumerated (its vertices counted, not stored)."""
    from ..models.pip_file import load_pip_file
    from ..poset.face_counts import face_counts

    model = load_pip_file(args.pip)
    x = face_counts(model.pip, limit=args.max_states)
    return model.title, {"arm": model.name, "pip": model.source, model.size_unit: model.size, "width": None}, {
        "f_vector": list(x.f_vector), "euler_characteristic": x.euler_characteristic, "cat0": True,
        "witness": None, "witnesses": {"gromov": None, "hyperplanes": None},
        "pip_size": len(model.pip), "states": x.states,
    }


def run(args: argparse.Namespace) -> int:
    if args.count:
        return run_count(args)
    what, model, out = describe_pip(args) if args.pip else describe_system(args)
    if args.json:
        print_json({**model, **out})
    else:
        pip = f", PIP of {out['pip_size']} elements" if out["pip_size"] is not None else ""
        print(f"{what}: {out['states']} states{pip}")
        print("f-vector (d-cubes for d = 0, 1, ...): " + " ".join(map(str, out["f_vector"])))
        print(f"Euler characteristic: {out['euler_characteristic']}")
        if args.pip:
            print("CAT(0): yes (the complex of a PIP)")
        else:
            print("CAT(0): yes (both tests)" if out["cat0"] else f"CAT(0): no -- {out['witness']}")
    return 0


def describe_system(args: argparse.Namespace) -> Described:
    """``complex`` for an arm or a system."""
    out: dict[str, object] = {}
    system: ReconfigurableSystem
    if args.system:
        system = system_from_args(args)
        out.update(arm="system", system=system.name, vertices=len(system.vertices), width=None)
    else:
        if args.arm == "snake":
            system = system_from_args(args)
            width = args.width or 1
            out["columns"] = args.columns or args.links
        else:
            arm = arm_system_from_args(args)
            system, width = arm, arm.width
        out.update(arm=args.arm, links=args.links, width=width)
    with progress_for(args, "complex") as progress:
        found = describe(system, args.max_states, progress)
    return (f"system {system.name!r}" if args.system else f"{args.arm} arm, {args.links} links"), out, found


def run_count(args: argparse.Namespace) -> int:
    """``complex --count``: the exact f-vector of a built-in CAT(0) arm."""
    if args.system or args.pip or args.arm in SYSTEM_ONLY_ARMS:  # other arms: count_complex says what it counts
        what = "a --system file" if args.system else "a --pip file" if args.pip else f"the {args.arm} arm"
        raise InvalidInputError(
            f"--count counts only the arms {', '.join(COUNTABLE_ARMS)}, not {what}; leave out --count to enumerate"
        )
    c = count_complex(args.arm, args.links, args.width)
    if args.json:
        print_json(c.to_json())
        return 0
    width = f", width {c.width}" if c.arm == "tunnel" else ""
    print(f"{c.arm} arm, {c.links} links{width}: {c.states} states (counted, not enumerated)")
    print("f-vector (d-cubes for d = 0, 1, ...): " + " ".join(map(str, c.f_vector)))
    print(f"Euler characteristic: {c.euler_characteristic}")
    return 0
