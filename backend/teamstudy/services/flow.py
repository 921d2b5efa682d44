"""The participant's page sequence: consent, instructions, trials, questionnaires, post-test
sections, post-study, demographics, completion. The server holds the position; a page is submitted with its index, so a
stale or repeated submission cannot skip ahead or go back.
"""

from __future__ import annotations

import re
from collections.abc import Collection
from typing import Any

from sqlalchemy.orm import Session

from teamstudy.core.text_fields import ANSWERS_MAX, FREE_TEXT_MAX, ITEM_ID_MAX, TextRefused, check_text
from teamstudy.db.models import Response, StudySession
from teamstudy.core.clock import utcnow
from teamstudy.services.errors import InvalidRequest
from teamstudy.services.quiz import record_attempt
from teamstudy.study.page_plan import likert_form
from teamstudy.study.question_answers import AnswerRefused, read_answer
from teamstudy.study.schema import OpenQuestion, StudyConfig
from teamstudy.study.teammates import preference_choices

__all__ = ["AGE_MESSAGE", "advance", "current_page", "record_answers", "refused", "typed_rows", "unanswered"]

Row = tuple[str, int | None, str | None]


def current_page(session: StudySession) -> dict[str, Any]:
    return session.pages[session.page_index]


def advance(session: StudySession) -> None:
    """Move to the next page; reaching the completion page completes the session."""
    session.page_index = min(session.page_index + 1, len(session.pages) - 1)
    if current_page(session)["kind"] == "complete":
        session.status = "completed"
        session.finished_at = utcnow()


class _NotAWholeNumber(ValueError):
    pass


WHOLE_NUMBER = re.compile(r"\s*-?[0-9]{1,9}\s*", re.ASCII)


def _int_in(raw: str, low: int, high: int) -> int:
    """``raw`` as a whole number from ``low`` to ``high``; _NotAWholeNumber otherwise."""
    # ASCII digits only (int() also reads "٣٠" and "１"), at most 9 of them (int() refuses over
    # 4,300 digits with a ValueError), one optional minus sign.
    if WHOLE_NUMBER.fullmatch(raw) is None:
        raise _NotAWholeNumber(raw)
    value = int(raw)
    if not low <= value <= high:
        raise _NotAWholeNumber(raw)
    return value


# How the error names an answer to the participant.
ANSWER_NAMES = {"why": "explaining your choice", "gender_text": "in the self-description"}
AGE_RANGE = (18, 120)
# The fields each fixed form page asks (the questionnaire's are its items and open questions);
# any other is refused, as on the questionnaire, so that the API and the forms store only what
# was asked.
PAGE_FIELDS = {
    "consent": {"agree"}, "post_study": {"choice", "why"}, "demographics": {"age", "gender", "gender_text"},
    "instructions": set(), "practice_over": set(), "new_teammate": set(),
}
AGE_MESSAGE = f"Please enter your age as a number from {AGE_RANGE[0]} to {AGE_RANGE[1]}."


def _check_sizes(answers: dict[str, str], names: dict[str, str]) -> None:
    """Every answer within the declared limits (core.text_fields), the same for the API and the
    forms: too long, or a control character, is refused whole, never cut. ``names`` says how the
    error names an answer (ANSWER_NAMES, and a questionnaire's open questions by their text)."""
    if len(answers) > ANSWERS_MAX:
        raise InvalidRequest(f"{len(answers)} answers on one page; the most allowed is {ANSWERS_MAX}")
    try:
        for key, value in answers.items():
            check_text(key, max_length=ITEM_ID_MAX, what="an answer's name")
            check_text(value, max_length=FREE_TEXT_MAX, multiline=True,
                       what=f"Your answer {names.get(key, repr(key))}")
    except TextRefused as exc:
        raise InvalidRequest(str(exc)) from None


def _open_questions(config: StudyConfig, page: dict[str, Any]) -> list[Any]:
    """The questions other than statements a page asks (a questionnaire's or a post-test
    section's typed questions and open questions; the quiz's; none on any other page): their
    answers are blank when nothing but white space."""
    q = likert_form(config, page)
    if q is not None:
        return [*q.questions, *q.open_questions]
    if page["kind"] == "quiz" and config.quiz is not None:
        return list(config.quiz.questions)
    return []


def _given(answers: dict[str, str], open_ids: Collection[str] = ()) -> dict[str, str]:
    """The answers that are not blank. An open question's answer of nothing but white space (a
    textarea with only line breaks, say) is blank too: it says nothing, and a required question
    must not be passed with it."""
    return {k: v for k, v in answers.items()
            if v not in (None, "") and not (k in open_ids and not v.strip())}


def unanswered(config: StudyConfig, page: dict[str, Any], answers: dict[str, str]) -> list[str]:
    """The required questions of a page left blank in ``answers`` (item ids, then open question
    ids; ``choice``, ``age``, ``gender``), in the page's order: what the server refuses and the
    page marks."""
    kind = page["kind"]
    q = likert_form(config, page)
    if q is not None:
        given = _given(answers, {o.id for o in _open_questions(config, page)})
        return ([i.id for i in q.items if q.is_required(i) and i.id not in given]
                + [x.id for x in q.questions if x.required and x.id not in given]
                + [o.id for o in q.open_questions if o.required and o.id not in given])
    if kind == "quiz" and config.quiz is not None:  # every quiz question is answered
        given = _given(answers, {x.id for x in config.quiz.questions})
        return [x.id for x in config.quiz.questions if x.id not in given]
    given = _given(answers)
    if kind == "post_study" and config.post_study is not None and config.post_study.required:
        return [] if "choice" in given else ["choice"]
    if kind == "demographics" and config.demographics is not None and config.demographics.required:
        wanted = (["age"] if config.demographics.ask_age else []) + ["gender"]
        return [k for k in wanted if k not in given]
    return []


def refused(config: StudyConfig, page: dict[str, Any], answers: dict[str, str]) -> list[str]:
    """The ids of a page's typed (and open) questions whose answer in ``answers`` the server
    would refuse (an unknown option, a number off its bounds, a text too long): what the page
    marks beside each after a refused submission."""
    asked = _open_questions(config, page)
    given = _given(answers, {x.id for x in asked})
    bad: list[str] = []
    for question in asked:
        if question.id in given:
            try:
                read_answer(question, given[question.id].replace("\r\n", "\n"))
            except AnswerRefused:
                bad.append(question.id)
    return bad


def _quoted(texts: list[str]) -> str:
    return ", ".join(f"“{t}”" for t in texts)


def _questionnaire_rows(config: StudyConfig, page: dict[str, Any], given: dict[str, str]) -> list[Row]:
    """The rows of a questionnaire or post-test page: its statements (on its scale), then its
    open questions; an id the page does not ask, or a point off the scale, is refused whole."""
    q = likert_form(config, page)
    if q is None:  # a stored post-test page whose section the configuration lacks: nothing to store
        raise InvalidRequest("This page asks no questions.")
    known = {i.id for i in q.items} | {o.id for o in q.open_questions} | {x.id for x in q.questions}
    unknown = sorted(set(given) - known)
    if unknown:
        what = "statements or questions" if q.open_questions or q.questions else "statements"
        raise InvalidRequest(f"This page has no {what} called {', '.join(unknown)}.")
    rows: list[Row] = []
    off_scale: list[str] = []
    for item in q.items:
        if item.id in given:
            try:
                rows.append((item.id, _int_in(given[item.id], 1, q.scale.points), None))
            except _NotAWholeNumber:
                off_scale.append(item.text)
    problems = [f"Please choose one of the {q.scale.points} points of the scale for "
                f"{_quoted(off_scale)}."] if off_scale else []
    typed, refused = typed_rows([*q.questions, *q.open_questions], given)
    if problems or refused:
        raise InvalidRequest(" ".join(problems + refused))
    missing = unanswered(config, page, given)
    if missing:
        texts = [i.text for i in q.items if i.id in missing]
        questions = [x.text for x in [*q.questions, *q.open_questions] if x.id in missing]
        if len(texts) + len(questions) == 1:
            what = "statement" if texts else "question"
            raise InvalidRequest(f"Please answer this {what} before you continue: {_quoted(texts + questions)}")
        what = ("statement and question" if texts and questions else "statement" if texts else "question")
        raise InvalidRequest(f"Please answer every {what} before you continue. Not answered yet "
                             f"({len(texts) + len(questions)}): {_quoted(texts + questions)}")
    # Free text, stored as the participant sent it (CR LF as LF: see record_answers); typed
    # answers as read_answer stores them, in the page's order.
    return rows + typed


def typed_rows(questions: list[Any], given: dict[str, str]) -> tuple[list[Row], list[str]]:
    """(rows, problems) of the answers in ``given`` to ``questions`` (typed or open questions):
    each non-blank answer read by study.question_answers.read_answer, in the questions' order;
    a refused answer's message in ``problems`` (the page is then refused whole)."""
    rows: list[Row] = []
    problems: list[str] = []
    for question in questions:
        if question.id in given:
            try:
                stored = read_answer(question, given[question.id])
            except AnswerRefused as exc:
                problems.append(str(exc))
                continue
            rows.append((question.id, stored.value, stored.text))
    return rows, problems


def _post_study_rows(config: StudyConfig, page: dict[str, Any], given: dict[str, str],
                     order: list[str]) -> list[Row]:
    choices = preference_choices(config, order)
    rows: list[Row] = []
    if "choice" in given:
        try:
            rows.append(("choice", _int_in(given["choice"], 1, len(choices)), None))
        except _NotAWholeNumber:
            raise InvalidRequest("Please choose one of the answers listed.") from None
    elif unanswered(config, page, given):
        raise InvalidRequest(f"Please choose one answer ({_choice_list(choices)}) before you continue.")
    if "why" in given:
        rows.append(("why", None, given["why"]))
    return rows


def _choice_list(choices: list[str]) -> str:
    return ", ".join(choices[:-1]) + " or " + choices[-1] if len(choices) > 1 else choices[0]


def _demographics_rows(config: StudyConfig, page: dict[str, Any], given: dict[str, str]) -> list[Row]:
    d = config.demographics
    assert d is not None
    rows: list[Row] = []
    problems: list[str] = []
    missing = unanswered(config, page, given)
    if "age" in given:
        try:
            rows.append(("age", _int_in(given["age"], *AGE_RANGE), None))
        except _NotAWholeNumber:
            problems.append(AGE_MESSAGE)
    elif "age" in missing:
        problems.append(AGE_MESSAGE)
    if "gender" in given:
        try:
            rows.append(("gender", _int_in(given["gender"], 1, len(d.genders)), None))
        except _NotAWholeNumber:
            problems.append("Please choose one of the answers listed for gender.")
    elif "gender" in missing:
        problems.append("Please choose an answer for gender (“Prefer not to answer” is one of them).")
    if problems:
        raise InvalidRequest(" ".join(problems))
    if "gender_text" in given:
        rows.append(("gender_text", None, given["gender_text"]))
    return rows


def _answers_for(config: StudyConfig, page: dict[str, Any], answers: dict[str, str],
                 order: list[str]) -> list[Row]:
    """(item id, value, text) rows for a page's answers. Required questions left blank are refused
    (InvalidRequest naming them), and so is an answer off its scale; optional ones left blank are
    simply absent (an incomplete questionnaire is then an exclusion rule, applied at export)."""
    kind = page["kind"]
    asked = _open_questions(config, page)
    _check_sizes(answers, ANSWER_NAMES | {o.id: f"to “{o.text}”" for o in asked})
    given = _given(answers, {o.id for o in asked})
    if kind in PAGE_FIELDS:
        unknown = sorted(set(given) - PAGE_FIELDS[kind])
        if unknown:
            raise InvalidRequest(f"This page asks no question called {', '.join(unknown)}.")
    if kind == "consent":
        if given.get("agree") != "yes":
            raise InvalidRequest("To take part, please press the button that says you agree; to "
                                 "leave, simply close the page.")
        return [("agree", 1, None)]
    if kind in ("questionnaire", "post_test"):
        return _questionnaire_rows(config, page, given)
    if kind == "post_study":
        assert config.post_study is not None
        return _post_study_rows(config, page, given, order)
    if kind == "demographics":
        return _demographics_rows(config, page, given)
    if kind == "quiz":
        return _quiz_rows(config, page, given)
    return []


def _quiz_rows(config: StudyConfig, page: dict[str, Any], given: dict[str, str]) -> list[Row]:
    """The rows of a quiz attempt: every question answered with one of its options (or a number
    in its bounds); an unknown id, an answer the question cannot take or a blank is refused (422)
    and is not an attempt."""
    quiz = config.quiz
    if quiz is None:  # a stored quiz page whose configuration has none: nothing to mark
        raise InvalidRequest("This page asks no questions.")
    unknown = sorted(set(given) - {x.id for x in quiz.questions})
    if unknown:
        raise InvalidRequest(f"This page has no questions called {', '.join(unknown)}.")
    rows, refused = typed_rows(list(quiz.questions), given)
    if refused:
        raise InvalidRequest(" ".join(refused))
    missing = [x.text for x in quiz.questions if x.id in unanswered(config, page, given)]
    if missing:
        raise InvalidRequest(f"Please answer every question before you continue. Not answered yet "
                             f"({len(missing)}): {_quoted(missing)}")
    return rows


def record_answers(
    db: Session, session: StudySession, config: StudyConfig, page_index: int, answers: dict[str, str],
    conflict: Any,
) -> None:
    """Store a submitted page and move on. Raises Conflict for a page that is not the current one
    (or a trials page, which only its trials advance) and InvalidRequest for bad answers."""
    if session.status != "active":
        raise conflict("this session is over")
    if page_index != session.page_index:
        raise conflict(f"this is page {session.page_index}, not page {page_index}")
    page = current_page(session)
    if page["kind"] in ("trials", "complete"):
        raise conflict("this page is finished by its task, not by a form")
    # A browser sends a textarea's line breaks as CR LF but counts them (for maxlength) as one
    # character: store and count them as LF, so that what the page allowed is allowed.
    answers = {k: v.replace("\r\n", "\n") for k, v in answers.items()}
    rows = _answers_for(config, page, answers, list(session.condition_order))
    if page["kind"] == "quiz":
        assert config.quiz is not None  # _quiz_rows refused the page otherwise
        outcome = record_attempt(db, session, config.quiz, {k: v if v is not None else t for k, v, t in rows})
        if outcome == "passed":
            advance(session)
        elif outcome == "screened_out":
            session.status = "screened_out"
            session.finished_at = utcnow()
        return
    for item_id, value, text in rows:
        db.add(Response(session_id=session.id, page_index=page_index, page=page["kind"],
                        condition=page.get("condition"), item_id=item_id, value=value, text=text))
    advance(session)



