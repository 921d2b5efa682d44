"""Decoded answers: a stored number in words, and the condition a preference names."""

from __future__ import annotations

import pytest

from teamstudy.core.settings import REPO_ROOT
from teamstudy.study.answer_labels import DecodedAnswer, decode_answer, preferred_condition
from teamstudy.study.loader import load_study
from tests.utils import EXAMPLES

NAV2 = load_study(REPO_ROOT / "studies" / "tasc-nav2.yaml")
MIXED = load_study(EXAMPLES / "mixed-design.yaml")


@pytest.mark.parametrize(("order", "choice", "expected"), [
    # No choices in nav 2: Robot Blue (the first robot met), Robot Orange, No preference.
    (["value", "legibility"], 1, DecodedAnswer("Robot Blue", "value")),
    (["value", "legibility"], 2, DecodedAnswer("Robot Orange", "legibility")),
    (["legibility", "value"], 2, DecodedAnswer("Robot Orange", "value")),
    (["legibility", "value"], 3, DecodedAnswer("No preference", None)),
    (["legibility", "value"], 4, DecodedAnswer()),  # off the list: a changed configuration
])
def test_the_preference_by_the_robots_met(order: list[str], choice: int, expected: DecodedAnswer) -> None:
    assert decode_answer(NAV2, order, "post_study", "choice", choice) == expected


def test_the_study_s_own_choices_name_a_condition_by_its_name_or_label() -> None:
    order = ["semi", "autonomous", "manual"]
    # [Manual, Semi-autonomous, Autonomous] against the conditions manual, semi, autonomous:
    # "Manual" and "Autonomous" are names (letter case aside); "Semi-autonomous" is neither
    # semi's name nor its label.
    assert [preferred_condition(MIXED, order, k) for k in (1, 2, 3)] == ["manual", None, "autonomous"]
    assert decode_answer(MIXED, order, "post_study", "choice", 2) == DecodedAnswer("Semi-autonomous", None)


def test_gender_and_scale_points_as_their_labels() -> None:
    order = ["value", "legibility"]
    # The default genders: Female, Male, Non-binary, Prefer to self-describe, Prefer not to answer.
    assert decode_answer(NAV2, order, "demographics", "gender", 2) == DecodedAnswer("Male")
    assert decode_answer(NAV2, order, "demographics", "gender", 5) == DecodedAnswer("Prefer not to answer")
    assert decode_answer(NAV2, order, "demographics", "age", 34) == DecodedAnswer()
    q = NAV2.questionnaire
    assert decode_answer(NAV2, order, "questionnaire", "mr2", 4, q) == DecodedAnswer("Agree")
    assert decode_answer(NAV2, order, "questionnaire", "mr2", 1, q) == DecodedAnswer("Strongly disagree")
    assert decode_answer(NAV2, order, "questionnaire", "open", None, None) == DecodedAnswer()
