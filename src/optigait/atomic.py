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


@contextmanager
def atomic_folder(folder: str | Path) -> Iterator[Path]:
    """Yield a temporary folder to fill; on success it takes the place of ``folder`` (an
    existing one is moved aside first and then removed). Holds ``folder``'s lock throughout,
    and first removes the temporaries that dead processes left beside it."""
    folder = Path(folder)
    folder.parent.mkdir(parents=True, exist_ok=True)
    with target_lock(folder):
        clear_stale_temporaries(folder)
        tmp = _new_temporary(folder, "tmp")
        try:
            yield tmp
            if folder.exists() or folder.is_symlink():
                old = _new_temporary(folder, "old")
                os.replace(folder, old)
                os.replace(tmp, folder)
                _remove(old)
            else:
                os.replace(tmp, folder)
        except BaseException:
            _remove(tmp)
            raise


# A temporary's name says whose it is: ".<target>.<tmp|old>-<host>-<pid>-<random>". A kill -9
# leaves it behind; the next write of the target removes it once its owner is gone. The host
# keeps a process on another machine writing into a shared folder (a Dask worker) from being
# taken for a dead one here.
_OWNED = re.compile(r"\.(?:tmp|old)-(?P<host>.+)-(?P<pid>\d+)-[0-9a-f]+")


def _new_temporary(folder: Path, kind: str) -> Path:
    """A new empty folder beside ``folder``, named for its owner. Made by a plain mkdir, so it
    gets the mode any folder of the user gets (0o777 & ~umask); tempfile.mkdtemp's is 0700."""
    owner = f".{folder.name}.{kind}-{socket.gethostname()}-{os.getpid()}-"
    while True:
        tmp = folder.with_name(owner + os.urandom(4).hex())
        try:
            tmp.mkdir(mode=0o777)
            return tmp
        except FileExistsError:
            continue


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
