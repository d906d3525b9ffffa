"""Are a user's numbers in the units their file says? Refusals of data whose values cannot be
in the declared unit, each naming the column and the unit the values look like.

Both mix-ups were accepted or refused with a wrong hint before: a vertical GRF given in body
weights where newtons are expected tracked to a fit of 12 SD (exit status 0), and degrees under
a header saying radians were taken for a sign flip. A GRF in newtons is no unit error whatever
the subject weighs: it was refused for a 30 kg subject (0.44 of the model's body weight).
"""

from __future__ import annotations

import warnings

import numpy as np

from .gait_data import GaitDataError

# No hip, knee, ankle or trunk angle of a walk reaches half a turn: a value beyond pi in a
# column read as radians is degrees. The other way round, a walking knee flexes 60-70 deg in
# swing (Winter 1991; 40 deg even in a stiff-knee gait): angles read as degrees whose largest
# magnitude stays below pi degrees are radians.
RADIANS_AT_MOST = np.pi

# The most one foot's vertical GRF can be in a step [BW]: walking up to 2.2 m/s stays below
# 1.5 BW and slow running reaches 2-2.5 BW (Keller et al. 1996, Clin Biomech 11:253-259); more is
# a landing from a jump. The verdict's foot_vertical_grf limit, and here: a peak of at most this
# in the file's own numbers is a GRF written in body weights.
FOOT_GRF_MAX_BW = 3.0
# A foot's vertical GRF peaks at 1.0-1.2 body weights in walking (Winter 2009): a cycle whose
# peak stays below half the body weight is not a walking foot's in newtons.
GRF_PEAK_LEAST_BW = 0.5
# The lightest person the model's ranges allow: 12 kg, a 3-year-old (the packaged parameter
# file's [segments.range], Winter 2009 over 12-200 kg), weighed on Earth, where force plates are.
LIGHTEST_BODY_MASS = 12.0  # kg
EARTH_GRAVITY = 9.80665  # m/s^2, standard gravity
# A walking foot's vertical GRF in newtons peaks above this for anyone the ranges allow (59 N):
# a peak below it in the file's numbers is no person's force in newtons.
LEAST_PEAK_NEWTONS = GRF_PEAK_LEAST_BW * LIGHTEST_BODY_MASS * EARTH_GRAVITY


def check_angle_units(where: str, columns: dict[str, tuple[str, np.ndarray]], degrees: bool, mot: bool) -> None:
    """``columns``: column label -> (our signal, values as the file holds them), angles only;
    ``mot``: an OpenSim file (its header says the unit), else a CSV (the map file's [data] angles)."""
    largest = {label: float(np.max(np.abs(v))) for label, (_, v) in columns.items()}
    said = "the header's inDegrees" if mot else "[data] angles (radians unless the map file says \"deg\")"
    if not degrees and largest and max(largest.values()) > RADIANS_AT_MOST:
        label = max(largest, key=largest.get)
        fix = "inDegrees=yes" if mot else '[data] angles = "deg" in the --map file'
        raise GaitDataError(f"{where}: {label}: {said} says radians, but the values look like degrees "
                            f"(up to {largest[label]:.0f}, beyond pi): write {fix}")
    knees = [label for label, (signal, _) in columns.items() if signal.startswith("knee")]
    if degrees and knees and max(largest[k] for k in knees) < RADIANS_AT_MOST:
        label = max(knees, key=largest.get)
        fix = "inDegrees=no" if mot else 'no [data] angles = "deg"'
        raise GaitDataError(f"{where}: {label}: {said} says degrees, but the values look like radians "
                            f"(the knee flexes at most {largest[label]:.2f}): write {fix}")


def check_grf_units(where: str, label: str, signal: str, values: np.ndarray, body_weight: float) -> None:
    """``values``: the vertical GRF ``signal`` of column ``label``, in the file's numbers with the
    [map]'s sign applied (newtons expected, upward positive). Refused where no person's foot could
    give it in newtons; a peak in newtons far from ``body_weight`` (the model's) is warned about."""
    peak = float(np.max(values))
    said = f"{where}: {label}: the vertical GRF peaks at"
    if peak <= 0.0:
        raise GaitDataError(f"{said} {peak:.3g}: upward is positive; a leading minus in the [map] flips a column "
                            f'(e.g. {label} = "-{signal}")')
    if peak <= FOOT_GRF_MAX_BW:
        raise GaitDataError(f"{said} {peak:.2f}: it looks like body weights or kN; give newtons")
    if peak < LEAST_PEAK_NEWTONS:
        raise GaitDataError(f"{said} {peak:.3g}, less than a walking foot's of the lightest person the model allows "
                            f"({LEAST_PEAK_NEWTONS:.0f} N at {LIGHTEST_BODY_MASS:g} kg): give newtons, over a cycle that holds this foot's stance")
    if not GRF_PEAK_LEAST_BW <= peak / body_weight <= FOOT_GRF_MAX_BW:
        warnings.warn(f"{said} {peak / body_weight:.2f} of the model's body weight ({peak:.0f} N of {body_weight:.0f} N), "
                      "a walking foot's at 1.0-1.2: body.mass_scale = the subject's weight / the model's (--set, a variant) "
                      "fits the model to a subject of another weight", stacklevel=4)
