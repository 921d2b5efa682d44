"""How a simulated participant fills in the form pages, including the ways some misbehave.

Behaviours: ``None`` (careful), ``straight_line`` (the same answer to every item: "Disagree",
which also happens to pass the attention check, so straight-lining is its only fault),
``fail_attention`` (a wrong answer to the attention check), ``incomplete`` (two items left blank),
``refresh`` (reloads mid-trial: exercised by the runner), ``repeat_worker`` (comes back with the
same worker id after finishing: exercised by the runner).
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

__all__ = ["BEHAVIOURS", "answer_form"]

BEHAVIOURS = ("straight_line", "fail_attention", "incomplete", "refresh", "repeat_worker")
ASKED = re.compile(r"select (.+?) for this statement", re.IGNORECASE)
FREE_TEXT = [
    "It seemed to know where I was going.",
    "It moved the heavy blocks for me.",
    "=HYPERLINK(\"http://example.invalid\") it was fine",  # spreadsheet-formula text, neutralized on export
    "No strong preference.",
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


def answer_form(form: dict[str, Any], rng: np.random.Generator, behaviour: str | None) -> dict[str, str]:
    kind = form["kind"]
    if kind == "consent":
        return {"agree": "yes"}
    if kind == "questionnaire":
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
        return answers
    if kind == "post_study":
        return {"choice": str(int(rng.integers(1, len(form["choices"]) + 1))),
                "why": FREE_TEXT[int(rng.integers(len(FREE_TEXT)))]}
    if kind == "demographics":
        return {"age": str(int(rng.integers(19, 70))), "gender": str(int(rng.integers(1, len(form["genders"]) + 1)))}
    return {}
