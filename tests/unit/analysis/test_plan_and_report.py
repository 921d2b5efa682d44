"""The analysis plan's choices (design and task declare the tests), the task's own comparisons,
and the report's files, on small hand-computed export folders."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy import stats

from teamstudy.analysis.export_data import load_export
from teamstudy.analysis.plan import analyse
from teamstudy.analysis.report import PAPER_MEANS, paper_rows, write_report
from teamstudy.core.settings import REPO_ROOT
from teamstudy.study.loader import load_studies
from teamstudy.tasks.registry import plugin
from tests.unit.analysis.export_folder import write_export

pytestmark = [pytest.mark.filterwarnings("ignore::RuntimeWarning"),
              pytest.mark.filterwarnings("ignore:The inplace keyword")]  # pingouin under pandas 3.1


def _tests(folder: Path) -> set[tuple[str, str, str]]:
    (analysis,) = analyse(load_export(folder))
    return {(t.name, r.test, r.measure) for t in analysis.tables for r in t.results}


def test_per_trial_measures_get_a_test_per_test_trial(tmp_path: Path) -> None:
    # Chaski: idle time per trial, Welch between two groups; the session mean as well.
    trials = [{"session_id": f"{c}{i}", "condition": c, "trial_index": k, "idle_s": v + k, "completion_s": 100 + v}
              for c, base in (("implicit", 1.0), ("explicit", 40.0)) for i in range(4) for k in (1, 2)
              for v in [base + 3 * i]]
    folder = write_export(tmp_path, design="between", conditions=["implicit", "explicit"], trials=trials,
                          task="assembly-v1")
    found = _tests(folder)
    for measure in ("Human idle time (s)", "Human idle time (s), test trial 1", "Human idle time (s), test trial 2"):
        assert ("measures", "Welch t-test", measure) in found
        assert ("sensitivity", "Mann-Whitney U", measure) in found
    (analysis,) = analyse(load_export(folder))
    first = next(d for d in analysis.descriptives
                 if d.measure == "Human idle time (s), test trial 1" and d.condition == "implicit")
    assert (first.mean, first.n) == (pytest.approx(1 + 1 + 4.5), 4)  # base + trial 1 + mean of 0, 3, 6, 9


def test_the_work_share_of_fig_8_is_a_percent_difference_tested_against_zero(tmp_path: Path) -> None:
    # Shares 0.55, 0.60, 0.65 against an autonomous 0.5: +10, +20, +30 %; mean 20, SD 10,
    # t = 20 / (10 / sqrt 3) = 3.4641 on 2 df, two-sided p = 1 - t / sqrt(t^2 + 2) = 0.074180.
    trials = [{"session_id": f"s{i}", "condition": c, "trial_index": j, "subject_share": share,
               "autonomous_share": 0.5}
              for i, share in enumerate((0.55, 0.60, 0.65))
              for j, (c, share) in enumerate((("manual", share), ("autonomous", 0.5)))]
    folder = write_export(tmp_path, design="within", conditions=["manual", "autonomous"], trials=trials,
                          task="kitting-v1")
    (analysis,) = analyse(load_export(folder))
    (row,) = [r for t in analysis.tables for r in t.results if r.test == "one-sample t-test"]
    t = 20 / (10 / math.sqrt(3))
    assert (row.comparison, row.statistic, row.df, row.p, row.effect) == (
        "manual vs 0", pytest.approx(t), "2", pytest.approx(1 - t / math.sqrt(t * t + 2)), pytest.approx(20.0))


def test_the_report_sets_the_papers_means_beside_ours(tmp_path: Path) -> None:
    trials = [{"session_id": f"s{i}", "condition": c, "trial_index": j, "exhaustion_pct": v}
              for i, pair in enumerate(((60.0, 50.0), (70.0, 56.0), (62.0, 59.0)))
              for j, (c, v) in enumerate(zip(("value", "effort"), pair))]
    folder = write_export(tmp_path / "export", design="within", conditions=["value", "effort"], trials=trials,
                          task="tower-v1", study="tasc-tower")
    analyses = analyse(load_export(folder))
    _, rows = paper_rows(analyses[0])
    exhaustion = {r.condition: r for r in rows if r.measure == "Exhaustion (%)"}
    assert (exhaustion["value"].paper_mean, exhaustion["value"].ours_mean) == (65.17, pytest.approx(64.0))
    assert (exhaustion["effort"].paper_mean, exhaustion["effort"].ours_mean) == (58.87, pytest.approx(55.0))
    assert exhaustion["effort"].where == "Table IV" and exhaustion["effort"].ours_n == 3
    html = write_report(analyses, tmp_path / "report")
    assert html.name == "report.html" and "Table IV" in html.read_text()
    with open(tmp_path / "report" / "tests.csv") as fh:
        (t,) = [r for r in csv.DictReader(fh) if r["test"] == "paired t-test"]
    # Differences -10, -14, -3: mean -9, SD sqrt(31), t = -9 / (sqrt(31) / sqrt(3)).
    assert float(t["statistic"]) == pytest.approx(-9 / (math.sqrt(31) / math.sqrt(3)))
    assert t["df"] == "2" and t["comparison"] == "effort - value"


def test_every_paper_mean_names_a_measure_the_study_reports() -> None:
    """A renamed measure, subscale or condition would leave the side-by-side table blank."""
    studies = dict(load_studies(REPO_ROOT / "studies"))
    entries = yaml.safe_load(PAPER_MEANS.read_text())
    assert set(entries) == set(studies)
    for study_id, entry in entries.items():
        study = studies[study_id]
        spec = plugin(study.task.type).analysis
        labels = {m.label for m in spec.measures} | {f"{m.label}, test trial {k}" for m in spec.measures
                                                     if m.per_trial for k in (1, 2)}
        subscales = {i.subscale for i in study.questionnaire.items if i.subscale}
        names = {"measure": labels, "subscale": subscales, "share": {s.label for s in spec.shares},
                 "count": {c.label for c in spec.counts}}
        for row in entry["rows"]:
            assert row["measure"] in names[row["group"]], (study_id, row)
            assert row["condition"] in {c.name for c in study.conditions}, (study_id, row)


def test_a_between_factor_gets_each_level_and_a_mixed_anova(tmp_path: Path) -> None:
    rows = {"s1": (1, 3), "s2": (3, 4), "s3": (2, 2.5), "s4": (2, 6), "s5": (4, 7), "s6": (3, 5)}
    levels = {s: ("robot" if i < 3 else "human") for i, s in enumerate(rows)}
    trials = [{"session_id": s, "condition": c, "trial_index": j, "assembly_s": v}
              for s, pair in rows.items() for j, (c, v) in enumerate(zip(("manual", "autonomous"), pair))]
    folder = write_export(tmp_path, design="within", conditions=["manual", "autonomous"], trials=trials,
                          task="kitting-v1", levels=levels)
    analyses = analyse(load_export(folder))
    assert [a.level for a in analyses] == ["robot", "human", "co_leader: all levels"]
    assert [len(a.data.participants) for a in analyses] == [3, 3, 6]
    mixed = {r.comparison: r for r in analyses[2].tables[0].results}
    # The sums of squares of a split-plot design, decomposed here by hand (numpy): the level
    # between subjects, the condition and the interaction within.
    y = np.array(list(rows.values()))  # sessions x conditions
    group = np.array([levels[s] == "robot" for s in rows])
    grand = y.mean()
    ss_level = sum(2 * 3 * (y[g].mean() - grand) ** 2 for g in (group, ~group))
    ss_subjects = 2 * sum(((y[g].mean(axis=1) - y[g].mean()) ** 2).sum() for g in (group, ~group))
    ss_condition = 6 * ((y.mean(axis=0) - grand) ** 2).sum()
    cells = np.array([y[g].mean(axis=0) for g in (group, ~group)])
    ss_cells = 3 * ((cells - grand) ** 2).sum()
    ss_interaction = ss_cells - ss_level - ss_condition
    ss_error = ((y - grand) ** 2).sum() - ss_level - ss_subjects - ss_condition - ss_interaction
    f_level = (ss_level / 1) / (ss_subjects / 4)
    f_condition = (ss_condition / 1) / (ss_error / 4)
    f_interaction = (ss_interaction / 1) / (ss_error / 4)
    assert (mixed["co_leader"].statistic, mixed["co_leader"].df) == (pytest.approx(f_level), "1, 4")
    assert mixed["condition"].statistic == pytest.approx(f_condition)
    assert mixed["co_leader x condition"].statistic == pytest.approx(f_interaction)
    assert mixed["condition"].p == pytest.approx(stats.f.sf(f_condition, 1, 4))


def test_a_folder_that_is_no_export_or_names_no_study_is_refused(tmp_path: Path) -> None:
    from teamstudy.analysis.errors import ExportFolderError

    with pytest.raises(ExportFolderError, match="not a teamstudy export folder"):
        load_export(tmp_path)
    trials = [{"session_id": "a", "condition": "one", "trial_index": 1, "path_length": 3}]
    write_export(tmp_path / "x", design="between", conditions=["one"], trials=trials, excluded={"a": "straight_lining"})
    with pytest.raises(ExportFolderError, match="all are excluded; see --include-excluded"):
        load_export(tmp_path / "x")
    with pytest.raises(ExportFolderError, match="no sessions of study 'other'"):
        load_export(tmp_path / "x", "other")
    assert len(load_export(tmp_path / "x", include_excluded=True).participants) == 1


def test_fig_9_pairs_get_a_2x2_chi_square_with_yates_and_bonferroni(tmp_path: Path) -> None:
    # Autonomous: 6 of 24 trials with more fetches for the assistant; manual 20 of 24 (the paper's
    # counts); semi 12 of 24. Autonomous against manual: expected 13 and 11 per row, |O - E| = 7,
    # Yates: 6.5^2 (2/13 + 2/11) = 42.25 * 48 / 143.
    more = {"autonomous": 6, "manual": 20, "semi": 12}
    trials = [{"session_id": f"{c}{i}", "condition": c, "trial_index": 1,
               "co_leader_fetches_assistant": 2 if i < k else 0, "co_leader_fetches_subject": 1}
              for c, k in more.items() for i in range(24)]
    folder = write_export(tmp_path, design="within", conditions=["manual", "semi", "autonomous"], trials=trials,
                          task="kitting-v1")
    (analysis,) = analyse(load_export(folder))
    rows = {r.comparison: r for t in analysis.tables for r in t.results if r.test == "chi-square"}
    pair = rows["autonomous vs manual"]
    assert (pair.statistic, pair.df, pair.n) == (pytest.approx(42.25 * 48 / 143), "1", 48)
    assert pair.p_adjusted == pytest.approx(3 * stats.chi2.sf(42.25 * 48 / 143, 1))
    assert rows["3 x 2"].df == "2"
