"""The command line: bad input, interruption, outputs of every command."""

import json
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest


def run(*args, cwd=None, env=None):
    e = dict(os.environ, OMP_NUM_THREADS="1", **(env or {}))
    return subprocess.run([sys.executable, "-m", "optigait", *args], capture_output=True, text=True, cwd=cwd, env=e)


@pytest.mark.parametrize(
    "args, option",
    [
        (["--cost", "J9"], "--cost"),
        (["--p", "0"], "--p"),
        (["--p", "-2", "--weighting", "unit"], "--p"),
        (["--weighting", "mass", "--p", "2"], "--weighting"),
        (["--speed", "0"], "--speed"),
        (["--speed", "-1"], "--speed"),
        (["--speed", "6"], "--speed"),
        (["--nodes", "4"], "--nodes"),
        (["--scheme", "rk4"], "--scheme"),
        (["--guess", "does/not/exist"], "result folder"),
    ],
)
def test_bad_input_is_one_clear_line_and_writes_nothing(tmp_path, args, option):
    out = tmp_path / "out"
    r = run("predict", *args, "--out", str(out), env={"OPTIGAIT_CACHE": str(tmp_path / "cache")})
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and option in lines[0] and "Traceback" not in r.stderr
    assert not out.exists() and not (tmp_path / "cache").exists()


def _copy(src: Path, dst: Path) -> Path:
    shutil.copytree(src, dst)
    return dst


def test_guess_from_another_model_or_corrupt_is_refused(tmp_path, solved):
    other = _copy(solved["track"], tmp_path / "other")
    meta = json.loads((other / "solution.json").read_text())
    meta["model"]["digest"] = "0123456789abcdef"
    (other / "solution.json").write_text(json.dumps(meta))
    corrupt = _copy(solved["track"], tmp_path / "corrupt")
    text = (corrupt / "trajectory.csv").read_text().splitlines()
    (corrupt / "trajectory.csv").write_text("\n".join(text[:10] + [text[10][:40]]) + "\n")
    for folder, words in ((other, "other model parameters"), (corrupt, "corrupt")):
        out = tmp_path / f"out-{folder.name}"
        r = run("predict", "--guess", str(folder), "--out", str(out))
        assert r.returncode == 2 and words in r.stderr and "Traceback" not in r.stderr
        assert not out.exists()


def test_ctrl_c_leaves_no_half_written_result(tmp_path, solved):
    out = tmp_path / "out"
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.Popen(
        [sys.executable, "-m", "optigait", "predict", "--guess", str(solved["track"]), "--out", str(out)],
        stderr=subprocess.PIPE, text=True, env=env,
    )
    seen = ""
    while "iteration    5" not in seen:
        ch = p.stderr.read(1)
        assert ch, f"solver ended before it could be interrupted: {seen[-300:]}"
        seen += ch
    p.send_signal(signal.SIGINT)
    p.stderr.read()
    assert p.wait(timeout=60) == 130
    assert not out.exists()
    assert not any(tmp_path.iterdir())  # no temporary folder left behind either


def test_predict_json_export_plot_animate_verify(tmp_path, solved):
    out = tmp_path / "J3"
    r = run("predict", "--cost", "J3", "--guess", str(solved["J2"]), "--out", str(out), "--json", "--quiet")
    assert r.returncode == 0, r.stderr
    meta = json.loads(r.stdout)
    assert meta["converged"] is True and meta["problem"]["costs"][0]["name"] == "J3"
    assert (out / "figures" / "angles_grf.png").is_file()

    r = run("export", str(out), "--mot")
    assert r.returncode == 0, r.stderr
    lines = (out / "kinematics.mot").read_text().splitlines()
    assert lines[0] == "optigait_kinematics" and "endheader" in lines
    header = lines[lines.index("endheader") + 1].split("\t")
    assert header[:4] == ["time", "trunk_x", "trunk_y", "trunk_angle"]
    assert len(lines) - lines.index("endheader") - 2 == 101  # full cycle, both ends
    grf = (out / "grf.mot").read_text()
    assert "ground_force_vy" in grf and "1_ground_force_vy" in grf

    r = run("verify", str(out))
    assert r.returncode == 0 and "consistent" in r.stdout
    assert json.loads((out / "verification.json").read_text())["consistent"] is True

    r = run("animate", str(out))
    assert r.returncode == 0 and (out / "stick_figure.gif").stat().st_size > 10_000
    r = run("plot", str(out))
    assert r.returncode == 0


def test_non_converged_solve_is_marked_everywhere(tmp_path, solved):
    out = tmp_path / "short"
    r = run("predict", "--cost", "J2", "--guess", str(solved["J2"]), "--out", str(out), "--quiet", "--json",
            "--tol", "1e-12", "--max-iter", "3")
    assert r.returncode == 1
    meta = json.loads(r.stdout)
    assert meta["converged"] is False and meta["status"] == "Maximum_Iterations_Exceeded"
    assert json.loads((out / "solution.json").read_text())["converged"] is False
    assert "NOT CONVERGED" in r.stderr


@pytest.mark.parametrize(
    "change, words",
    [
        (lambda c: c.pop("hip_r"), "missing column(s) hip_r"),
        (lambda c: c["time"].__setitem__(3, 0.0), "time is not increasing"),
        (lambda c: [c.__setitem__(k, v[:4]) for k, v in list(c.items())], "fewer than one gait cycle"),
    ],
)
def test_bad_tracking_data_is_one_line_before_any_solve(tmp_path, change, words):
    from optigait.problem.tests.test_data_files import _cycle, write_mot

    cols = _cycle()
    change(cols)
    data = write_mot(tmp_path / "walk.mot", cols, True)
    out = tmp_path / "out"
    r = run("track", "--data", str(data), "--out", str(out))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("optigait track: error: --data:") and words in lines[0]
    assert not out.exists()
