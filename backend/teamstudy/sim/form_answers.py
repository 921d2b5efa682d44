"""How a simulated participant fills in the form pages, including the ways some misbehave.

Behaviours: ``None`` (careful), ``straight_line`` (the same answer to every item: "Disagree",
which also happens to pass the attention check, so straight-lining is its only fault),
``fail_attention`` (a wrong answer to the attention check), ``incomplete`` (two items left blank),
``refresh`` (reloads mid-trial: exercised by the runner), ``repeat_worker`` (comes back with the
same worker id after finishing: exercised by the runner).

The server refuses a page whose required questions are blank (see services/flow.py). An
``incomplete`` participant sends its blanks all the same; where the items are required the page
comes back naming them and the participant, prompted, answers them (``fill_required``), so only a
study with optional items ends up with an incomplete questionnaire and its exclusion.

A questionnaire's open questions (the view's ``form["open_questions"]``: ``[{"id", "text",
"required"}]``) are answered after the statements with one of OPEN_TEXT each, drawn from the
same generator; an ``incomplete`` participant leaves them blank (prompted, it answers the required
ones). A post-test section's page is answered the same way. Typed questions (``form["questions"]``:
choices, numbers, texts) are answered after the open questions (typed_answer), and the quiz from
the study's answer key (quiz_answers: a misbehaving participant fails its first attempt). A form without open questions draws exactly what it drew before they existed, so that
simulated TASC studies export the same data.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

__all__ = ["BEHAVIOURS", "OPEN_TEXT", "answer_form", "fill_required", "quiz_answer_key", "quiz_answers",
           "typed_answer"]

#: The pages of Likert statements and open questions, answered alike: a condition's questionnaire
#: and a post-test section (its ``form`` has the same points, labels, items and open questions).
LIKERT_PAGES = ("questionnaire", "post_test")
BEHAVIOURS = ("straight_line", "fail_attention", "incomplete", "refresh", "repeat_worker")
ASKED = re.compile(r"select (.+?) for this statement", re.IGNORECASE)
FREE_TEXT = [
    "It seemed to know where I was going.",
    "It moved the heavy blocks for me.",
    "=HYPERLINK(\"http://example.invalid\") it was fine",  # spreadsheet-formula text, neutralized on export
    "No strong preference.",
]
#: Answers to open questions: one over two lines (a textarea sends CR LF; the API keeps LF) and
#: one a spreadsheet would read as a formula (neutralized on export).
OPEN_TEXT = [
    "It fetched the next bag before I needed it.",
    "It waited for me at first.\nLater it kept up well.",
    "+1 it did its share of the work",
    "We rarely got in each other's way.",
]


def _asked_point(text: str, labels: list[str]) -> int | None:
    match = ASKED.search(text)
    if not match:
        return None
    wanted = match.group(1).strip().lower()
    for i, label in enumerate(labels, start=1):
        if label.lower() == wanted:
            return i
    return None


def answer_form(form: dict[str, Any], rng: np.random.Generator, behaviour: str | None,
                quiz_key: dict[str, str] | None = None) -> dict[str, str]:
    """A simulated participant's answers to a form page (``form``, as the session view gives it).
    ``quiz_key`` holds the quiz's right answers (quiz_answer_key), read by the simulation from the
    study file as a participant reads the instructions."""
    kind = form["kind"]
    if kind == "consent":
        return {"agree": "yes"}
    if kind in LIKERT_PAGES:
        points, labels = form["points"], form["labels"]
        answers: dict[str, str] = {}
        for item in form["items"]:
            asked = _asked_point(item["text"], labels)
            if behaviour == "straight_line":
                answers[item["id"]] = "2"
            elif asked is not None:
                wrong = [p for p in range(1, points + 1) if p != asked]
                value = wrong[int(rng.integers(len(wrong)))] if behaviour == "fail_attention" else asked
                answers[item["id"]] = str(value)
            else:
                answers[item["id"]] = str(int(rng.integers(2, points + 1)))
        if behaviour == "incomplete":
            plain = [i["id"] for i in form["items"] if _asked_point(i["text"], labels) is None]
            for item_id in plain[:2]:
                del answers[item_id]
        else:
            for question in form.get("open_questions", []):
                answers[question["id"]] = _open_answer(rng)
            # Typed questions after everything a form drew before they existed (same draws).
            for question in form.get("questions", []):
                answers[question["id"]] = typed_answer(question, rng)
        return answers
    if kind == "quiz":
        return quiz_answers(form, behaviour, quiz_key)
    if kind == "post_study":
        if behaviour == "incomplete":
            return {}  # skips the preference question too (prompted where it is required)
        return {"choice": str(int(rng.integers(1, len(form["choices"]) + 1))),
                "why": FREE_TEXT[int(rng.integers(len(FREE_TEXT)))]}
    if kind == "demographics":
        return {"age": str(int(rng.integers(19, 70))), "gender": str(int(rng.integers(1, len(form["genders"]) + 1)))}
    return {}


def _open_answer(rng: np.random.Generator) -> str:
    return OPEN_TEXT[int(rng.integers(len(OPEN_TEXT)))]


def typed_answer(question: dict[str, Any], rng: np.random.Generator) -> str:
    """An answer to a typed question (the view's ``form["questions"]``) that the server takes: an
    option's value; a non-empty set of values joined by commas; a number within the bounds (a
    whole one, or one decimal); a text cut to ``max_length``."""
    kind = question["type"]
    if kind == "single_choice":
        return str(question["options"][int(rng.integers(len(question["options"])))]["value"])
    if kind == "multiple_choice":
        values = [o["value"] for o in question["options"]]
        picked = rng.permutation(len(values))[: int(rng.integers(1, len(values) + 1))]
        return ",".join(str(values[i]) for i in sorted(picked.tolist()))
    if kind == "number":
        low = float(question["min"]) if question.get("min") is not None else 0.0
        high = float(question["max"]) if question.get("max") is not None else low + 100
        if question.get("integer"):
            return str(int(rng.integers(int(low), int(high) + 1)))
        tenths = int(rng.integers(int(np.ceil(low * 10)), int(np.floor(high * 10)) + 1))
        return f"{tenths / 10:.1f}"
    return _open_answer(rng)[: question.get("max_length", len(OPEN_TEXT[1]))]


def quiz_answer_key(config: Any) -> dict[str, str]:
    """The right answers of a study's quiz, as a form sends them ({} without a quiz)."""
    if getattr(config, "quiz", None) is None:
        return {}
    key: dict[str, str] = {}
    for q in config.quiz.questions:
        if q.type == "multiple_choice":
            key[q.id] = ",".join(str(v) for v in q.correct)
        elif q.type == "number" and float(q.correct) == int(q.correct):
            key[q.id] = str(int(q.correct))
        else:
            key[q.id] = str(q.correct)
    return key


def quiz_answers(form: dict[str, Any], behaviour: str | None, key: dict[str, str] | None) -> dict[str, str]:
    """A quiz attempt. A careful participant answers right (from ``key``); a misbehaving one gets
    the first question wrong on its first attempt and then answers right, so that a simulation
    exercises a failed attempt and its record. No random draws: a study's other answers are drawn
    as without a quiz. Without a key, the first option (or the lowest number) of each question."""
    answers: dict[str, str] = {}
    for k, q in enumerate(form["questions"]):
        right = (key or {}).get(q["id"])
        if right is None or (behaviour is not None and form.get("attempts", 0) == 0 and k == 0):
            right = _some_other_answer(q, right)
        answers[q["id"]] = right
    return answers


def _some_other_answer(question: dict[str, Any], avoid: str | None) -> str:
    """An answer the question takes that is not ``avoid``."""
    if question["type"] == "number":
        low = float(question["min"]) if question.get("min") is not None else 0.0
        start = int(low) if low == int(low) else int(low) + 1  # a whole number within the bounds
        candidates = [str(start), str(start + 1), str(start + 2)]
    elif question["type"] == "multiple_choice":
        values = [str(o["value"]) for o in question["options"]]
        candidates = [values[0], ",".join(values), values[-1]]
    else:
        candidates = [str(o["value"]) for o in question["options"]]
    return next(c for c in candidates if c != avoid)


def fill_required(form: dict[str, Any], answers: dict[str, str], rng: np.random.Generator) -> dict[str, str]:
    """The answers after the page came back naming blank required questions: each answered now,
    as a careful participant would (an asked-for scale point where the statement asks for one)."""
    filled = dict(answers)
    kind = form["kind"]
    if kind in LIKERT_PAGES:
        points, labels = form["points"], form["labels"]
        for item in form["items"]:
            if item.get("required", True) and not filled.get(item["id"]):
                asked = _asked_point(item["text"], labels)
                filled[item["id"]] = str(asked if asked is not None else int(rng.integers(2, points + 1)))
        for question in form.get("open_questions", []):
            if question.get("required") and not filled.get(question["id"], "").strip():
                filled[question["id"]] = _open_answer(rng)
        for question in form.get("questions", []):
            if question.get("required") and not filled.get(question["id"], "").strip():
                filled[question["id"]] = typed_answer(question, rng)
    elif kind == "post_study" and form.get("required", True) and not filled.get("choice"):
        filled["choice"] = str(int(rng.integers(1, len(form["choices"]) + 1)))
    elif kind == "demographics" and form.get("required"):
        if form.get("ask_age") and not filled.get("age"):
            filled["age"] = str(int(rng.integers(19, 70)))
        if not filled.get("gender"):
            filled["gender"] = str(len(form["genders"]))
    return filled
