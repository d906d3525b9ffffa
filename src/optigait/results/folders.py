"""Where optigait may write, decided once for every command and the API. A result folder is
replaced whole when it is written again, a study folder and `optigait model`'s folder are
filled in; so a folder that is neither new, empty nor of the kind about to be written is
refused before any work: writing there would delete, or mix with, what the user keeps in it."""

from __future__ import annotations

import os
from contextlib import ExitStack, contextmanager
from pathlib import Path
from typing import Iterator

from ..errors import InputError
from ..locks import FolderBusy, target_lock

TRAJECTORY_FILE = "trajectory.csv"
META_FILE = "solution.json"
STUDY_FILE = "study.json"  # the marker of a study, sweep or landscape folder (study/runner.py)
MODEL_FIGURES = ("standing.png", "isometric_joint_moments.png")  # all that `optigait model` writes

# what a folder of each kind is, and what writing one into another folder would do there
KINDS = {
    "result": f"an optigait result folder ({META_FILE} and {TRAJECTORY_FILE})",
    "study": f"a study folder ({STUDY_FILE})",
    "model": f"a folder of `optigait model`'s figures ({', '.join(MODEL_FIGURES)})",
}
WRITES = {"result": "replace it whole, deleting what it holds", "study": "mix the study with what it holds", "model": "mix its figures with what it holds"}


def folder_kind(folder: str | Path) -> str:
    """"missing", "file", "empty", "result" (solution.json and trajectory.csv), "study",
    "model" (nothing but its figures) or "other"."""
    folder = Path(folder)
    if not folder.exists():
        return "file" if folder.is_symlink() else "missing"  # a dangling link is no folder to make
    if not folder.is_dir():
        return "file"
    names = {p.name for p in folder.iterdir()}
    if not names:
        return "empty"
    if (folder / META_FILE).is_file() and (folder / TRAJECTORY_FILE).is_file():
        return "result"
    if (folder / STUDY_FILE).is_file():
        return "study"
    return "model" if names <= set(MODEL_FIGURES) else "other"


def unwritable(target: str | Path) -> str | None:
    """Why ``target`` (a folder to create or fill) cannot be written, or None: checked before
    any work, so that a solve does not run for minutes and then find it cannot be saved."""
    if folder_kind(target) == "file":
        return f"'{target}' exists and is not a folder"
    return uncreatable(target)


def uncreatable(target: str | Path) -> str | None:
    """Why ``target`` (a file or folder) cannot be made where it is, or None."""
    target = Path(target)
    existing = target.parent
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        return f"cannot create '{target}': '{existing}' is a file"
    if not os.access(existing, os.W_OK | os.X_OK):
        return f"cannot create '{target}': no permission to write in '{existing}'"
    return None


def check_target(folder: str | Path, field: str, kind: str = "result") -> str:
    """Raise InputError naming ``field`` unless ``folder`` may take a folder of ``kind``: it is
    new, empty or of that kind already; a result folder, replaced whole, also never the
    working directory or one around it. Returns the folder's kind now."""
    folder = Path(folder)
    problem = unwritable(folder)
    if problem:
        raise InputError(field, problem)
    if kind == "result" and _holds_working_directory(folder):
        raise InputError(field, f"'{folder}' is the working directory or holds it; a result folder is replaced whole: give another folder")
    found = folder_kind(folder)
    if found not in ("missing", "empty", kind):
        what = f"is {KINDS[found]}, not {KINDS[kind]}" if found in KINDS else f"is not empty and is not {KINDS[kind]}"
        raise InputError(field, f"'{folder}' {what}: writing there would {WRITES[kind]}; give a new or empty folder")
    return found


def _holds_working_directory(folder: Path) -> bool:
    try:
        cwd = Path.cwd().resolve()
    except FileNotFoundError:  # the working directory was removed: nothing to protect
        return False
    target = folder.resolve()
    return target == cwd or target in cwd.parents


@contextmanager
def writing(folder: str | Path, field: str) -> Iterator[Path]:
    """Hold ``folder``'s lock (locks.py) from now until its result is saved, after checking it
    (``check_target``): a second process writing it is refused with a FolderBusy naming
    ``field``. Folders made to hold the lock file are removed again if nothing was saved."""
    folder = Path(folder)
    check_target(folder, field)  # before any folder is made: a refused one writes nothing
    with ExitStack() as stack:
        stack.callback(_remove_empty, _make_folders(folder.parent))
        try:
            stack.enter_context(target_lock(folder))
        except FolderBusy as exc:
            raise exc.named(field) from None
        check_target(folder, field)  # again under the lock: another writer may have been first
        yield folder


def _make_folders(folder: Path) -> list[Path]:
    """Make ``folder`` and its missing parents; return the ones made, innermost first."""
    missing = [f for f in (folder, *folder.parents) if not f.exists()]
    folder.mkdir(parents=True, exist_ok=True)
    return missing


def _remove_empty(folders: list[Path]) -> None:
    for f in folders:
        try:
            f.rmdir()
        except OSError:  # not empty (the result, or another process's): kept
            return
