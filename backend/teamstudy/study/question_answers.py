"""A participant's answer to a typed question (study/schema.py, ``questions:``), read and checked.

The server reads every answer itself, as text (a form field or an API answer), and either stores
it or refuses it with a message that names the question: a choice that is not one of its options,
a number off its bounds or not a number, a text over its length. The same reading serves the
questionnaire, the post-test sections and the comprehension quiz (whose answers are then marked,
``is_correct``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from decimal import Decimal, InvalidOperation

from teamstudy.study.schema import (
    MultipleChoiceQuestion, NumberQuestion, OpenQuestion, Question, QuizQuestion, SingleChoiceQuestion,
)

__all__ = ["AnswerRefused", "StoredAnswer", "is_correct", "read_answer"]

#: A number as a participant may type it: an optional sign, at most 13 digits, a decimal point
#: and at most 9 more (ASCII digits only: ``int()`` and ``Decimal`` also read other scripts').
NUMBER = re.compile(r"\s*([+-]?)([0-9]{1,13})(?:\.([0-9]{1,9}))?\s*", re.ASCII)
#: One value of a choice: a whole number (an option's value).
CHOICE = re.compile(r"\s*-?[0-9]{1,7}\s*", re.ASCII)


class AnswerRefused(ValueError):
    """An answer the question cannot take; its message is for the participant."""


@dataclass(frozen=True)
class StoredAnswer:
    """An answer as it is stored (a Response's ``value`` and ``text``)."""

    value: int | None
    text: str | None


def _quoted(text: str) -> str:
    return f"“{text}”"


def _choice(raw: str, question: SingleChoiceQuestion | MultipleChoiceQuestion) -> int:
    if CHOICE.fullmatch(raw) is None or int(raw) not in question.values():
        raise AnswerRefused(f"Please choose one of the answers listed for {_quoted(question.text)}.")
    return int(raw)


def _number(raw: str, question: NumberQuestion) -> Decimal:
    match = NUMBER.fullmatch(raw)
    if match is None:
        raise AnswerRefused(f"Please enter a number for {_quoted(question.text)} (digits only, with a "
                            "point for decimals, such as 2.5).")
    try:
        number = Decimal(match.group(0).strip())
    except InvalidOperation:  # pragma: no cover - the pattern admits only what Decimal reads
        raise AnswerRefused(f"Please enter a number for {_quoted(question.text)}.") from None
    if question.integer and number != number.to_integral_value():
        raise AnswerRefused(f"Please enter a whole number for {_quoted(question.text)}.")
    if not question.accepts(float(number)):
        raise AnswerRefused(f"Please enter a number {_bounds(question)} for {_quoted(question.text)}.")
    return number


def _plain(number: float) -> str:
    return format(Decimal(repr(number)).normalize(), "f") if number != int(number) else str(int(number))


def _bounds(question: NumberQuestion) -> str:
    low, high = question.min, question.max
    if low is not None and high is not None:
        return f"from {_plain(low)} to {_plain(high)}"
    if low is not None:
        return f"of at least {_plain(low)}"
    return f"of at most {_plain(high)}" if high is not None else ""


def read_answer(question: Question | QuizQuestion | OpenQuestion, raw: str) -> StoredAnswer:
    """The stored form of ``raw``, a non-blank answer to ``question``.

    Parameters
    ----------
    question
        A typed question (text, single or multiple choice, number), or an open question.
    raw
        The answer as sent: the text; a choice's value; a multiple choice's values joined by
        commas (a form's checkboxes are joined so); a number in plain decimal notation.

    Returns
    -------
    StoredAnswer
        text: the text as sent. Single choice: the value. Multiple choice: the chosen values in the
        options' order joined by commas, as text. Number: the number as ``value`` when the question
        is ``integer``, else its plain decimal form as text (``"2.5"``, ``"-3"``).

    Raises
    ------
    AnswerRefused
        A text over the question's ``max_length``; a value that is not one of the options (or one
        given twice); not a number, a fraction where a whole number is asked, or a number off the
        bounds. The message names the question.
    """
    if isinstance(question, OpenQuestion):  # a TextQuestion, or an open question
        limit = question.limit
        if len(raw) > limit:
            raise AnswerRefused(f"Your answer to {_quoted(question.text)} is {len(raw)} characters "
                                f"long; the most it may be is {limit}.")
        return StoredAnswer(None, raw)
    if isinstance(question, SingleChoiceQuestion):
        return StoredAnswer(_choice(raw, question), None)
    if isinstance(question, MultipleChoiceQuestion):
        chosen = [_choice(part, question) for part in raw.split(",")]
        if len(set(chosen)) != len(chosen):
            raise AnswerRefused(f"An answer to {_quoted(question.text)} was sent twice; please choose "
                                "each answer at most once.")
        return StoredAnswer(None, ",".join(str(v) for v in question.values() if v in chosen))
    number = _number(raw, question)
    if question.integer:
        return StoredAnswer(int(number), None)
    return StoredAnswer(None, format(number.normalize(), "f") if number else "0")


def is_correct(question: QuizQuestion, answer: StoredAnswer) -> bool:
    """Whether a quiz answer (as read_answer stores it) is the question's ``correct`` one: the
    same option; exactly the same set of options; the same number."""
    if isinstance(question, SingleChoiceQuestion):
        return answer.value == question.correct
    if isinstance(question, MultipleChoiceQuestion):
        chosen = {int(v) for v in (answer.text or "").split(",") if v}
        return chosen == set(question.correct or [])
    number = Decimal(answer.value) if answer.value is not None else Decimal(answer.text or "0")
    return question.correct is not None and number == Decimal(repr(question.correct))
