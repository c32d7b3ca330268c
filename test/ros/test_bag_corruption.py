"""Corrupted bags, for both storages: ``bag info`` and ``bag replay`` answer or refuse with
one error line, never a traceback.

Variants of the small bag of ``bag_support``: the storage file truncated at several
lengths, bytes flipped at seeded places, every edit of ``metadata.yaml`` that
a hand or a bug could make (absurd counts, durations and times, another version,
storage or type, an alias bomb, a number of thousands of digits), and the storage file
swapped with the other storage's.  Each command runs in a forked child with limits.
``bag replay`` of a bag that can still be read would start ROS; the test's own reading
(``load_session``) decides which bags must be refused, and the CLI must refuse exactly
those before anything is sent.
"""
from __future__ import annotations

import random
import shutil
from pathlib import Path

import pytest
from bag_support import STORAGES, write_bag
from forked_cli import ForkedCLI, contract_violation, scratch

HUGE = "9" * 5000

METADATA_EDITS = {
    "absurd topic count": ("message_count: 3", "message_count: 99999999999999999999"),
    "absurd total count": ("message_count: 6", "message_count: 99999999999999999999"),
    "absurd duration": ("nanoseconds: 500000000", "nanoseconds: 99999999999999999999999999"),
    "negative start": ("nanoseconds_since_epoch: 1700000000000000000", "nanoseconds_since_epoch: -" + "1" * 30),
    "version 99": ("version: 9", "version: 99"),
    "other storage": ("storage_identifier: ", "storage_identifier: x"),
    "unknown type": ("type: robot_pip_planner_interfaces/msg/ArmState", "type: nope/msg/Nope"),
    "alias bomb": ("rosbag2_bagfile_information:", "x: &a [y, y, y]\nz: [*a, *a]\nrosbag2_bagfile_information:"),
    "huge number": ("message_count: 6", f"message_count: {HUGE}"),
    "no file list": ("relative_file_paths:", "relative_file_path:"),
    "not a mapping": ("rosbag2_bagfile_information:", "- rosbag2_bagfile_information:"),
}


def _storage(bag: Path) -> Path:
    return next(p for p in bag.iterdir() if p.name != "metadata.yaml")


def _variants(folder: Path, storage: str) -> dict[str, Path]:
    good = folder / f"good_{storage}"
    write_bag(good, storage)
    other = folder / f"other_{storage}"
    write_bag(other, STORAGES[1 - STORAGES.index(storage)])
    out: dict[str, Path] = {}

    def copy(name: str) -> Path:
        path = folder / f"{storage}_{name.replace(' ', '_')}"
        shutil.copytree(good, path)
        out[name] = path
        return path

    size = _storage(good).stat().st_size
    for cut in (0, 1, 8, size // 4, size // 2, size - 8, size - 1):
        f = _storage(copy(f"truncated to {cut}"))
        f.write_bytes(f.read_bytes()[:cut])
    r = random.Random(storage)
    for k in range(8):
        f = _storage(copy(f"flips {k}"))
        data = bytearray(f.read_bytes())
        for _ in range(1 + k):
            data[r.randrange(len(data))] ^= 1 << r.randrange(8)
        f.write_bytes(bytes(data))
    for name, (old, new) in METADATA_EDITS.items():
        meta = copy(name) / "metadata.yaml"
        meta.write_text(meta.read_text().replace(old, new))
    _storage(copy("swapped storage")).write_bytes(_storage(other).read_bytes())
    return out


@pytest.mark.parametrize("storage", STORAGES)
def test_corrupted_bags(storage, tmp_path):
    from robot_pip_planner.errors import InvalidInputError
    from robot_pip_planner.rosbag.session import load_session

    runner = ForkedCLI(scratch("bag_corruption_"))
    failures = []
    for name, bag in _variants(tmp_path, storage).items():
        runs = [runner.run(["bag", "info", str(bag)]), runner.run(["bag", "info", "--json", str(bag)])]
        try:
            load_session(bag)
        except InvalidInputError:
            refused = runner.run(["bag", "replay", str(bag)])
            runs.append(refused)
            if refused.status != 2:
                failures.append(f"{name}: replay of an unreadable bag: status {refused.status}")
        for run in runs:
            why = contract_violation(run)
            if why is not None:
                failures.append(f"{name}: {' '.join(run.argv[:2])}: {why}")
            elif run.status == 2 and not run.stderr.startswith(f"error: bag {bag}"):
                failures.append(f"{name}: the error does not name the bag: {run.stderr!r}")
    assert not failures, "\n".join(failures)
