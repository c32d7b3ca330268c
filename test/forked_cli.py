"""Run the command line in a child forked from the test process, with resource limits.

The test process imports the package once; each run forks, limits the child's address
space (:data:`MEMORY_BYTES` beyond what the parent already maps), CPU time
(:data:`CPU_SECONDS`) and file sizes, points stdin/stdout/stderr at files, calls
``robot_pip_planner.cli.main`` and exits with its status.  An exception escaping
``main`` is printed as Python would (a traceback) and gives status 1; a child past
:data:`WALL_SECONDS` is killed.  :func:`contract_violation` says what is wrong with a
run under the CLI's contract: exit 0, or exit 2 with exactly one ``error:`` line of at
most :data:`MAX_ERROR_CHARS` characters.
"""
from __future__ import annotations

import os
import resource
import signal
import sys
import tempfile
import time
import traceback
from pathlib import Path
from typing import NamedTuple

#: Address space a child may add to the parent's.
MEMORY_BYTES = 2 * 1024**3
#: CPU seconds of a child (then SIGXCPU).
CPU_SECONDS = 20
#: Wall-clock seconds before a child is killed (the machine may be loaded).
WALL_SECONDS = 90
#: Longest error message accepted (messages quote at most a short excerpt of the input).
MAX_ERROR_CHARS = 1000
#: Largest file a child may write (stdout included).
FILE_BYTES = 256 * 1024**2


class Run(NamedTuple):
    argv: tuple[str, ...]
    status: int | None  # exit status, None if killed by a signal
    signal: int | None
    stdout: str
    stderr: str
    seconds: float


def _vm_bytes() -> int:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmSize:"):
            return int(line.split()[1]) * 1024
    return 0


def _child(argv: list[str], stdin: Path, out: Path, err: Path, cwd: Path | None) -> None:
    """In the forked child: limits, redirections, run, exit (never returns)."""
    status = 1
    try:
        limit = _vm_bytes() + MEMORY_BYTES
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        resource.setrlimit(resource.RLIMIT_CPU, (CPU_SECONDS, CPU_SECONDS + 5))
        resource.setrlimit(resource.RLIMIT_FSIZE, (FILE_BYTES, FILE_BYTES))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        if cwd is not None:
            os.chdir(cwd)
        for fd, path, mode in ((0, stdin, os.O_RDONLY), (1, out, os.O_WRONLY | os.O_TRUNC),
                               (2, err, os.O_WRONLY | os.O_TRUNC)):
            new = os.open(path, mode)
            os.dup2(new, fd)
            os.close(new)
        sys.stdin = open(0, closefd=False)  # noqa: SIM115 - the child's streams, open until it exits
        sys.stdout = open(1, "w", closefd=False)  # noqa: SIM115
        sys.stderr = open(2, "w", closefd=False)  # noqa: SIM115
        from robot_pip_planner.cli import main

        try:
            status = main(argv)
        except SystemExit as exc:  # argparse
            status = exc.code if isinstance(exc.code, int) else 1
        except BaseException:
            traceback.print_exc()
            status = 1
        sys.stdout.flush()
        sys.stderr.flush()
    finally:
        os._exit(status if isinstance(status, int) else 1)


class ForkedCLI:
    """Runs :func:`robot_pip_planner.cli.main` in forked children (see the module)."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.stdin, self.out, self.err = folder / "stdin", folder / "stdout", folder / "stderr"
        for p in (self.stdin, self.out, self.err):
            p.write_bytes(b"")

    def run(self, argv: list[str], *, stdin: bytes = b"", cwd: Path | None = None) -> Run:
        self.stdin.write_bytes(stdin)
        sys.stdout.flush()
        sys.stderr.flush()
        t0 = time.monotonic()
        pid = os.fork()
        if pid == 0:
            _child(argv, self.stdin, self.out, self.err, cwd)
        status = sig = None
        while True:
            done, code = os.waitpid(pid, os.WNOHANG)
            if done:
                break
            if time.monotonic() - t0 > WALL_SECONDS:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
                sig = signal.SIGKILL
                code = None
                break
            time.sleep(0.002)
        if code is not None:
            if os.WIFEXITED(code):
                status = os.WEXITSTATUS(code)
            else:
                sig = os.WTERMSIG(code)
        read = lambda p: p.read_bytes().decode("utf-8", "replace")  # noqa: E731
        return Run(tuple(argv), status, sig, read(self.out), read(self.err), time.monotonic() - t0)


def contract_violation(run: Run) -> str | None:
    """Why ``run`` breaks the contract (exit 0, or exit 2 with one ``error:`` line and
    no traceback), or ``None``."""
    if run.signal is not None:
        name = signal.Signals(run.signal).name
        why = {"SIGXCPU": f"more than {CPU_SECONDS} s of CPU", "SIGKILL": f"more than {WALL_SECONDS} s",
               "SIGXFSZ": f"output larger than {FILE_BYTES} bytes"}.get(name, name)
        return f"killed: {why}"
    if "Traceback (most recent call last)" in run.stderr:
        return "traceback: " + run.stderr.strip().splitlines()[-1][:300]
    if run.status == 0:
        return None
    lines = run.stderr.splitlines()
    if run.status != 2:
        return f"exit status {run.status}: {run.stderr[-300:]}"
    if len(lines) != 1 or not lines[0].startswith("error: "):
        return f"exit 2 with {len(lines)} stderr lines: {run.stderr[:300]!r}"
    if len(lines[0]) > MAX_ERROR_CHARS:
        return f"an error line of {len(lines[0])} characters: {lines[0][:200]!r}"
    return None


def scratch(prefix: str) -> Path:
    """A fresh folder for a runner's files."""
    return Path(tempfile.mkdtemp(prefix=prefix))
