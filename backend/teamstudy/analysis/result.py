"""One statistical test's outcome, as every table of the report shows it."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

__all__ = ["TestResult"]


@dataclass(frozen=True)
class TestResult:
    """A test's statistic, degrees of freedom, p value and effect size with its 95% CI.

    ``df`` is the text of the degrees of freedom (``"2, 27"`` for an F test, ``"17.78"`` for
    Welch's t, empty for a rank test, which has none); ``p_adjusted`` is the Bonferroni or Tukey
    adjusted p of a pairwise comparison (NaN for an omnibus test).
    """

    __test__ = False  # a result, not a pytest test class

    analysis: str
    measure: str
    test: str
    comparison: str
    statistic_name: str
    statistic: float
    df: str
    p: float
    effect_name: str
    effect: float
    ci_low: float
    ci_high: float
    n: int
    p_adjusted: float = math.nan
    note: str = ""

    def row(self) -> dict[str, Any]:
        """The result as one row of a CSV table."""
        return asdict(self)
