"""Session plans: the page sequence, practice placement, counterbalancing cells."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from teamstudy.core.settings import REPO_ROOT
from teamstudy.study.assignment import balanced_latin_square, cells, least_filled
from teamstudy.study.loader import load_study
from teamstudy.study.page_plan import plan_session

NAV2 = load_study(REPO_ROOT / "studies" / "tasc-nav2.yaml")


def kinds(plan):
    return [p["kind"] + (":" + p["condition"] if "condition" in p else "") + (":practice" if p.get("practice") else "")
            for p in plan.pages]


def test_default_sequence_for_a_within_study() -> None:
    plan = plan_session(NAV2, ["legibility", "value"], ["A", "B", "C"], seed=1)
    assert kinds(plan) == [
        "consent", "instructions", "trials:legibility:practice", "practice_over:legibility",
        "trials:legibility", "questionnaire:legibility", "new_teammate:value", "trials:value",
        "questionnaire:value", "post_study", "demographics", "complete",
    ]
    assert plan.pages[6]["position"] == 2
    assert [t[2] for t in plan.trials] == [True] + [False] * 6
    assert sorted(t[1] for t in plan.trials[1:4]) == ["A", "B", "C"]


def test_practice_before_each_condition_and_a_custom_order() -> None:
    study = NAV2.model_copy(update={
        "trials": NAV2.trials.model_copy(update={"practice_before": "each"}),
        "pages": ["instructions", "demographics", "conditions"],
    })
    plan = plan_session(study, ["value", "legibility"], ["A", "B", "C"], seed=2)
    assert kinds(plan) == [
        "instructions", "demographics", "trials:value:practice", "practice_over:value", "trials:value",
        "questionnaire:value", "new_teammate:legibility", "trials:legibility:practice",
        "practice_over:legibility", "trials:legibility", "questionnaire:legibility", "complete",
    ]


def test_a_between_study_has_no_new_teammate_page_and_no_practice_no_practice_over() -> None:
    nav1 = load_study(REPO_ROOT / "studies" / "tasc-nav1.yaml")
    plan = plan_session(nav1, ["equal"], ["A", "B", "C", "D"], seed=3)
    assert kinds(plan) == ["consent", "instructions", "trials:equal:practice", "practice_over:equal",
                           "trials:equal", "questionnaire:equal", "demographics", "complete"]
    none = NAV2.model_copy(update={"trials": NAV2.trials.model_copy(update={"practice_trials": 0})})
    assert "practice_over" not in kinds(plan_session(none, ["value", "legibility"], ["A", "B", "C"], seed=1))


def test_pages_must_include_the_trials() -> None:
    data = NAV2.model_dump()
    data["pages"] = ["consent", "instructions"]
    with pytest.raises(ValidationError, match="'conditions'"):
        type(NAV2).model_validate(data)


def test_cells_and_latin_squares() -> None:
    assert cells(NAV2) == [("value", "legibility"), ("legibility", "value")]
    square = balanced_latin_square(4)
    assert square == [[0, 1, 3, 2], [1, 2, 0, 3], [2, 3, 1, 0], [3, 0, 2, 1]]
    # Balanced: every ordered pair of neighbours occurs exactly once.
    pairs = [(r[i], r[i + 1]) for r in square for i in range(3)]
    assert len(pairs) == len(set(pairs)) == 12
    assert len(balanced_latin_square(3)) == 6


def test_least_filled_breaks_ties_at_random() -> None:
    import numpy as np

    options = [("a",), ("b",), ("c",)]
    assert least_filled({"a": 2, "b": 1, "c": 2}, options, np.random.default_rng(0)) == ("b",)
    picks = {least_filled({"a": 1}, options, np.random.default_rng(s)) for s in range(20)}
    assert picks == {("b",), ("c",)}
