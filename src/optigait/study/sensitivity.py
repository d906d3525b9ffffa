"""A study over model variants: what the paper's findings depend on.

Each variant's folder holds an ordinary study (solves, summary, figures, report); this module
puts the kept solutions of all variants side by side: ``variants.csv`` (one row per variant
and cost), one figure (knee flexion and impact peak per cost, a line per variant) and the
top-level report.html with the section *What the finding depends on*.
"""

from __future__ import annotations

import html
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..atomic import write_text
from ..plots.save import save_figure
from . import html as html_parts
from . import report_text
from .config import StudyConfig
from .overview import overview_figure
from .report import build_report
from .summary import KNEE_FLEXION_THRESHOLD_DEG, PAPER_FLEXED, PAPER_STRAIGHT, kept, read_rows, table2, write_rows
from .tasks import VARIANTS, variant_folder

COLUMNS = (
    "variant", "cost", "kept_task", "converged_solves", "implausible_solves", "objective", "peak_stance_knee_flexion_deg", "knee_class",
    "paper_class", "agrees_with_paper", "kept_by_first_pass", "restarts_lowered_objective_pct", "impact_peak_grf_bw", "foot_angle_at_contact_deg", "contact_pattern",
    "contact_to_foot_flat_ms", "trunk_lean_mean_deg", "peak_vasti_activation", "peak_tibialis_ant_activation_at_contact",
)
IMPACT_LIMIT_BW = 1.5  # "a heel strike without a slap": the and Winter's range is 1.0-1.3 BW


def _paper_class(cost: str) -> str | None:
    return "flexed" if cost in PAPER_FLEXED else "straight" if cost in PAPER_STRAIGHT else None


def first_pass_choice(rows: list[dict]) -> dict[str, str]:
    """Per cost, the task that would be kept by IPOPT's first verdict alone (before the
    re-scaled restarts): the lowest first-pass objective among the converged solves."""
    out = {}
    for r in rows:
        if r["converged"] and r["plausible"] is True and r["first_pass_objective"] is not None:
            best = out.get(r["cost"])
            if best is None or r["first_pass_objective"] < best[1]:
                out[r["cost"]] = (r["task"], r["first_pass_objective"])
    return {c: t for c, (t, _) in out.items()}


def variant_rows(folder: Path, config: StudyConfig) -> tuple[list[dict], dict[str, float | None]]:
    """Rows of variants.csv, and r(knee flexion, peak Vasti) per variant."""
    out, corr = [], {}
    for name in config.variant_names:
        rows = read_rows(variant_folder(folder, config, name), config, name)
        best = kept(rows)
        before = first_pass_choice(rows)
        corr[name] = table2(rows)[1]
        for cost in config.costs:
            r = best.get(cost)
            n_ok = sum(1 for row in rows if row["cost"] == cost and row["converged"])
            n_bad = sum(1 for row in rows if row["cost"] == cost and row["converged"] and row["plausible"] is not True)
            knee = r["peak_stance_knee_flexion_deg"] if r else None
            ours = None if knee is None else "flexed" if knee >= KNEE_FLEXION_THRESHOLD_DEG else "straight"
            paper = _paper_class(cost)
            out.append({
                "variant": name,
                "cost": cost,
                "kept_task": r["task"] if r else None,
                "converged_solves": n_ok,
                "implausible_solves": n_bad,
                "objective": r["objective"] if r else None,
                "peak_stance_knee_flexion_deg": knee,
                "knee_class": ours,
                "paper_class": paper,
                "agrees_with_paper": None if ours is None or paper is None else ours == paper,
                "kept_by_first_pass": before.get(cost),
                "restarts_lowered_objective_pct": _lowered(rows, cost),
                **{k: (r[k] if r else None) for k in COLUMNS[COLUMNS.index("impact_peak_grf_bw"):]},
            })
    return out, corr


def _lowered(rows: list[dict], cost: str) -> float | None:
    """The largest fall of the objective from IPOPT's first verdict to the converged one, %."""
    falls = [100.0 * (r["first_pass_objective"] - r["objective"]) / r["first_pass_objective"]
             for r in rows if r["cost"] == cost and r["converged"] and r["first_pass_objective"]]
    return max(falls) if falls else None


def write_variants_csv(folder: Path, rows: list[dict]) -> Path:
    return write_rows(Path(folder) / "variants.csv", rows, COLUMNS)


def dependence_figure(rows: list[dict], costs: tuple[str, ...]) -> Figure:
    fig = Figure(figsize=(11, 4.5), layout="constrained")
    ax_knee, ax_impact = fig.subplots(1, 2, sharex=True)
    x = np.arange(len(costs))
    for name in dict.fromkeys(r["variant"] for r in rows):
        by_cost = {r["cost"]: r for r in rows if r["variant"] == name}
        for ax, key in ((ax_knee, "peak_stance_knee_flexion_deg"), (ax_impact, "impact_peak_grf_bw")):
            y = [by_cost[c][key] if by_cost.get(c) and by_cost[c][key] is not None else np.nan for c in costs]
            ax.plot(x, y, marker="o", label=name)
    ax_knee.axhline(KNEE_FLEXION_THRESHOLD_DEG, color="k", lw=0.8, ls="--")
    ax_knee.set_ylabel("stance knee flexion (deg)")
    ax_impact.axhline(IMPACT_LIMIT_BW, color="k", lw=0.8, ls="--")
    ax_impact.set_ylabel("impact peak of vertical GRF (BW)")
    for ax in (ax_knee, ax_impact):
        ax.set_xticks(x, costs)
        ax.grid(alpha=0.3)
    ax_impact.legend(fontsize=7, loc="best")
    fig.suptitle("What the finding depends on: kept solution per cost and model variant")
    return fig


def _verdicts(rows: list[dict], corr: dict[str, float | None], config: StudyConfig) -> list[str]:
    lines = []
    for name in config.variant_names:
        mine = [r for r in rows if r["variant"] == name]
        judged = [r for r in mine if r["agrees_with_paper"] is not None]
        agree = sum(bool(r["agrees_with_paper"]) for r in judged)
        soft = [r["cost"] for r in mine if r["cost"] in PAPER_FLEXED and r["impact_peak_grf_bw"] is not None
                and r["impact_peak_grf_bw"] < IMPACT_LIMIT_BW and r["contact_pattern"] == "heel-first"]
        r_text = "-" if corr.get(name) is None else f"{corr[name]:.2f}"
        switched = [r["cost"] for r in mine if r["kept_by_first_pass"] and r["kept_task"] and r["kept_by_first_pass"] != r["kept_task"]]
        lines.append(
            f"{name}: knee-flexion class agrees with the paper for {agree} of {len(judged)} costs; r(knee, Vasti) = {r_text}; "
            f"fatigue-like costs with a heel-first contact and an impact below {IMPACT_LIMIT_BW} BW: {', '.join(soft) or 'none'}; "
            f"the converged-objective rule changed the kept solve for: {', '.join(switched) or 'none'}."
        )
    return lines


def build_variant_report(folder: str | Path, config: StudyConfig, wall_time_s: float | None = None, command: str | None = None) -> Path:
    """Every variant's own report, variants.csv, the dependence figure and the top-level report."""
    from ..pipeline import versions

    folder = Path(folder)
    for name in config.variant_names:
        build_report(variant_folder(folder, config, name), config, command=command, variant=name)
    rows, corr = variant_rows(folder, config)
    write_variants_csv(folder, rows)
    fig = dependence_figure(rows, config.costs)
    figures = folder / "figures"
    figures.mkdir(exist_ok=True)
    png = save_figure(fig, figures / "variants_dependence", ("png", "svg"))["png"]
    cells = {(r["variant"], r["cost"]): (r if r["kept_task"] else None) for r in rows}
    grid = save_figure(overview_figure(cells, list(config.variant_names), list(config.costs)), figures / "overview", ("png", "svg"))["png"]
    overrides = [{"variant": v.name, "overrides": "; ".join(f"{o.path} = {o.text}" for o in v.overrides), "description": v.description}
                 for v in config.variants]
    links = "".join(
        f"<li><a href='{VARIANTS}/{html.escape(n)}/report.html'>{html.escape(n)}</a></li>" for n in config.variant_names
    )
    timing = f"<p>Study wall time {wall_time_s:.0f} s.</p>" if wall_time_s else ""
    caption = (
        "Stance knee flexion (left; dashed: the paper's 20 deg) and impact peak of the vertical GRF "
        f"(right, body weights; dashed: {IMPACT_LIMIT_BW} BW) of the kept solution of each cost, one line per variant."
    )
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'>"
        "<meta name='viewport' content='width=device-width, initial-scale=1'><title>optigait variant study</title>",
        f"<style>{html_parts.STYLE}</style></head><body>",
        "<h1>optigait: the paper's protocol over model variants</h1>",
        f"<p class='made'>{html.escape(report_text.made_with(versions(), command))}</p>",
        timing,
        html_parts.figure(grid.read_bytes(), report_text.CAPTIONS["overview"]),
        "<h2>Variants</h2>" + html_parts.table(overrides, report_text.OVERRIDE_COLUMNS) if overrides else "",
        "<h2>What the finding depends on</h2><ul>" + "".join(f"<li>{html.escape(l)}</li>" for l in _verdicts(rows, corr, config)) + "</ul>",
        html_parts.table(rows, report_text.VARIANT_COLUMNS),
        html_parts.figure(png.read_bytes(), caption),
        f"<h2>Each variant's own report</h2><ul>{links}</ul>",
        "</body></html>",
    ]
    return write_text(folder / "report.html", "\n".join(parts))
