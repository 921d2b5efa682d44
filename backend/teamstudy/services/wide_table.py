"""``wide.csv``: one row per participant and condition, every measure and subscale a column.

The analysis-ready shape of the data (what a repeated-measures ANOVA, a paired t-test or a
spreadsheet pivot wants): the trial measures of trials.csv as the mean over the condition's test
trials (practice trials left out), the condition's subscale scores from survey.csv, the post-test
sections' subscale scores and the participant's answers about themselves and their preference,
repeated on each of their rows. Built from what export.py has already computed for the long
files, so that the two shapes cannot disagree.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

__all__ = [
    "PARTICIPANT_TAIL", "WIDE_LEAD", "WideSession", "mean_of_trials", "post_test_column",
    "subscale_column", "wide_columns", "wide_rows",
]

#: The leading columns of wide.csv.
WIDE_LEAD = ["participant_id", "session_id", "study", "cell", "level", "condition", "position",
             "simulated", "excluded", "test_trials"]
#: The participant's own answers, at the end of each of their rows.
PARTICIPANT_TAIL = ["age", "gender", "gender_label", "preferred_condition", "prefers_this"]


def subscale_column(subscale: str) -> str:
    """The column of a questionnaire subscale's score (``subscale_MR``)."""
    return f"subscale_{subscale}"


def post_test_column(section: str, subscale: str) -> str:
    """The column of a post-test section's subscale score (``post_test_overall_preference_q``)."""
    return f"post_test_{section}_{subscale}"


@dataclass
class WideSession:
    """What one session contributes to wide.csv: its lead values (participant, study, cell,
    level, simulated, excluded), its condition order, the trial measures of each condition's
    test trials, its subscale means per condition and per post-test section, and its own
    answers (PARTICIPANT_TAIL without prefers_this)."""

    lead: dict[str, Any]
    order: list[str]
    trials: dict[str, list[Mapping[str, Any]]] = field(default_factory=dict)
    subscales: dict[tuple[str, str], float] = field(default_factory=dict)
    post_test: dict[tuple[str, str], float] = field(default_factory=dict)
    answers: dict[str, Any] = field(default_factory=dict)


def wide_columns(measures: Sequence[str], subscales: Sequence[str],
                 post_test: Sequence[tuple[str, str]]) -> list[str]:
    """wide.csv's header: WIDE_LEAD, the measures, ``subscale_<name>`` per subscale,
    ``post_test_<section>_<subscale>`` per post-test subscale, then PARTICIPANT_TAIL."""
    return [*WIDE_LEAD, *measures, *(subscale_column(s) for s in subscales),
            *(post_test_column(sec, s) for sec, s in post_test), *PARTICIPANT_TAIL]


def mean_of_trials(rows: Sequence[Mapping[str, Any]], column: str) -> Any:
    """A measure over a condition's test trials: the mean of its numbers (blank cells left out;
    blank when there are none); for a text column (kitting's ``authority``) the value when every
    trial that has one has the same, blank otherwise.

    Parameters
    ----------
    rows : the test trials, as {column: value} with "" for a blank cell.
    column : the measure.

    Returns
    -------
    A float, a text or "".
    """
    values = [r.get(column, "") for r in rows]
    values = [v for v in values if v != "" and v is not None]
    if not values:
        return ""
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return sum(values) / len(values)
    texts = {str(v) for v in values}
    return texts.pop() if len(texts) == 1 else ""


def wide_rows(sessions: Sequence[WideSession], measures: Sequence[str], subscales: Sequence[str],
              post_test: Sequence[tuple[str, str]]) -> list[list[Any]]:
    """The rows of wide.csv, in the order of ``sessions`` and, within one, of its condition order.

    Parameters
    ----------
    sessions : each session's contribution (WideSession).
    measures, subscales, post_test : the measure, subscale and post-test columns (wide_columns).

    Returns
    -------
    One list of values per participant and condition, in wide_columns' order; "" for a blank.
    """
    out: list[list[Any]] = []
    for s in sessions:
        preferred = s.answers.get("preferred_condition", "")
        for position, condition in enumerate(s.order, start=1):
            trials = s.trials.get(condition, [])
            lead = {**s.lead, "condition": condition, "position": position, "test_trials": len(trials)}
            row = [lead.get(c, "") for c in WIDE_LEAD]
            row += [mean_of_trials(trials, m) for m in measures]
            row += [s.subscales.get((condition, name), "") for name in subscales]
            row += [s.post_test.get(key, "") for key in post_test]
            prefers = "" if not preferred else int(preferred == condition)
            row += [s.answers.get(c, "") for c in PARTICIPANT_TAIL[:-1]] + [prefers]
            out.append(row)
    return out
