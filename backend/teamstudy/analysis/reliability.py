"""Internal consistency of a questionnaire subscale: Cronbach's α (pingouin)."""

from __future__ import annotations

import math

import pandas as pd
import pingouin as pg

from teamstudy.analysis.errors import TooFewData
from teamstudy.analysis.result import TestResult

__all__ = ["cronbach_alpha"]


def cronbach_alpha(items: pd.DataFrame, *, analysis: str, measure: str) -> TestResult:
    """Cronbach's α of a subscale, with its 95% CI (pingouin's F-distribution interval, Feldt).

    Parameters
    ----------
    items : one row per answer sheet (a participant's sheet about one condition), one column per
        item, the scored (reverse-keyed) answers; incomplete sheets are dropped.

    Raises
    ------
    TooFewData : fewer than two items or fewer than three complete sheets.
    """
    clean = items.astype(float).dropna()
    if clean.shape[1] < 2 or len(clean) < 3:
        raise TooFewData(f"needs two or more items and three or more complete sheets "
                         f"({clean.shape[1]} items, {len(clean)} sheets)")
    alpha, ci = pg.cronbach_alpha(data=clean, ci=0.95)
    return TestResult(analysis, measure, "Cronbach's alpha", f"{clean.shape[1]} items", "alpha",
                      float(alpha), "", math.nan, "alpha", float(alpha), float(ci[0]), float(ci[1]),
                      len(clean))
