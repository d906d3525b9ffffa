"""Reading a user's gait data: units per header, column mapping, SDs, cycle and speed."""

import numpy as np
import pytest

from optigait.problem.data_files import DEFAULT_SD, read_gait_data
from optigait.problem.gait_data import REQUIRED, GaitDataError
from optigait.problem.winter import winter_data

BW = 735.75
N = 40  # samples over one cycle of 1.2 s


def _cycle():
    """A gait cycle made of Winter's mean angles (rad) and vertical GRF (BW) at N samples."""
    w = winter_data()
    t = np.linspace(0.0, 1.2, N + 1)  # both ends, like optigait's own export
    pct = 100.0 * t / 1.2
    cols = {"time": t, "trunk_x": 1.25 * t}
    cols.update({s: w.at(s, pct) for s in REQUIRED})
    cols["grf_y_r"] = w.at("grf_y_r", pct) * BW
    return cols


def write_mot(path, cols, degrees, labels=None):
    names = labels or list(cols)
    data = np.column_stack([np.degrees(v) if degrees and k in REQUIRED else v for k, v in cols.items()])
    head = f"test\nversion=1\nnRows={len(data)}\nnColumns={len(names)}\ninDegrees={'yes' if degrees else 'no'}\nendheader\n"
    path.write_text(head + "\t".join(names) + "\n" + "\n".join("\t".join(f"{v:.12g}" for v in r) for r in data) + "\n")
    return path


def test_mot_in_degrees_and_in_radians_read_the_same(tmp_path):
    cols = _cycle()
    deg = read_gait_data([write_mot(tmp_path / "d.mot", cols, True)], BW)
    rad = read_gait_data([write_mot(tmp_path / "r.sto", cols, False)], BW)
    for s in REQUIRED:
        np.testing.assert_allclose(deg.mean[s], cols[s][:N], atol=1e-10)
        np.testing.assert_allclose(rad.mean[s], cols[s][:N], atol=1e-10)
    assert deg.cycle_duration == pytest.approx(1.2) and deg.speed == pytest.approx(1.25)
    np.testing.assert_allclose(deg.percent, 100.0 * np.arange(N) / N)
    np.testing.assert_allclose(deg.mean["grf_y_r"], cols["grf_y_r"][:N] / BW)
    assert deg.signals == REQUIRED[:3] + ("grf_y_r",) + REQUIRED[3:]  # tracked order, GRF where given
    assert np.all(deg.sd["knee_r"] == DEFAULT_SD["angle"]) and np.all(deg.sd["grf_y_r"] == DEFAULT_SD["grf"])


def test_csv_with_map_sign_flip_sd_columns_and_given_cycle(tmp_path):
    cols = _cycle()
    cols["knee_r"] = -cols["knee_r"]  # a knee angle whose flexion is positive (Rajagopal 2015's)
    cols["hip_r_sd"] = np.full(N + 1, np.radians(3.0))  # 3 deg in the file
    labels = ["time", "pelvis_tx", "hip_flexion_r", "knee_angle_r", "ankle_r", "hip_l", "knee_l", "ankle_l", "grf_y_r", "hip_flexion_r_sd"]
    rows = np.column_stack([np.degrees(v) if k in REQUIRED or k.endswith("_sd") else v for k, v in cols.items()])
    csv = tmp_path / "walk.csv"
    csv.write_text(",".join(labels) + "\n" + "\n".join(",".join(f"{v:.12g}" for v in r) for r in rows) + "\n")
    toml = tmp_path / "map.toml"
    toml.write_text('[map]\npelvis_tx = "trunk_x"\nhip_flexion_r = "hip_r"\nknee_angle_r = "-knee_r"\n'
                    'hip_flexion_r_sd = "hip_r_sd"\n[data]\nangles = "deg"\ncycle_duration = 0.6\n')
    d = read_gait_data([csv], BW, toml)
    half = N // 2
    assert d.cycle_duration == 0.6 and len(d.percent) == half
    np.testing.assert_allclose(d.mean["knee_r"], -cols["knee_r"][:half], atol=1e-10)
    np.testing.assert_allclose(d.sd["hip_r"], np.radians(3.0))
    assert d.speed == pytest.approx(1.25)


@pytest.mark.parametrize(
    "change, words",
    [
        (lambda c: c.pop("knee_l"), "missing column(s) knee_l"),
        (lambda c: c["time"].__setitem__(7, c["time"][5]), "time is not increasing (data row 8: 0.15 s after 0.18 s)"),
        (lambda c: [c.__setitem__(k, v[:5]) for k, v in list(c.items())], "fewer than one gait cycle"),
        (lambda c: c.pop("trunk_x"), "no trunk_x column"),
    ],
)
def test_bad_data_names_the_problem(tmp_path, change, words):
    cols = _cycle()
    change(cols)
    with pytest.raises(GaitDataError) as exc:
        read_gait_data([write_mot(tmp_path / "bad.mot", cols, True)], BW)
    assert words in str(exc.value)


def test_cycle_longer_than_the_data_is_refused(tmp_path):
    with pytest.raises(GaitDataError, match="fewer than one gait cycle"):
        read_gait_data([write_mot(tmp_path / "d.mot", _cycle(), True)], BW, cycle_duration=1.5)
