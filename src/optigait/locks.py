"""One writer per target: an exclusive fcntl lock on a hidden file beside it,
``.<target>.lock``, taken without waiting. A second process is refused at once instead of
writing over the first one's result when it finishes; the kernel drops a killed process's lock,
so a lock is never stale. Re-entrant within a thread (the command line holds its --out's lock
across the solve, and the save inside takes it again)."""

from __future__ import annotations

import fcntl
import os
import threading
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

from .errors import InputError

_held = threading.local()  # lock path -> [file descriptor, depth], per thread


class FolderBusy(InputError):
    """Another process holds the lock of ``target``; ``pid``: its process id, if it said.
    ``field``: the input that named the target (named() adds it where it is known)."""

    def __init__(self, target: Path, pid: int | None, field: str = ""):
        who = f"another optigait process{f' (pid {pid})' if pid else ''}"
        super().__init__(field, f"{who} is writing '{target}' now; wait for it to finish or give another folder")
        self.target, self.pid = target, pid

    def named(self, field: str) -> "FolderBusy":
        return FolderBusy(self.target, self.pid, field)


def lock_path(target: str | Path) -> Path:
    target = Path(os.path.abspath(target))  # one name per target however it is spelled ("a/../b"), links not followed
    return target.with_name(f".{target.name}.lock")


@contextmanager
def target_lock(target: str | Path) -> Iterator[None]:
    """Hold the lock of ``target`` (its parent folder must exist); FolderBusy if another
    process holds it. The lock file is removed when the lock is let go."""
    path = lock_path(target)
    held = _held.__dict__
    if path in held:
        held[path][1] += 1
        try:
            yield
        finally:
            held[path][1] -= 1
        return
    held[path] = [_acquire(path, Path(target)), 1]
    try:
        yield
    finally:
        fd = held.pop(path)[0]
        path.unlink(missing_ok=True)  # while still locked: a waiting opener then sees another file
        os.close(fd)


def _acquire(path: Path, target: Path) -> int:
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise FolderBusy(target, _owner(path)) from None
        try:
            same = os.stat(path).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if same:  # else its holder removed the file between our open and lock: lock the new one
            os.ftruncate(fd, 0)
            os.write(fd, f"{os.getpid()}\n".encode())
            return fd
        os.close(fd)


def _owner(path: Path) -> int | None:
    try:
        return int(path.read_text().strip())
    except (OSError, ValueError):
        return None
