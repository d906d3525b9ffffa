"""Running ``optigait study`` as a user does, and reading what it wrote."""

import csv
import os
import subprocess
import sys
from pathlib import Path

SMALL = 'nodes = 25\ntolerance = 1e-4\ncosts = ["J2", "J4"]\n'


def study(*args, env=None, **kw):
    e = dict(os.environ, OMP_NUM_THREADS="1", **(env or {}))
    return subprocess.run([sys.executable, "-m", "optigait", "study", *args], capture_output=True, text=True, env=e, **kw)


def rows(folder: Path) -> list[dict]:
    with open(folder / "summary.csv") as fh:
        return list(csv.DictReader(fh))
