"""Atomic writes: build under a temporary name beside the target, then rename into place, so
an interrupted or failing write never leaves a half-written file or folder. A folder's
writers hold a lock on it (``target_lock``), so two processes never write one target at once."""

from __future__ import annotations

import os
import re
import shutil
import socket
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

from .locks import target_lock


@contextmanager
def atomic_file(path: str | Path, suffix: str = "") -> Iterator[Path]:
    """Yield a temporary path to write; on success it replaces ``path``. ``suffix`` keeps the
    extension for writers that choose the format by it (matplotlib, Pillow)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp{suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text(path: str | Path, text: str) -> Path:
    with atomic_file(path) as tmp:
        tmp.write_text(text)
    return Path(path)


def through_link(folder: str | Path) -> Path:
    """Where writing ``folder`` goes: a symbolic link to something is written where it points
    (the link is the user's way of naming that folder and stays), anything else is itself (a
    dangling link is refused before any work by results/folders.py, and replaced as it is in
    optigait's own folders). Resolved once per check and once per save, so both see one target."""
    folder = Path(folder)
    return Path(os.path.realpath(folder)) if folder.is_symlink() and folder.exists() else folder


@contextmanager
def atomic_folder(folder: str | Path) -> Iterator[Path]:
    """Yield a temporary folder to fill; on success it takes the place of ``folder`` (an
    existing one, or a file, is moved aside first and then removed). Holds ``folder``'s lock
    throughout, and first removes the temporaries that dead processes left beside it."""
    folder = through_link(folder)
    folder.parent.mkdir(parents=True, exist_ok=True)
    with target_lock(folder):
        clear_stale_temporaries(folder)
        tmp = _new_temporary(folder, "tmp")
        try:
            yield tmp
            _replace(folder, tmp)
        except BaseException:
            _remove(tmp)
            raise


def _replace(folder: Path, tmp: Path) -> None:
    """Rename ``tmp`` onto ``folder``, moving what is there aside under a name that nothing
    holds yet (renaming a file or a link onto an existing folder fails), back if that fails."""
    if not (folder.exists() or folder.is_symlink()):
        os.replace(tmp, folder)
        return
    old = _unused_name(folder, "old")
    os.replace(folder, old)
    try:
        os.replace(tmp, folder)
    except BaseException:
        os.replace(old, folder)
        raise
    _remove(old)


# A temporary's name says whose it is: ".<target>.<tmp|old>-<host>-<pid>-<random>". A kill -9
# leaves it behind; the next write of the target removes it once its owner is gone. The host
# keeps a process on another machine writing into a shared folder (a Dask worker) from being
# taken for a dead one here.
_OWNED = re.compile(r"\.(?:tmp|old)-(?P<host>.+)-(?P<pid>\d+)-[0-9a-f]+")


def _new_temporary(folder: Path, kind: str) -> Path:
    """A new empty folder beside ``folder``, named for its owner. Made by a plain mkdir, so it
    gets the mode any folder of the user gets (0o777 & ~umask); tempfile.mkdtemp's is 0700."""
    while True:
        tmp = _unused_name(folder, kind)
        try:
            tmp.mkdir(mode=0o777)
            return tmp
        except FileExistsError:
            continue


def _unused_name(folder: Path, kind: str) -> Path:
    """A temporary's name beside ``folder`` that nothing holds now; made by nobody else after
    this, as it holds this process's id and clear_stale_temporaries leaves a live one's alone."""
    owner = f".{folder.name}.{kind}-{socket.gethostname()}-{os.getpid()}-"
    while True:
        name = folder.with_name(owner + os.urandom(4).hex())
        if not (name.exists() or name.is_symlink()):
            return name


def clear_stale_temporaries(folder: str | Path) -> list[Path]:
    """Remove the temporaries of ``folder`` (and of the folder it replaced) whose process, on
    this machine, is gone; return them. Those of a live process or another machine stay."""
    folder = Path(folder)
    if not folder.parent.is_dir():
        return []
    here, prefix, stale = socket.gethostname(), f".{folder.name}.", []
    for entry in folder.parent.iterdir():
        owned = _OWNED.fullmatch(entry.name[len(prefix) - 1 :]) if entry.name.startswith(prefix) else None
        if owned and owned["host"] == here and not _alive(int(owned["pid"])):
            _remove(entry)
            stale.append(entry)
    return stale


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def _remove(path: Path) -> None:
    if path.is_symlink() or path.is_file():
        path.unlink(missing_ok=True)
    else:
        shutil.rmtree(path, ignore_errors=True)
