"""Are a user's numbers in the units their file says? Refusals of data whose values cannot be
in the declared unit, each naming the column and the unit the values look like.

Both mix-ups were accepted or refused with a wrong hint before: a vertical GRF given in body
weights where newtons are expected tracked to a fit of 12 SD (exit status 0), and degrees under
a header saying radians were taken for a sign flip.
"""

from __future__ import annotations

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


def check_grf_units(where: str, label: str, values: np.ndarray, body_weight: float) -> None:
    """``values``: a vertical GRF column as the file holds it (newtons expected)."""
    peak = float(np.max(values))
    if peak / body_weight >= GRF_PEAK_LEAST_BW:
        return
    if 0.0 < peak <= FOOT_GRF_MAX_BW:
        raise GaitDataError(f"{where}: {label}: the vertical GRF peaks at {peak:.2f}, where the model's body weight is "
                            f"{body_weight:.0f} N: it looks like body weights; give newtons")
    raise GaitDataError(f"{where}: {label}: the vertical GRF peaks at {peak / body_weight:.2f} body weights ({peak:.3g} N), "
                        "a walking foot's at 1.0-1.2: give newtons, over a cycle that holds this foot's stance")
