"""Where a participant is, in words (services/participant_record.py, page_words)."""

from __future__ import annotations

import pytest

from teamstudy.services.participant_record import page_words

ORDER = ["value", "legibility"]


@pytest.mark.parametrize(("page", "current", "words"), [
    ({"kind": "trials", "condition": "value", "practice": True, "trials": [0]}, 0, "practice 1 of 1"),
    ({"kind": "trials", "condition": "value", "practice": True, "trials": [0, 1]}, None, "practice (2 trials)"),
    ({"kind": "trials", "condition": "legibility", "practice": False, "trials": [4, 5, 6]}, 6, "part 2, trial 3 of 3"),
    ({"kind": "trials", "condition": "value", "practice": False, "trials": [1, 2, 3]}, None, "part 1: 3 trials"),
    ({"kind": "questionnaire", "condition": "legibility", "position": 2}, None, "questionnaire after part 2"),
    ({"kind": "new_teammate", "condition": "legibility", "position": 2}, None, "a new robot, before part 2"),
    ({"kind": "practice_over", "condition": "value"}, None, "practice over, before part 1"),
    ({"kind": "post_test", "section": "overall"}, None, "post-test questions: overall"),
    ({"kind": "post_study"}, None, "preference question"),
    ({"kind": "demographics"}, None, "demographics"),
])
def test_page_words(page, current, words) -> None:  # type: ignore[no-untyped-def]
    assert page_words(page, ORDER, current) == words
