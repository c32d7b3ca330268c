"""Writing output files safely: never overwriting by surprise, never through a symlink.

:func:`write_new_file` lets a writer (a picture, an animation) write a hidden temporary
file next to the target, then puts it in place: with ``force=False`` by a hard link,
which fails if anything exists at the target (a file, a directory, a symlink, even a
dangling one), with ``force=True`` by a rename, which replaces a symlink itself and not
the file it points to.  On every failure the temporary file is removed.

Examples
--------
>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> write_new_file(folder / "a.txt", lambda tmp: tmp.write_text("one"), force=False).read_text()
'one'
>>> write_new_file(folder / "a.txt", lambda tmp: tmp.write_text("two"), force=False)  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
robot_pip_planner.errors.InvalidInputError: cannot write '.../a.txt': it exists already (give --force to replace it)
>>> write_new_file(folder / "a.txt", lambda tmp: tmp.write_text("two"), force=True).read_text()
'two'
>>> sorted(p.name for p in folder.iterdir())
['a.txt']
"""
from __future__ import annotations

import errno
import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

from .errors import InvalidInputError
from .inputs import check_path, show_path

__all__ = ["check_new_file", "write_new_file"]


def _exists(path: Path) -> InvalidInputError:
    what = "a symlink" if path.is_symlink() else "a directory" if path.is_dir() else "it"
    return InvalidInputError(f"cannot write {show_path(str(path))}: {what} exists already"
                             + ("" if what == "a directory" else " (give --force to replace it)"))


def check_new_file(path: str | os.PathLike[str], *, force: bool) -> Path:
    """Check up front that ``path`` can be written: its folder exists, and nothing is
    there unless ``force`` (a directory never)."""
    p = Path(check_path(path, "output file"))
    if not p.parent.is_dir():
        raise InvalidInputError(f"cannot write {show_path(str(p))}: the folder "
                                f"{show_path(str(p.parent))} does not exist")
    if os.path.lexists(p) and (not force or (p.is_dir() and not p.is_symlink())):
        raise _exists(p)
    return p


def write_new_file(path: str | os.PathLike[str], write: Callable[[Path], object], *, force: bool) -> Path:
    """Call ``write(tmp)`` to fill a temporary file with the same ending as ``path``,
    then move it to ``path`` (see the module docstring).  Returns ``path``."""
    p = check_new_file(path, force=force)
    fd, name = tempfile.mkstemp(prefix=f".{p.stem}.", suffix=p.suffix, dir=p.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~_umask())
        if force:
            os.replace(tmp, p)
        else:
            _link_new(tmp, p)
    except OSError as exc:
        raise InvalidInputError(f"cannot write {show_path(str(p))}: {exc.strerror or exc}") from None
    finally:
        tmp.unlink(missing_ok=True)
    return p


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _link_new(tmp: Path, target: Path) -> None:
    """Put ``tmp``'s content at ``target``, failing if ``target`` exists in any form."""
    try:
        os.link(tmp, target, follow_symlinks=False)
        return
    except FileExistsError:
        raise _exists(target) from None
    except OSError as exc:
        if exc.errno not in (errno.EPERM, errno.ENOTSUP, errno.EXDEV, errno.EMLINK, errno.ENOSYS):
            raise
    # no hard links here: create exclusively (O_EXCL never follows a symlink) and copy
    try:
        fd = os.open(target, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0), 0o644)
    except FileExistsError:
        raise _exists(target) from None
    with os.fdopen(fd, "wb") as out, open(tmp, "rb") as src:
        shutil.copyfileobj(src, out)
