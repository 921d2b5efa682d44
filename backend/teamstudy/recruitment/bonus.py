"""A participant's bonus from the study's declarative rule (``recruitment.bonus``)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from decimal import ROUND_DOWN, Decimal

from teamstudy.recruitment.errors import RecruitmentError
from teamstudy.study.schema import Bonus

__all__ = ["UnknownMeasure", "bonus_amount", "measure_total"]

CENT = Decimal("0.01")


class UnknownMeasure(RecruitmentError, ValueError):
    """The bonus rule names a measure that no trial of the study records."""


def measure_total(rule: Bonus, trials: Sequence[tuple[bool, Mapping[str, float | None]]]) -> Decimal:
    """The rule's measure summed (or averaged) over the session's test trials (or all trials).

    A trial without a value (not played) counts as nothing in a sum and is left out of a mean;
    with no value at all the total is 0.
    """
    values = [Decimal(str(m[rule.measure])) for practice, m in trials
              if (rule.trials == "all" or not practice) and m.get(rule.measure) is not None]
    if not values:
        return Decimal(0)
    total = sum(values, Decimal(0))
    return total / len(values) if rule.aggregate == "mean" else total


def bonus_amount(rule: Bonus, trials: Sequence[tuple[bool, Mapping[str, float | None]]]) -> Decimal:
    """``base + per_unit x total``, held within ``[min, cap]``, rounded down to the cent.

    Parameters
    ----------
    rule
        The study's ``recruitment.bonus``.
    trials
        (practice, measures) of each of the session's trials.

    Returns
    -------
    Decimal
        The amount in the platform's currency (0 means no bonus).

    Raises
    ------
    UnknownMeasure
        When no trial has the measure at all (a typo in the study file), so that nobody is paid 0
        by mistake.
    """
    if trials and not any(rule.measure in m for _, m in trials):
        known = sorted({k for _, m in trials for k in m})
        raise UnknownMeasure(f"recruitment.bonus.measure {rule.measure!r} is not a measure of this "
                             f"study's trials (known: {', '.join(known)})")
    raw = Decimal(rule.base) + Decimal(rule.per_unit) * measure_total(rule, trials)
    held = min(max(raw, Decimal(rule.min)), Decimal(rule.cap))
    return held.quantize(CENT, rounding=ROUND_DOWN)
