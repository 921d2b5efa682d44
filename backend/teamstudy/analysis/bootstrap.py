"""Percentile-bootstrap confidence intervals for the effect sizes whose libraries give none (rank
tests' rank-biserial correlation, Kendall's W, Cramér's V), by scipy.stats.bootstrap.

Seeded, so the same data give the same report, run after run.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable

import numpy as np
from scipy import stats

__all__ = ["RESAMPLES", "SEED", "bootstrap_ci"]

#: Resamples per interval: enough for a stable 95% percentile interval, cheap on two cores.
RESAMPLES = 1000
SEED = 20261217


def bootstrap_ci(samples: tuple[np.ndarray, ...], statistic: Callable[..., float | np.ndarray], *,
                 paired: bool, vectorized: bool = False) -> tuple[float, float]:
    """The 95% percentile-bootstrap interval of ``statistic(*samples)``.

    Parameters
    ----------
    samples : the data, one array per sample (``paired``: resampled together, row by row)
    statistic : a function of the samples, returning one number
    paired : resample the samples' rows together (within subjects) or each sample on its own
    vectorized : ``statistic`` takes an ``axis`` keyword and works along it (much faster)

    Returns
    -------
    (low, high), NaN when the statistic is the same in every resample or undefined (all ties).
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            res = stats.bootstrap(samples, statistic, paired=paired, vectorized=vectorized,
                                  n_resamples=RESAMPLES, method="percentile", confidence_level=0.95,
                                  rng=np.random.default_rng(SEED))
        except (ValueError, ZeroDivisionError):
            return math.nan, math.nan
    low, high = float(res.confidence_interval.low), float(res.confidence_interval.high)
    return low, high
