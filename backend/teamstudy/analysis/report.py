"""The report of ``teamstudy analyze``: a self-contained HTML page (Jinja2; plots inline as SVG)
and the CSV tables behind it, written to one folder.

Files: ``report.html``; ``tests.csv`` (every test: statistic, df, p, adjusted p, effect size and
its 95% CI); ``descriptives.csv`` (mean, SD, SE, n per condition); ``paper_vs_ours.csv`` (the
paper's reported means beside ours, with where each is printed).
"""

from __future__ import annotations

import csv
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import jinja2
import pandas as pd
import yaml

from teamstudy.analysis import figures
from teamstudy.analysis.export_data import StudyData
from teamstudy.analysis.plan import Descriptive, StudyAnalysis, task_analysis
from teamstudy.analysis.result import TestResult

__all__ = ["PaperRow", "paper_rows", "write_report"]

PAPER_MEANS = Path(__file__).with_name("paper_means.yaml")
TEMPLATE = Path(__file__).with_name("report.html.j2")


@dataclass(frozen=True)
class PaperRow:
    """One of the paper's means beside ours (``ours_scaled``: ours divided by the study's
    ``time_scale`` when the paper's number is in real seconds)."""

    level: str
    group: str
    measure: str
    condition: str
    paper_mean: float
    paper_sd: float
    where: str
    ours_mean: float
    ours_sd: float
    ours_n: int
    ours_scaled: float


def paper_rows(analysis: StudyAnalysis) -> tuple[str, list[PaperRow]]:
    """The paper's name and its reported means for the study beside ours (empty for a study the
    data file does not know)."""
    entry = (yaml.safe_load(PAPER_MEANS.read_text(encoding="utf-8")) or {}).get(analysis.data.study_id)
    if not entry:
        return "", []
    scale = float(analysis.data.config["task"].get("params", {}).get("time_scale", 1.0) or 1.0)
    ours = {(d.group, d.measure, d.condition): d for d in analysis.descriptives}
    rows = []
    for r in entry["rows"]:
        if str(r.get("level", "")) != analysis.level:
            continue
        mine = ours.get((r["group"], r["measure"], r["condition"]))
        mean = mine.mean if mine else math.nan
        rows.append(PaperRow(analysis.level, r["group"], r["measure"], r["condition"], float(r["mean"]),
                             float(r.get("sd", math.nan)), r["where"], mean, mine.sd if mine else math.nan,
                             mine.n if mine else 0, mean / scale if r.get("time_scaled") else mean))
    return str(entry["paper"]), rows


def _fmt(value: Any, digits: int = 3, small: bool = False) -> str:
    """A number for the page: NaN as a dash; ``small`` (p values) in scientific notation below
    the digits shown."""
    if isinstance(value, float):
        if math.isnan(value):
            return "–"
        if small and value != 0 and abs(value) < 10 ** -digits:
            return f"{value:.1e}"
        return f"{value:.{digits}f}"
    return str(value)


def _labels(data: StudyData) -> dict[str, str]:
    # A condition's label on the page when it is short and has no placeholder; else its name.
    return {c: label if len(label) <= 24 and "{" not in label else c for c, label in data.condition_labels.items()}


def _plots(data: StudyData, analysis: StudyAnalysis) -> list[tuple[str, str]]:
    spec = task_analysis(data)
    labels = _labels(data)
    plots = []
    by_measure: dict[tuple[str, str], list[Descriptive]] = {}
    for d in analysis.descriptives:
        if d.group in ("measure", "subscale", "share"):
            by_measure.setdefault((d.group, d.measure), []).append(d)
    for (group, measure), rows in by_measure.items():
        plots.append((f"{measure}", figures.bars_with_se(measure, rows, labels)))
    steps = data.file("steps.csv") if (spec.paths or spec.meter) else pd.DataFrame()
    if not steps.empty:
        tests = data.trials[["session_id", "trial_index"]].assign(_test=1)
        steps = steps.merge(tests, on=["session_id", "trial_index"], how="inner")
    if spec.paths and not steps.empty:
        plots.append(("Paths (TASC Fig. 2 style)",
                      figures.grid_paths(steps, data.config["task"].get("params", {}), data.conditions, labels)))
    if spec.meter and not steps.empty:
        plots.append((f"{spec.meter_label} over time steps",
                      figures.meter_over_steps(steps, spec.meter, spec.meter_label, data.conditions, labels)))
    if spec.gantt:
        activities = data.file(spec.gantt.file)
        if not activities.empty and "practice" in activities:
            activities = activities[activities["practice"].fillna(0).astype(int) == 0]
        if not activities.empty:
            first = activities.iloc[0]
            trial = activities[(activities["session_id"] == first["session_id"])
                               & (activities["trial_index"] == first["trial_index"])]
            title = (f"One trial: {labels.get(str(first['condition']), first['condition'])}, session "
                     f"{str(first['session_id'])[:8]}, trial {first['trial_index']}")
            plots.append(("Gantt chart of one trial", figures.gantt(trial, spec.gantt, title)))
    items = data.survey[(data.survey["page"] == "questionnaire") & (data.survey["row_type"] == "item")
                        & data.survey["subscale"].notna()]
    if not items.empty:
        raw = pd.to_numeric(items["raw"], errors="coerce")
        points = int(data.config.get("questionnaire", {}).get("scale", {}).get("points", 0) or raw.max())
        plots.append(("Likert answers (diverging bars)",
                      figures.likert_diverging(items, data.conditions, labels, max(points, 2))))
    return plots


def _write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    with path.open("w", newline="", encoding="utf-8") as f:
        if not rows:
            f.write("")
            return
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def write_report(analyses: list[StudyAnalysis], out: Path) -> Path:
    """Write the report and its CSV tables into ``out`` (created); returns the HTML file's path."""
    out.mkdir(parents=True, exist_ok=True)
    data = analyses[0].data
    tests: list[dict[str, Any]] = []
    descriptives: list[dict[str, Any]] = []
    papers: list[dict[str, Any]] = []
    sections = []
    for analysis in analyses:
        paper, rows = paper_rows(analysis)
        for table in analysis.tables:
            tests.extend({"level": analysis.level, "table": table.name, **r.row()} for r in table.results)
        descriptives.extend({"level": analysis.level, **asdict(d)} for d in analysis.descriptives)
        papers.extend(asdict(r) for r in rows)
        sections.append({"level": analysis.level, "tables": analysis.tables, "paper": paper, "paper_rows": rows,
                         "plots": _plots(analysis.data, analysis) if analysis.descriptives else [], "n": len(analysis.data.participants)})
    _write_csv(out / "tests.csv", tests)
    _write_csv(out / "descriptives.csv", descriptives)
    _write_csv(out / "paper_vs_ours.csv", papers)
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATE.parent), autoescape=True)
    env.filters["fmt"] = _fmt
    html = env.get_template(TEMPLATE.name).render(
        data=data, sections=sections, labels=_labels(data), columns=TestResult.__dataclass_fields__)
    path = out / "report.html"
    path.write_text(html, encoding="utf-8")
    return path
