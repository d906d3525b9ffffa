"""The study's solves as tasks: the plan (who starts from whom) and one task's work.

A task is finished when its folder ``solves/<id>/`` holds a ``solution.json`` whose task
digest equals the task's: that folder is written atomically, so a killed study loses only the
solves that were running, and a re-run skips everything finished with the same configuration.
"""

from __future__ import annotations

import hashlib
import json
import traceback
from dataclasses import asdict, dataclass
from pathlib import Path

from ..atomic import atomic_folder
from ..model.variants import BASELINE
from ..results import SolutionError, load_solution
from ..results.solution import META_FILE
from .config import StudyConfig

SOLVES = "solves"
VARIANTS = "variants"
TRACKING = "tracking"


@dataclass(frozen=True)
class Task:
    id: str
    kind: str  # "track" or "predict"
    cost: str | None
    guess: str | None  # id of the task whose solution is the initial guess
    depends: tuple[str, ...]
    variant: str = BASELINE

    @property
    def key(self) -> str:
        """Unique over the whole study (task ids repeat across variants)."""
        return f"{self.variant}/{self.id}"

    def digest(self, config: StudyConfig, model_digest: str) -> str:
        spec = {
            "task": asdict(self),
            "settings": config.settings().recorded(),
            "cost": config.cost(self.cost).describe() if self.cost else "winter_tracking",
            "model": model_digest,
        }
        return hashlib.sha256(json.dumps(spec, sort_keys=True, default=str).encode()).hexdigest()[:16]


def plan(config: StudyConfig, variant: str = BASELINE) -> list[Task]:
    """The paper's protocol in dependency order: tracking; the first cost from tracking;
    every other cost from each guess (tracking, the first cost's solution)."""
    first = f"{config.first}-from-{TRACKING}"
    tasks = [Task(TRACKING, "track", None, None, (), variant), Task(first, "predict", config.first, TRACKING, (TRACKING,), variant)]
    for cost in config.costs:
        if cost == config.first:
            continue
        for g in config.guesses:
            source = TRACKING if g == TRACKING else first
            tasks.append(Task(f"{cost}-from-{g}", "predict", cost, source, (source,), variant))
    return tasks


def variant_folder(study: Path, config: StudyConfig, variant: str) -> Path:
    """Where one variant's solves, summary, figures and report live: the study folder itself
    when the study has no variants, else ``variants/<name>/`` (the baseline included)."""
    return Path(study) / VARIANTS / variant if config.variants else Path(study)


def task_folder(folder: Path, task_id: str) -> Path:
    """``folder``: the variant folder (see ``variant_folder``)."""
    return Path(folder) / SOLVES / task_id


def finished(study: Path, task: Task, digest: str) -> dict | None:
    """The saved metadata of a finished task with this digest, else None."""
    path = task_folder(study, task.id) / META_FILE
    try:
        meta = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    return meta if meta.get("task", {}).get("digest") == digest else None


def run_task(task: Task, study: str, config_dict: dict, *dependencies) -> dict:
    """Solve one task (on a Dask worker) and return its metadata. ``dependencies`` are the
    results of the tasks it depends on; Dask passes them so that the order is respected."""
    from ..analysis.metrics import metrics_or_error
    from ..pipeline import guess_from_solution, guess_note, solve_cycle, solve_gait, track
    from .config import config_from_dict

    config = config_from_dict(config_dict)
    model = config.model(task.variant)
    digest = task.digest(config, model.params.digest())
    done = finished(Path(study), task, digest)
    if done is not None:
        return dict(done, skipped=True)
    folder = task_folder(Path(study), task.id)
    settings = config.settings()
    try:
        if task.kind == "track":
            sol = track(model, settings, progress=None)
        else:
            try:
                guess = load_solution(task_folder(Path(study), task.guess), model)
            except SolutionError as exc:
                raise RuntimeError(f"guess {task.guess} has no solution: {exc}") from None
            sol = solve_gait(
                model,
                [config.cost(task.cost)],
                settings,
                guess_from_solution(guess, settings, model),
                progress=None,
                guess_description=f"study task {task.guess}" + guess_note(guess, solve_cycle(model, settings)),
            )
            sol.meta["guess_converged"] = guess.converged
        sol.meta["variant"] = config.variant(task.variant).to_dict()
        sol.meta["metrics"] = metrics_or_error(model, sol)
        sol.meta["task"] = dict(asdict(task), digest=digest)
        sol.save(folder)
        return dict(sol.meta, skipped=False)
    except Exception as exc:  # a failed solve is a result too: recorded, never chosen
        meta = {
            "status": f"failed: {type(exc).__name__}: {exc}",
            "converged": False,
            "objective": None,
            "iterations": None,
            "task": dict(asdict(task), digest=digest),
            "traceback": traceback.format_exc(),
        }
        _write_failure(folder, meta)
        return dict(meta, skipped=False)


def _write_failure(folder: Path, meta: dict) -> None:
    with atomic_folder(folder) as tmp:
        (tmp / META_FILE).write_text(json.dumps(meta, indent=2) + "\n")
