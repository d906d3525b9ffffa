"""The solve settings, each declared once: default, unit, allowed values, a one-line
description, and how each front end spells it (the command line's flag, the study file's key).

``Settings`` (a frozen dataclass) is built from this table; the command line builds its
options from it, the study file reads its keys from it, and the problem and the solver take
their defaults from it. A bad value raises ``SettingsError``, which carries the field: each
front end words the message in its own spelling (``--max-iter`` on the command line,
``max_iterations`` in a study file).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from .errors import InputError
from .transcription import SCHEMES

MAX_SPEED = 5.0  # m/s: faster is not walking, and not a model regime we check

# Weight of the p = 2 effort term beside Winter tracking: the largest that keeps every tracked
# signal within 1 SD (RMS), as the paper asks of its tracking solution (bench/tracking_weight.py,
# 50 nodes: worst signal 0.50 SD at 0.1, 0.60 at 10, 0.73 at 30, 1.05 at 100). More weight means
# less co-contraction in the guess of every prediction (peak activation 0.91 at 0.1, 0.66 at 30).
DEFAULT_COST = "J4"  # of a prediction that names none
FIRST_COST = "J2"  # the paper's first prediction, and the cost of a sweep or landscape that names none
TRACKING_EFFORT_WEIGHT = 30.0

# "auto": half for a left-right symmetric model, full otherwise (problem.gait.choose_cycle)
CYCLE_CHOICES = ("auto", "half", "full")

# the paper's mesh: the default mesh, and the mesh a finer prediction is first solved on
PAPER_INTERVALS = 50
# Building a J2 prediction's NLP and its derivatives peaks at 0.35 MB per interval over the
# 89 MB of the imports (119 MB at 50 intervals, 240 MB at 400, 449 MB at 1000: resource's
# ru_maxrss after build_gait and NLPFunctions.of, 2026-12-22), and a solve's time grows about
# linearly (10 s at 200 intervals, docs/performance.md): 2000 intervals, 40 times the paper's
# mesh and 10 times the finest one measured, is about 0.8 GB and a quarter of an hour of one
# solve; a million (1e6, 350 GB) is a typing slip, not a mesh.
MAX_INTERVALS = 2000
# IPOPT's max_iter is a C int; the slowest solve of the studies took 1163 iterations
# (docs/costs.md, J2 + 1e-6 accelerations): 100000 is 86 times that, hours of one solve
MAX_ITERATIONS = 100_000

COUNT_UNITS = ("intervals", "iterations")  # units that are counts: "a whole number of ..."


@dataclass(frozen=True)
class Field:
    """One setting. ``low``/``high`` bound a number (``open_low``/``open_high``: the bound
    itself is excluded); ``choices`` lists the allowed strings; ``flag``/``key``: its spelling
    on the command line and in a study file (None: not settable there)."""

    name: str
    kind: type  # float, int, str, or tuple (a pair of floats, lower <= upper)
    default: object
    unit: str  # "1": dimensionless; "": none (a name)
    description: str
    flag: str | None = None
    key: str | None = None
    flag_aliases: tuple[str, ...] = ()
    key_aliases: tuple[str, ...] = ()
    low: float | None = None
    high: float | None = None
    open_low: bool = False
    open_high: bool = False
    choices: tuple[str, ...] = ()
    # a setting added after study folders were recorded: left out of the study record (and so
    # of the study's and its tasks' digests) while it has its default, so those folders resume
    recorded_at_default: bool = True

    def spelling(self, front_end: str) -> str:
        """The field's name for ``front_end``: "cli" (its flag), "study" (its key), or
        anything else (the attribute name)."""
        spelled = {"cli": self.flag, "study": self.key}.get(front_end)
        return spelled or self.name

    def allowed(self) -> str:
        """The allowed values in words: "(0, 5] m/s", "a whole number of intervals in [5, 2000]"."""
        if self.choices:
            return ", ".join(self.choices)
        if self.kind is int:
            noun = f" of {self.unit}" if self.unit in COUNT_UNITS else ""
            return f"a whole number{noun} in [{self.low:g}, {self.high:g}]"
        if self.kind is tuple:
            return f"two numbers 0 < lower <= upper [{self.unit}]"
        return self.interval() + (f" {self.unit}" if self.unit not in ("", "1") else "")

    def interval(self) -> str:
        """The allowed range of a real number: "(0, 5]"."""
        return f"{'(' if self.open_low else '['}{self.low:g}, {self.high:g}{')' if self.open_high else ']'}"

    def problem(self, value) -> str | None:
        """What is wrong with ``value`` (None: nothing)."""
        if self.choices:
            return None if value in self.choices else f"unknown {self.name} {value!r} (allowed: {self.allowed()})"
        if self.kind is tuple:
            ok = isinstance(value, (tuple, list)) and len(value) == 2 and all(map(_is_number, value)) and 0 < value[0] <= value[1]
            return None if ok else f"need {self.allowed()}, got {value!r}"
        if self.kind is int:
            ok = isinstance(value, int) and not isinstance(value, bool) and self.low <= value <= self.high
            return None if ok else f"must be {self.allowed()}, got {value!r}"
        ok = _is_number(value) and _above(value, self.low, self.open_low) and _above(self.high, value, self.open_high)
        return None if ok else f"must be in {self.allowed()}, got {value!r}"

    def help(self, default: str | None = None) -> str:
        """One line for ``--help``: what, [unit], allowed values, default."""
        unit = f" [{self.unit}]" if self.unit else ""
        if self.choices:
            allowed = f": {' or '.join(self.choices)}"
        elif self.kind is int:
            allowed = f", {self.low:g} to {self.high:g}"
        elif self.kind is tuple:
            allowed = ", lower and upper, 0 < lower <= upper"
        else:
            allowed = f", allowed {self.interval()}"
        shown = default if default is not None else f"{self.default}" + (f" {self.unit}" if self.unit not in ("", "1", *COUNT_UNITS) else "")
        return f"{self.description}{unit}{allowed} (default {shown})"


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _above(value, bound, strict: bool) -> bool:
    return bound is None or (value > bound if strict else value >= bound)


FIELDS: tuple[Field, ...] = (
    Field("speed", float, 1.1, "m/s", "average walking speed", flag="--speed", key="speed", low=0.0, high=MAX_SPEED, open_low=True),
    Field(
        "intervals", int, PAPER_INTERVALS, "intervals", "mesh: collocation intervals over the half cycle (N intervals give N + 1 nodes; a full-cycle solve has 2N); "
        "a prediction on more than --refine-from is solved on that many first",
        flag="--intervals", key="intervals", flag_aliases=("--nodes",), key_aliases=("nodes",), low=5, high=MAX_INTERVALS,
    ),
    Field(
        "refine_from", int, PAPER_INTERVALS, "intervals", "a prediction on more intervals than this is solved on this many first and continued "
        "from that solution and its multipliers (pipeline.refine); as many as --intervals or more: solved directly",
        flag="--refine-from", key="refine_from", low=5, high=MAX_INTERVALS, recorded_at_default=False,
    ),
    Field(
        "scheme", str, "euler", "", "transcription scheme: euler (backward Euler, velocities the positions' differences), "
        "euler-velocities (the same with velocities as unknowns), midpoint (implicit midpoint)",
        flag="--scheme", key="scheme", choices=tuple(SCHEMES),
    ),
    Field("duration_bounds", tuple, (0.3, 0.9), "s", "bounds of the half-cycle duration (doubled for a full cycle)"),
    Field(
        "tolerance", float, 1e-6, "1", "IPOPT tolerance (the objective is scaled to 1 at the guess)",
        flag="--tol", key="tolerance", low=0.0, high=1.0, open_low=True, open_high=True,
    ),
    Field("max_iterations", int, 3000, "iterations", "IPOPT iteration limit", flag="--max-iter", key="max_iterations", low=1, high=MAX_ITERATIONS),
    Field(
        "tracking_effort_weight", float, TRACKING_EFFORT_WEIGHT, "1", "weight of the p = 2 effort term in the tracking problem",
        flag="--tracking-effort-weight", key="tracking_effort_weight", low=0.0, high=1e3, open_high=True,
    ),
    Field(
        "cycle", str, "auto", "", "gait cycle solved: half (left-right symmetry), full (plain periodicity, 2 x intervals), "
        "auto (full when the legs differ, else half)",
        flag="--cycle", key="cycle", choices=CYCLE_CHOICES, recorded_at_default=False,
    ),
)
FIELD = {f.name: f for f in FIELDS}


def default(name: str):
    """The declared default of setting ``name``."""
    return FIELD[name].default


class SettingsError(InputError):
    """An invalid setting. ``setting``: the Field (``field``: its name), ``problem``: what is
    wrong, without the name; ``worded(front_end)``: the message in that front end's spelling."""

    def __init__(self, setting: Field, problem: str):
        super().__init__(setting.name, problem)
        self.setting = setting

    def worded(self, front_end: str = "python", spelled: str | None = None) -> str:
        return f"{spelled or self.setting.spelling(front_end)}: {self.problem}"


def check(name: str, value) -> None:
    """Raise SettingsError unless ``value`` is allowed for setting ``name``."""
    field = FIELD[name]
    problem = field.problem(value)
    if problem is not None:
        raise SettingsError(field, problem)


class _SettingsBase:
    def __post_init__(self):
        for f in FIELDS:
            value = getattr(self, f.name)
            check(f.name, value)
            if f.kind is float:  # a whole number given for a real one (TOML's 1 for 1.0)
                object.__setattr__(self, f.name, float(value))
            elif f.kind is tuple:
                object.__setattr__(self, f.name, tuple(float(v) for v in value))

    def ipopt(self) -> dict:
        return {"tol": self.tolerance, "max_iter": self.max_iterations}

    def study_dict(self) -> dict:
        """The settings a study file holds, by their study-file keys (see ``recorded``)."""
        return {f.key: getattr(self, f.name) for f in FIELDS if f.key and f.name in self.recorded()}

    def recorded(self) -> dict:
        """The settings by name as study records and task digests hold them: all but those
        declared ``recorded_at_default=False`` while they have their default."""
        return {f.name: getattr(self, f.name) for f in FIELDS if f.recorded_at_default or getattr(self, f.name) != f.default}


Settings = dataclasses.make_dataclass(
    "Settings",
    [(f.name, f.kind if f.kind is not tuple else tuple[float, float], dataclasses.field(default=f.default)) for f in FIELDS],
    bases=(_SettingsBase,),
    frozen=True,
)
Settings.__module__ = __name__  # make_dataclass's own ``module`` argument is Python 3.12+
Settings.__doc__ = "The solve settings; fields, defaults and allowed values: ``FIELDS``."
