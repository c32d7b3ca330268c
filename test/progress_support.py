"""Running the command line with its stderr on a pseudo-terminal (the ``pty`` module)."""
from __future__ import annotations

import os
import pty
import subprocess
import threading
from pathlib import Path
from typing import NamedTuple

from ros_support import BIN_DIR

CLI = str(BIN_DIR / "robot-pip-planner")


class Run(NamedTuple):
    returncode: int
    stdout: str
    terminal: bytes  # what the command wrote to its terminal (stderr)


def run_on_terminal(*args: str, cwd: Path | None = None, timeout: float = 120) -> Run:
    """Run ``robot-pip-planner args`` with stderr on a pseudo-terminal, stdout on a pipe."""
    master, slave = pty.openpty()
    chunks: list[bytes] = []

    def read() -> None:
        while True:
            try:
                data = os.read(master, 4096)
            except OSError:  # EIO: every end of the terminal is closed
                return
            if not data:
                return
            chunks.append(data)

    try:
        proc = subprocess.Popen([CLI, *args], stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                stderr=slave, cwd=cwd, text=True)
        os.close(slave)
        slave = -1
        reader = threading.Thread(target=read, daemon=True)
        reader.start()
        try:
            out, _ = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            raise
        reader.join(timeout)
    finally:
        if slave >= 0:
            os.close(slave)
        os.close(master)
    return Run(proc.returncode, out, b"".join(chunks))


def run_off_terminal(*args: str, cwd: Path | None = None, timeout: float = 120) -> subprocess.CompletedProcess:
    """Run ``robot-pip-planner args`` with stdout and stderr on pipes."""
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL, cwd=cwd)
