"""The participant's page sequence: consent, instructions, trials, questionnaires, post-study,
demographics, completion. The server holds the position; a page is submitted with its index, so a
stale or repeated submission cannot skip ahead or go back.
"""

from __future__ import annotations

from typing import Any

from sqlalchemy.orm import Session

from teamstudy.core.text_fields import ANSWERS_MAX, FREE_TEXT_MAX, ITEM_ID_MAX, TextRefused, check_text
from teamstudy.db.models import Response, StudySession, utcnow
from teamstudy.services.errors import InvalidRequest
from teamstudy.study.schema import StudyConfig

__all__ = ["advance", "current_page", "record_answers"]



def current_page(session: StudySession) -> dict[str, Any]:
    return session.pages[session.page_index]


def advance(session: StudySession) -> None:
    """Move to the next page; reaching the completion page completes the session."""
    session.page_index = min(session.page_index + 1, len(session.pages) - 1)
    if current_page(session)["kind"] == "complete":
        session.status = "completed"
        session.finished_at = utcnow()


def _int_in(raw: str, low: int, high: int, what: str) -> int:
    if not (raw.isascii() and raw.strip().lstrip("-").isdigit()):  # int() also reads "٣٠" and "１"
        raise InvalidRequest(f"{what}: expected a whole number, got {raw!r}")
    try:
        value = int(raw)
    except (TypeError, ValueError):
        raise InvalidRequest(f"{what}: expected a whole number, got {raw!r}") from None
    if not low <= value <= high:
        raise InvalidRequest(f"{what}: {value} is not between {low} and {high}")
    return value


# How the error names an answer to the participant.
ANSWER_NAMES = {"why": "to “Why?”", "gender_text": "in the self-description"}


def _check_sizes(answers: dict[str, str]) -> None:
    """Every answer within the declared limits (core.text_fields), the same for the API and the
    forms: too long, or a control character, is refused whole, never cut."""
    if len(answers) > ANSWERS_MAX:
        raise InvalidRequest(f"{len(answers)} answers on one page; the most allowed is {ANSWERS_MAX}")
    try:
        for key, value in answers.items():
            check_text(key, max_length=ITEM_ID_MAX, what="an answer's name")
            check_text(value, max_length=FREE_TEXT_MAX, multiline=True,
                       what=f"Your answer {ANSWER_NAMES.get(key, repr(key))}")
    except TextRefused as exc:
        raise InvalidRequest(str(exc)) from None


def _answers_for(config: StudyConfig, page: dict[str, Any], answers: dict[str, str]) -> list[tuple[str, int | None, str | None]]:
    """(item id, value, text) rows for a page's answers; unanswered items are simply absent
    (an incomplete questionnaire is an exclusion rule, applied at export, not a refusal)."""
    kind = page["kind"]
    _check_sizes(answers)
    given = {k: v for k, v in answers.items() if v not in (None, "")}
    rows: list[tuple[str, int | None, str | None]] = []
    if kind == "consent":
        if given.get("agree") != "yes":
            raise InvalidRequest("consent: answer 'yes' to take part, or close the page to leave")
        rows.append(("agree", 1, None))
    elif kind == "questionnaire":
        q = config.questionnaire
        assert q is not None
        known = {i.id for i in q.items}
        unknown = sorted(set(given) - known)
        if unknown:
            raise InvalidRequest(f"unknown questionnaire items {unknown}")
        for item in q.items:
            if item.id in given:
                rows.append((item.id, _int_in(given[item.id], 1, q.scale.points, item.id), None))
    elif kind == "post_study":
        ps = config.post_study
        assert ps is not None
        if "choice" in given:
            rows.append(("choice", _int_in(given["choice"], 1, len(ps.choices), "choice"), None))
        if "why" in given:
            rows.append(("why", None, given["why"]))
    elif kind == "demographics":
        d = config.demographics
        assert d is not None
        if "age" in given:
            rows.append(("age", _int_in(given["age"], 18, 120, "age"), None))
        if "gender" in given:
            rows.append(("gender", _int_in(given["gender"], 1, len(d.genders), "gender"), None))
        if "gender_text" in given:
            rows.append(("gender_text", None, given["gender_text"]))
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
    for item_id, value, text in _answers_for(config, page, answers):
        db.add(Response(session_id=session.id, page_index=page_index, page=page["kind"],
                        condition=page.get("condition"), item_id=item_id, value=value, text=text))
    advance(session)



