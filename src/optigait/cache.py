"""Where optigait keeps what it computes once and reuses: tracking solutions, compiled code."""

from __future__ import annotations

import os
from pathlib import Path

CACHE_ENV = "OPTIGAIT_CACHE"  # a folder; default $XDG_CACHE_HOME/optigait or ~/.cache/optigait


def cache_dir() -> Path:
    root = os.environ.get(CACHE_ENV) or os.path.join(os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")), "optigait")
    return Path(root)
