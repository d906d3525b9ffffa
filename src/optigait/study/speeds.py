"""Speed sweeps: the speeds of ``--speeds`` or a study file's ``speeds`` key, and the order in
which they are solved (continuation outward from the speed of the tracking solution)."""

from __future__ import annotations

import math

from ..errors import InputError
from ..settings import FIELD

MAX_SPEEDS = 50  # a sweep is a chain of solves; more than this is a mistake in the step, not a study
_DIGITS = 9  # speeds are rounded to this many decimals, so 0.8 + 3 * 0.1 is 1.1 and not 1.1000000000000003


class SpeedsError(InputError):
    """Bad speeds; the message says what is wrong without naming the option or key."""


def parse_speeds(value) -> tuple[float, ...]:
    """``"START:STOP:STEP"`` (both ends included when STOP is a whole number of steps from
    START), ``"0.8,1.0,1.2"`` or a list of numbers: the speeds in increasing order [m/s]."""
    if isinstance(value, str):
        speeds = _range(value) if ":" in value else [_number(v, value) for v in value.split(",")]
    elif isinstance(value, (list, tuple)):
        speeds = [_number(v, value) for v in value]
    else:
        raise SpeedsError(f"need START:STOP:STEP or a list of speeds [m/s], got {value!r}")
    if not speeds:
        raise SpeedsError("need at least one speed")
    if len(speeds) > MAX_SPEEDS:
        raise SpeedsError(f"{len(speeds)} speeds, at most {MAX_SPEEDS} (a larger step?)")
    field = FIELD["speed"]
    for s in speeds:
        if field.problem(s) is not None:
            raise SpeedsError(f"every speed must be in {field.allowed()}, got {s:g}")
    if len(set(speeds)) != len(speeds):
        raise SpeedsError(f"a speed is given twice ({', '.join(f'{s:g}' for s in speeds)})")
    return tuple(sorted(speeds))


def _number(text, whole) -> float:
    if isinstance(text, bool):
        raise SpeedsError(f"not a number: {text!r} in {whole!r}")
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise SpeedsError(f"not a number: {text!r} in {whole!r} (need START:STOP:STEP or a list 0.8,1.0,1.2)") from None
    if not math.isfinite(v):
        raise SpeedsError(f"not a finite number: {text!r} in {whole!r}")
    return round(v, _DIGITS)


def _range(text: str) -> list[float]:
    parts = text.split(":")
    if len(parts) != 3:
        raise SpeedsError(f"need START:STOP:STEP (three numbers), got {text!r}")
    start, stop, step = (_number(p, text) for p in parts)
    if step <= 0:
        raise SpeedsError(f"STEP must be > 0, got {step:g} in {text!r}")
    if stop < start:
        raise SpeedsError(f"STOP {stop:g} is below START {start:g} in {text!r}")
    # a whole number of steps up to STOP, allowing for the rounding of decimal steps
    n = math.floor((stop - start) / step + 1e-9)
    if n + 1 > MAX_SPEEDS:
        raise SpeedsError(f"{n + 1} speeds, at most {MAX_SPEEDS} (a larger step?)")
    return [round(start + i * step, _DIGITS) for i in range(n + 1)]


def continuation(speeds: tuple[float, ...], start_speed: float) -> list[tuple[float, float | None]]:
    """(speed, the neighbour whose solution is its guess) in solve order: first the speed
    closest to ``start_speed`` (no neighbour: it starts from the tracking solution), then
    outward in both directions, each speed from the next one towards the first."""
    centre = min(range(len(speeds)), key=lambda i: (abs(speeds[i] - start_speed), i))
    order = [(speeds[centre], None)]
    for i in range(1, len(speeds)):
        if centre + i < len(speeds):
            order.append((speeds[centre + i], speeds[centre + i - 1]))
        if centre - i >= 0:
            order.append((speeds[centre - i], speeds[centre - i + 1]))
    return order


def speed_label(speed: float) -> str:
    """A speed in a task name: two decimals ("1.30"), more when the speed needs them."""
    two = f"{speed:.2f}"
    return two if abs(float(two) - speed) < 1e-9 else f"{speed:.{_DIGITS}f}".rstrip("0")
