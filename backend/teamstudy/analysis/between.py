"""Tests between independent groups (between-subjects conditions): one-way ANOVA with Tukey HSD,
Welch's t-test, Mann–Whitney U with Bonferroni, by pingouin, statsmodels and scipy.

Each function takes ``groups``, a mapping of condition to one value per participant, and returns
TestResult rows (the omnibus test first, then the pairwise comparisons).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from itertools import combinations

import numpy as np
import pandas as pd
import pingouin as pg
from scipy import stats
from statsmodels.stats.oneway import confint_effectsize_oneway

from teamstudy.analysis.bootstrap import bootstrap_ci
from teamstudy.analysis.errors import TooFewData
from teamstudy.analysis.result import TestResult

__all__ = ["mann_whitney", "one_way_anova", "welch_t"]


def _checked(groups: Mapping[str, np.ndarray], least: int) -> dict[str, np.ndarray]:
    clean = {name: np.asarray(v, dtype=float)[~np.isnan(np.asarray(v, dtype=float))]
             for name, v in groups.items()}
    if len(clean) < 2 or any(len(v) < least for v in clean.values()):
        sizes = ", ".join(f"{k}: {len(v)}" for k, v in clean.items())
        raise TooFewData(f"needs two or more groups of {least} or more values ({sizes})")
    return clean


def one_way_anova(groups: Mapping[str, np.ndarray], *, analysis: str, measure: str) -> list[TestResult]:
    """One-way ANOVA (pingouin) with η² and its 95% CI (statsmodels' noncentral-F interval), then
    Tukey HSD of every pair (scipy): the mean difference with its simultaneous 95% CI.

    Raises
    ------
    TooFewData : fewer than two groups, or a group of fewer than two values.
    """
    clean = _checked(groups, 2)
    long = pd.DataFrame([(k, x) for k, v in clean.items() for x in v], columns=["condition", "value"])
    aov = pg.anova(data=long, dv="value", between="condition", detailed=True)
    if "F" not in aov or not np.isfinite(aov.loc[0, "F"]):
        raise TooFewData("the values do not vary within the conditions (F is undefined)")
    f, df1, df2 = float(aov.loc[0, "F"]), int(aov.loc[0, "DF"]), int(aov.loc[1, "DF"])
    ci = confint_effectsize_oneway(f, (df1, df2), alpha=0.05).ci_eta ** 2  # ci_eta is the CI of eta, not eta2
    n = sum(len(v) for v in clean.values())
    rows = [TestResult(analysis, measure, "one-way ANOVA", "all", "F", f, f"{df1}, {df2}",
                       float(aov.loc[0, "p_unc"]), "eta2", float(aov.loc[0, "np2"]),
                       float(ci[0]), float(ci[1]), n)]
    names = list(clean)
    tukey = stats.tukey_hsd(*(clean[k] for k in names))
    interval = tukey.confidence_interval(confidence_level=0.95)
    for i, j in combinations(range(len(names)), 2):
        rows.append(TestResult(
            analysis, measure, "Tukey HSD", f"{names[j]} - {names[i]}", "mean difference",
            float(-tukey.statistic[i, j]), str(n - len(names)), float(tukey.pvalue[i, j]),
            "mean difference", float(-tukey.statistic[i, j]), float(-interval.high[i, j]),
            float(-interval.low[i, j]), len(clean[names[i]]) + len(clean[names[j]]),
            p_adjusted=float(tukey.pvalue[i, j])))
    return rows


def welch_t(groups: Mapping[str, np.ndarray], *, analysis: str, measure: str) -> list[TestResult]:
    """Welch's unpaired t-test of every pair of groups (pingouin, unequal variances), with Hedges'
    g and its 95% CI (pingouin.compute_esci); Bonferroni-adjusted when there are more than two.

    Raises
    ------
    TooFewData : fewer than two groups, or a group of fewer than two values.
    """
    clean = _checked(groups, 2)
    pairs = list(combinations(clean, 2))
    rows = []
    for a, b in pairs:
        x, y = clean[a], clean[b]
        res = pg.ttest(y, x, correction=True)
        g = float(pg.compute_effsize(y, x, eftype="hedges"))
        low, high = pg.compute_esci(stat=g, nx=len(y), ny=len(x), eftype="cohen", confidence=0.95,
                                    decimals=6)
        p = float(res["p_val"].iloc[0]) if "p_val" in res else float(res["p-val"].iloc[0])
        rows.append(TestResult(analysis, measure, "Welch t-test", f"{b} - {a}", "t",
                               float(res["T"].iloc[0]), f"{float(res['dof'].iloc[0]):.2f}", p,
                               "hedges_g", g, float(low), float(high), len(x) + len(y),
                               p_adjusted=min(1.0, p * len(pairs)) if len(pairs) > 1 else math.nan))
    return rows


def _rank_biserial(x: np.ndarray, y: np.ndarray, axis: int = -1) -> np.ndarray:
    # The rank-biserial correlation from scipy's U of x: +1 when every x exceeds every y.
    u = stats.mannwhitneyu(x, y, alternative="two-sided", axis=axis).statistic
    return 2 * u / (x.shape[axis] * y.shape[axis]) - 1


def _epsilon2(*groups: np.ndarray, axis: int = -1) -> np.ndarray:
    # ε² = H / (n - 1) (Tomczak & Tomczak 2014), an effect size on Kruskal–Wallis' H.
    return stats.kruskal(*groups, axis=axis).statistic / (sum(g.shape[axis] for g in groups) - 1)


def mann_whitney(groups: Mapping[str, np.ndarray], *, analysis: str, measure: str) -> list[TestResult]:
    """Two-sided Mann–Whitney U of every pair (scipy, with its tie correction), Bonferroni-adjusted
    over the pairs, with the rank-biserial correlation and its 95% bootstrap CI; a Kruskal–Wallis
    H first when there are three groups or more.

    Raises
    ------
    TooFewData : fewer than two groups, or an empty group.
    """
    clean = _checked(groups, 1)
    rows = []
    n = sum(len(v) for v in clean.values())
    if len(clean) > 2:
        h = stats.kruskal(*clean.values())
        low, high = bootstrap_ci(tuple(clean.values()), _epsilon2, paired=False, vectorized=True)
        rows.append(TestResult(analysis, measure, "Kruskal-Wallis", "all", "H", float(h.statistic),
                               str(len(clean) - 1), float(h.pvalue), "epsilon2", float(_epsilon2(*clean.values())),
                               low, high, n))
    pairs = list(combinations(clean, 2))
    for a, b in pairs:
        x, y = clean[b], clean[a]
        res = stats.mannwhitneyu(x, y, alternative="two-sided")
        low, high = bootstrap_ci((x, y), _rank_biserial, paired=False, vectorized=True)
        p = float(res.pvalue)
        rows.append(TestResult(analysis, measure, "Mann-Whitney U", f"{b} - {a}", "U",
                               float(res.statistic), "", p, "rank_biserial", float(_rank_biserial(x, y)),
                               low, high, len(x) + len(y), p_adjusted=min(1.0, p * len(pairs))))
    return rows
