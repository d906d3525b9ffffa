"""No absurd input is solved: every count a user gives has an upper bound, and a weight that
makes the objective vanish in floating point is refused, each with one line naming the field,
exit status 2, nothing written, before any work (issue 31)."""

import pytest

import optigait
from optigait import terms
from optigait.problem.costs import CostError
from optigait.tests.test_bad_input import no_solve, no_work, refused  # noqa: F401 (fixtures)


def _nothing_written(tmp_path, *kept: str) -> None:
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(kept)


@pytest.mark.parametrize(
    "argv, option",
    [
        (["predict", "--intervals", "1000000"], "--intervals"),
        (["predict", "--nodes", "2001"], "--nodes"),
        (["predict", "--refine-from", "1000000"], "--refine-from"),
        (["predict", "--max-iter", "10000000000"], "--max-iter"),
        (["track", "--intervals", "1000000"], "--intervals"),
        (["landscape", "--starts", "1000000000"], "--starts"),
        (["landscape", "--starts", "2", "--workers", "100000"], "--workers"),
        (["sweep", "--speeds", "1.0,1.1", "--workers", "100000"], "--workers"),
        (["sweep", "--speeds", "1.0,1.1", "--intervals", "1000000"], "--intervals"),
        (["study", "--workers", "100000"], "--workers"),
        (["study", "--workers", "0"], "--workers"),
    ],
)
def test_an_unbounded_count_is_refused_before_any_work(tmp_path, monkeypatch, capsys, no_work, no_solve, argv, option):
    monkeypatch.setenv("OPTIGAIT_CACHE", str(tmp_path / "cache"))
    line = refused(capsys, *argv, "--out", str(tmp_path / "out"))
    assert line.startswith(f"optigait {argv[0]}: error: {option}: ") and ("at most" in line or "in [" in line), line
    _nothing_written(tmp_path)


@pytest.mark.parametrize(
    "text, words",
    [
        ("starts = 1000000000\n", "--config: starts: at most 1000"),
        ("intervals = 1000000\n", "--config: intervals: must be a whole number of intervals in [5, 2000]"),
        ("max_iterations = 10000000000\n", "--config: max_iterations: must be a whole number of iterations in [1, 100000]"),
    ],
)
def test_a_study_file_with_an_unbounded_count_is_refused_before_any_work(tmp_path, capsys, no_work, text, words):
    cfg = tmp_path / "s.toml"
    cfg.write_text(text)
    line = refused(capsys, "study", "--config", str(cfg), "--out", str(tmp_path / "out"))
    assert words in line, line
    _nothing_written(tmp_path, "s.toml")


def test_the_counts_upper_bounds_are_in_the_help():
    from optigait.cli import build_parser

    text = build_parser()._subparsers._group_actions[0].choices["landscape"].format_help()
    assert "1 to 1000" in text and "1 to 128" in text and "5 to 2000" in " ".join(text.split())


WEIGHTED = 'name = "x"\n[[terms]]\ntype = "effort"\nweight = {a}\np = 2\n[[terms]]\ntype = "grf_rate"\nweight = {b}\n'


@pytest.mark.parametrize(
    "a, b, words",
    [
        ("1e-300", "1.0", "terms[0].weight: must be 0 or in [1e-100, 1e+100]"),
        ("1e200", "1.0", "terms[0].weight: must be 0 or in [1e-100, 1e+100]"),
        ("1.0", "1e-29", "terms[1].weight: 1e-29 is below 1e-28 times terms[0]'s 1"),
    ],
)
def test_a_cost_file_weight_that_vanishes_in_floating_point_is_refused(tmp_path, monkeypatch, capsys, no_solve, a, b, words):
    monkeypatch.setenv("OPTIGAIT_CACHE", str(tmp_path / "cache"))
    cost_file = tmp_path / "c.toml"
    cost_file.write_text(WEIGHTED.format(a=a, b=b))
    line = refused(capsys, "predict", "--cost-file", str(cost_file), "--out", str(tmp_path / "out"))
    assert line.startswith(f"optigait predict: error: --cost-file: {cost_file}: {words}"), line
    _nothing_written(tmp_path, "c.toml")


def test_a_lone_weight_of_1e_300_is_refused_in_python_and_in_a_study_file(tmp_path, capsys, no_work):
    with pytest.raises(CostError, match=r"^terms\[0\]\.weight: must be 0 or in \[1e-100"):
        optigait.Cost("tiny", (terms.Effort(2.0, weight=1e-300),))
    cfg = tmp_path / "s.toml"
    cfg.write_text('costs = ["J2", { name = "tiny", terms = [{ type = "effort", weight = 1e-300, p = 2 }] }]\n')
    line = refused(capsys, "study", "--config", str(cfg), "--out", str(tmp_path / "out"))
    assert "--config: costs[1].terms[0].weight: must be 0 or in [1e-100" in line, line
    _nothing_written(tmp_path, "s.toml")


def test_weights_inside_the_bounds_and_the_tracking_problems_zero_effort_are_accepted():
    optigait.Cost("wide", (terms.Effort(2.0, weight=1e6), terms.Accelerations(weight=1e-6)))
    optigait.Cost("tracking without effort", (terms.Tracking(), terms.Effort(2.0, weight=0.0)))
