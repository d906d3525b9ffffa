"""Where optigait keeps what it computes once and reuses (tracking solutions, compiled code),
the digests that name it, and the seals that say an entry is still what was written: a disk
cut short, an edit or a file copied over must not be taken for a result (a library that is
cut short kills the process that loads it with SIGBUS; an edited tracking solution silently
becomes another guess)."""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Sequence

import casadi as ca

from .atomic import write_text

CACHE_ENV = "OPTIGAIT_CACHE"  # a folder; default $XDG_CACHE_HOME/optigait or ~/.cache/optigait


def cache_dir() -> Path:
    # an empty XDG_CACHE_HOME counts as unset (the XDG spec), not as the working directory
    root = os.environ.get(CACHE_ENV) or os.path.join(os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "optigait")
    return Path(root)


def use_empty_cache() -> Path:
    """Point this process, and the processes it starts, at a new empty cache folder: a run as
    on a new machine or for a new model (compiles and tracking included)."""
    folder = tempfile.mkdtemp(prefix="optigait-cold-")
    os.environ[CACHE_ENV] = folder
    return Path(folder)


def graph_digest(f: ca.Function, *context: str) -> str:
    """sha256 of a function's serialised expression graph (every number it holds included)
    and of ``context`` (what else decides what is made from it)."""
    graph = f.serialize()
    h = hashlib.sha256(graph.encode() if isinstance(graph, str) else bytes(graph))
    for text in context:
        h.update(b"\0" + text.encode())
    return h.hexdigest()


def file_sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def write_seal(seal: Path, made_for: dict, files: Sequence[Path]) -> None:
    """Record in ``seal`` what the files were made for and each one's sha256 (by name);
    written once they are complete, atomically."""
    record = {"made_for": made_for, "sha256": {Path(p).name: file_sha256(p) for p in files}}
    write_text(seal, json.dumps(record, indent=2, sort_keys=True) + "\n")


def seal_problem(seal: Path, made_for: dict, files: Sequence[Path]) -> str | None:
    """Why the files are not, as ``seal`` records them, what was written for ``made_for``
    (None: they are). ``made_for`` must be plain JSON (no tuples) to compare equal."""
    if not seal.is_file():
        return f"no {seal.name} (the digests of {', '.join(Path(p).name for p in files)})"
    try:
        record = json.loads(seal.read_text())
    except (OSError, ValueError):
        record = None
    if not isinstance(record, dict) or not isinstance(record.get("sha256"), dict):
        return f"{seal.name} is unreadable"
    if record.get("made_for") != made_for:
        return f"{seal.name} says made for {record.get('made_for')}, not for {made_for}"
    for p in map(Path, files):
        if not p.is_file():
            return f"{p.name} is missing"
        if record["sha256"].get(p.name) != file_sha256(p):
            return f"{p.name} is not the file that was written (its sha256 differs from {seal.name})"
    return None
