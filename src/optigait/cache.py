"""Where optigait keeps what it computes once and reuses (tracking solutions, compiled code),
and the digests that name it."""

from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path

import casadi as ca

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
