"""The report's numbers against published reference values of textbook datasets, each fed through
our loader from an export folder shaped like ours (so the wiring of data to test is checked, not
the library against itself).

References (R 4.x, its datasets and its help pages' examples):
- PlantGrowth, ``anova(lm(weight ~ group))``: F(2, 27) = 4.846, p = 0.01591; ``TukeyHSD``:
  trt1-ctrl -0.371 (p 0.3908711), trt2-ctrl 0.494 (p 0.1979960), trt2-trt1 0.865 (p 0.0120064,
  95% CI 0.1737839 to 1.5562161).
- sleep, ``t.test(extra ~ group, paired = TRUE)``: t = -4.0621, df = 9, p = 0.002833, mean
  difference -1.58 (95% CI -2.4598858 to -0.7001142); unpaired (Welch): t = -1.8608,
  df = 17.776, p = 0.07939.
- ``?friedman.test``, RoundingTimes (Hollander & Wolfe 1973, p. 140): Friedman chi-squared =
  11.143, df = 2, p = 0.003805.
- ``?wilcox.test``, the depression scale (Hollander & Wolfe, p. 29): paired, V = 40, two-sided
  p = 0.03906 (the example's one-sided 0.01953, doubled); unpaired x, y (p. 69): W = 35,
  two-sided p = 0.2544 (one-sided 0.1272, doubled).
- ``?chisq.test``, Agresti (2007) p. 39, party by gender: X-squared = 30.07, df = 2,
  p = 2.954e-07.
Hand-computed:
- Cronbach's alpha of a 4-sheet, 3-item subscale: item variances 5/3, 4.75/3, 5/3, total
  variance 42.75/3, alpha = 3/2 (1 - 14.75/42.75) = 42/42.75 = 0.982456.
- A 3 x 3 repeated-measures ANOVA: SS conditions 38, subjects 14, error 10, so F(2, 4) = 7.6,
  p = (1 + 2 * 7.6 / 4) ** -2 = 0.043403, partial eta2 = 38 / 48.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from teamstudy.analysis.export_data import load_export
from teamstudy.analysis.plan import StudyAnalysis, analyse
from teamstudy.analysis.result import TestResult
from tests.unit.analysis.export_folder import between_trials, within_trials, write_export

pytestmark = [pytest.mark.filterwarnings("ignore::RuntimeWarning"),
              pytest.mark.filterwarnings("ignore:The inplace keyword")]  # pingouin under pandas 3.1

PLANT = {"ctrl": [4.17, 5.58, 5.18, 6.11, 4.50, 4.61, 5.17, 4.53, 5.33, 5.14],
         "trt1": [4.81, 4.17, 4.41, 3.59, 5.87, 3.83, 6.03, 4.89, 4.32, 4.69],
         "trt2": [6.31, 5.12, 5.54, 5.50, 5.37, 5.29, 4.92, 6.15, 5.80, 5.26]}
SLEEP_1 = [0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0]
SLEEP_2 = [1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4]
ROUNDING = [(5.40, 5.50, 5.55), (5.85, 5.70, 5.75), (5.20, 5.60, 5.50), (5.55, 5.50, 5.40), (5.90, 5.85, 5.70),
            (5.45, 5.55, 5.60), (5.40, 5.40, 5.35), (5.45, 5.50, 5.35), (5.25, 5.15, 5.00), (5.85, 5.80, 5.70),
            (5.25, 5.20, 5.10), (5.65, 5.55, 5.45), (5.60, 5.35, 5.45), (5.05, 5.00, 4.95), (5.50, 5.50, 5.40),
            (5.45, 5.55, 5.50), (5.55, 5.55, 5.35), (5.45, 5.50, 5.55), (5.50, 5.45, 5.25), (5.65, 5.60, 5.40),
            (5.70, 5.65, 5.55), (6.30, 6.30, 6.25)]
DEPRESSION_X = [1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30]
DEPRESSION_Y = [0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29]


def _one(folder: Path, **kwargs: bool) -> StudyAnalysis:
    (result,) = analyse(load_export(folder, **kwargs))
    return result


def _find(analysis: StudyAnalysis, table: str, test: str, comparison: str = "all",
          measure: str = "Path length") -> TestResult:
    rows = [r for t in analysis.tables if t.name == table for r in t.results
            if r.test == test and r.comparison == comparison and r.measure == measure]
    assert len(rows) == 1, [(r.test, r.comparison, r.measure) for t in analysis.tables for r in t.results]
    return rows[0]


def test_one_way_anova_and_tukey_of_plant_growth(tmp_path: Path) -> None:
    trials = between_trials(PLANT, "path_length")
    # A practice trial never counts, and an excluded session is dropped unless asked for.
    trials += [{"session_id": "ctrl-00", "condition": "ctrl", "trial_index": 0, "practice": 1, "path_length": 99.0},
               {"session_id": "ctrl-99", "condition": "ctrl", "trial_index": 1, "path_length": 40.0}]
    folder = write_export(tmp_path, design="between", conditions=["ctrl", "trt1", "trt2"], trials=trials,
                          excluded={"ctrl-99": "straight_lining"})
    analysis = _one(folder)
    aov = _find(analysis, "measures", "one-way ANOVA")
    assert (aov.statistic, aov.df, aov.p, aov.n) == (pytest.approx(4.846, abs=5e-4), "2, 27",
                                                     pytest.approx(0.01591, abs=5e-6), 30)
    assert aov.effect == pytest.approx(3.76634 / 14.25843, abs=1e-5)  # SS group / SS total (R's anova table)
    assert aov.ci_low < aov.effect < aov.ci_high
    for comparison, diff, p in (("trt1 - ctrl", -0.371, 0.3908711), ("trt2 - ctrl", 0.494, 0.1979960),
                                ("trt2 - trt1", 0.865, 0.0120064)):
        tukey = _find(analysis, "measures", "Tukey HSD", comparison)
        assert (tukey.statistic, tukey.p) == (pytest.approx(diff, abs=1e-9), pytest.approx(p, abs=1e-6))
    tukey = _find(analysis, "measures", "Tukey HSD", "trt2 - trt1")
    assert (tukey.ci_low, tukey.ci_high) == (pytest.approx(0.1737839, abs=1e-6), pytest.approx(1.5562161, abs=1e-6))
    assert load_export(folder).dropped == {"straight_lining": 1}
    sensitivity = _one(folder, include_excluded=True)
    assert _find(sensitivity, "measures", "one-way ANOVA").n == 31


def test_paired_t_of_sleep(tmp_path: Path) -> None:
    folder = write_export(tmp_path, design="within", conditions=["one", "two"],
                          trials=within_trials(list(zip(SLEEP_1, SLEEP_2)), ["one", "two"], "path_length"))
    t = _find(_one(folder), "measures", "paired t-test", "two - one")
    assert (t.statistic, t.df, t.p, t.n) == (pytest.approx(4.0621, abs=5e-5), "9", pytest.approx(0.002833, abs=5e-7), 10)


def test_welch_t_of_sleep_unpaired(tmp_path: Path) -> None:
    folder = write_export(tmp_path, design="between", conditions=["one", "two"],
                          trials=between_trials({"one": SLEEP_1, "two": SLEEP_2}, "path_length"))
    t = _find(_one(folder), "measures", "Welch t-test", "two - one")
    assert (t.statistic, float(t.df), t.p) == (pytest.approx(1.8608, abs=5e-5), pytest.approx(17.776, abs=5e-3),
                                               pytest.approx(0.07939, abs=5e-6))
    assert t.ci_low < t.effect < t.ci_high


def test_friedman_of_rounding_times(tmp_path: Path) -> None:
    conditions = ["round_out", "narrow_angle", "wide_angle"]
    folder = write_export(tmp_path, design="within", conditions=conditions,
                          trials=within_trials(ROUNDING, conditions, "path_length"))
    analysis = _one(folder)
    f = _find(analysis, "sensitivity", "Friedman")
    assert (f.statistic, f.df, f.p, f.n) == (pytest.approx(11.143, abs=5e-4), "2", pytest.approx(0.003805, abs=5e-7), 22)
    assert f.effect == pytest.approx(11.142857 / (22 * 2), abs=1e-6)  # Kendall's W
    assert f.ci_low <= f.effect <= f.ci_high
    # Three conditions within subjects: the main test is the repeated-measures ANOVA.
    assert _find(analysis, "measures", "repeated-measures ANOVA").df == "2, 42"


def test_wilcoxon_signed_rank_of_the_depression_scale(tmp_path: Path) -> None:
    folder = write_export(tmp_path, design="within", conditions=["y", "x"],
                          trials=within_trials(list(zip(DEPRESSION_Y, DEPRESSION_X)), ["y", "x"], "path_length"))
    w = _find(_one(folder), "sensitivity", "Wilcoxon signed-rank", "x - y")
    # scipy's statistic is min(V+, V-) = 45 - 40; R's V is V+ = 40.
    assert (w.statistic, w.p) == (5.0, pytest.approx(0.03906, abs=5e-6))
    assert w.effect == pytest.approx((40 - 5) / 45)  # matched-pairs rank-biserial


def test_mann_whitney_of_hollander_wolfe(tmp_path: Path) -> None:
    x = [0.80, 0.83, 1.89, 1.04, 1.45, 1.38, 1.91, 1.64, 0.73, 1.46]
    y = [1.15, 0.88, 0.90, 0.74, 1.21]
    folder = write_export(tmp_path, design="between", conditions=["y", "x"],
                          trials=between_trials({"y": y, "x": x}, "path_length"))
    u = _find(_one(folder), "sensitivity", "Mann-Whitney U", "x - y")
    assert (u.statistic, u.p, u.n) == (35.0, pytest.approx(0.2544, abs=5e-5), 15)
    assert u.effect == pytest.approx(2 * 35 / 50 - 1)


def test_chi_square_of_party_by_gender(tmp_path: Path) -> None:
    # Agresti's table transposed (chi2 is the same): party as the condition, gender as whether the
    # co-leader fetched more for the assistant than for the subject.
    counts = {"democrat": (762, 484), "independent": (327, 239), "republican": (468, 477)}
    trials = []
    for party, (female, male) in counts.items():
        for i in range(female + male):
            more = i < female
            trials.append({"session_id": f"{party}-{i}", "condition": party, "trial_index": 1,
                           "co_leader_fetches_assistant": 3 if more else 1, "co_leader_fetches_subject": 2})
    folder = write_export(tmp_path, design="between", conditions=list(counts), trials=trials, task="kitting-v1")
    chi = _find(_one(folder), "task", "chi-square", "3 x 2",
                measure="Trials in which the co-leader fetched more kits for the assistant than for the subject")
    assert (chi.statistic, chi.df, chi.p, chi.n) == (pytest.approx(30.07, abs=5e-3), "2",
                                                     pytest.approx(2.954e-07, rel=1e-3), 2757)
    assert chi.ci_low < chi.effect < chi.ci_high


def test_cronbach_alpha_of_a_hand_computed_subscale(tmp_path: Path) -> None:
    sheets = [(1, 2, 2), (2, 3, 3), (3, 3, 4), (4, 5, 5)]
    survey = [{"session_id": f"s{i}", "condition": "only", "row_type": "item", "item_id": f"mr{j + 1}",
               "subscale": "MR", "reverse": 0, "raw": v, "scored": v}
              for i, sheet in enumerate(sheets) for j, v in enumerate(sheet)]
    folder = write_export(tmp_path, design="between", conditions=["only"], trials=[], survey=survey)
    alpha = _find(_one(folder), "reliability", "Cronbach's alpha", "3 items", measure="MR")
    assert (alpha.statistic, alpha.n) == (pytest.approx(42 / 42.75, abs=1e-9), 4)


def test_repeated_measures_anova_hand_computed(tmp_path: Path) -> None:
    rows = [(2, 4, 6), (3, 5, 10), (4, 9, 8)]
    folder = write_export(tmp_path, design="within", conditions=["a", "b", "c"],
                          trials=within_trials(rows, ["a", "b", "c"], "path_length"))
    aov = _find(_one(folder), "measures", "repeated-measures ANOVA")
    assert (aov.statistic, aov.df, aov.p, aov.effect) == (pytest.approx(7.6), "2, 4", pytest.approx(1 / 4.8 ** 2),
                                                          pytest.approx(38 / 48))
