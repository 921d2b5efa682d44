"""A χ² test of independence of a contingency table (scipy), with Cramér's V."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pandas as pd
from scipy import stats
from scipy.stats.contingency import association

from teamstudy.analysis.bootstrap import bootstrap_ci
from teamstudy.analysis.errors import TooFewData
from teamstudy.analysis.result import TestResult

__all__ = ["chi_square"]


def _cramer_of_codes(shape: tuple[int, int]) -> Callable[[np.ndarray, np.ndarray], float]:
    # Cramér's V of integer-coded observations (fast enough for thousands of resamples).
    def cramer(r: np.ndarray, c: np.ndarray) -> float:
        table = np.bincount(r * shape[1] + c, minlength=shape[0] * shape[1]).reshape(shape)
        table = table[table.sum(axis=1) > 0][:, table.sum(axis=0) > 0]
        if min(table.shape) < 2:
            # A resample with a single row or column shows no association (V = 0); NaN would
            # void the whole interval of a small table.
            return 0.0
        return float(association(table, method="cramer"))
    return cramer


def chi_square(rows: np.ndarray, cols: np.ndarray, *, analysis: str, measure: str) -> TestResult:
    """Pearson's χ² of the table of ``rows`` by ``cols`` (one entry per observation), with Yates'
    continuity correction on a 2×2 table (as R's chisq.test), and Cramér's V with its 95%
    bootstrap CI (observations resampled).

    Raises
    ------
    TooFewData : a table with fewer than two rows or two columns.
    """
    rows, cols = np.asarray(rows), np.asarray(cols)
    table = pd.crosstab(rows, cols)
    if min(table.shape) < 2:
        raise TooFewData(f"needs a table of two or more rows and columns ({table.shape[0]}x{table.shape[1]})")
    res = stats.chi2_contingency(table.to_numpy(), correction=True)
    codes_r, codes_c = pd.factorize(rows)[0], pd.factorize(cols)[0]
    cramer = _cramer_of_codes((int(codes_r.max()) + 1, int(codes_c.max()) + 1))
    low, high = bootstrap_ci((codes_r, codes_c), cramer, paired=True)
    return TestResult(analysis, measure, "chi-square", " x ".join(map(str, table.shape)), "chi2",
                      float(res.statistic), str(int(res.dof)), float(res.pvalue), "cramer_v",
                      cramer(codes_r, codes_c), low, high, int(table.to_numpy().sum()))
