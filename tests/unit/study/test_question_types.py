"""Typed questions and the quiz in the study schema (issue 11 §3): how an answer is read and
stored, how a quiz answer is marked, and what the snapshot keeps (nothing new for a study that
uses none, so that the shipped studies keep their hashes)."""

from __future__ import annotations

import pytest

from teamstudy.services.catalog import snapshot_of
from teamstudy.study.loader import load_study
from teamstudy.study.page_plan import plan_session
from teamstudy.study.question_answers import AnswerRefused, StoredAnswer, is_correct, read_answer
from teamstudy.study.schema import MultipleChoiceQuestion, NumberQuestion, OpenQuestion, StudyConfig
from tests.utils import EXAMPLES

CHOICES = {"type": "multiple_choice", "id": "m", "text": "Which?",
           "options": [{"value": 3, "label": "C"}, {"value": 1, "label": "A"}, {"value": 2, "label": "B"}]}


@pytest.fixture(scope="module")
def study() -> StudyConfig:
    return load_study(EXAMPLES / "question-types.yaml")


@pytest.mark.parametrize("index, raw, stored", [
    (0, "2", StoredAnswer(2, None)),          # single choice: the option's value
    (0, " 0 ", StoredAnswer(0, None)),
    (1, "3,1", StoredAnswer(None, "1,3")),   # multiple: the options' order
    (1, "2", StoredAnswer(None, "2")),
    (2, "50", StoredAnswer(50, None)),       # whole number: raw
    (2, "+7", StoredAnswer(7, None)),
    (2, "12.0", StoredAnswer(12, None)),
    (3, "2.50", StoredAnswer(None, "2.5")),  # decimal: its plain form as text
    (3, "0", StoredAnswer(None, "0")),
    (3, "60", StoredAnswer(None, "60")),
    (4, "Helpful", StoredAnswer(None, "Helpful")),
    (4, "x" * 20, StoredAnswer(None, "x" * 20)),
])
def test_an_answer_is_stored_as_the_question_says(study: StudyConfig, index: int, raw: str,
                                                 stored: StoredAnswer) -> None:
    assert read_answer(study.questionnaire.questions[index], raw) == stored


@pytest.mark.parametrize("index, raw, message", [
    (0, "3", "Please choose one of the answers listed for “How much did the robot help?”."),
    (0, "A lot", "Please choose one of the answers listed"),
    (0, "1,2", "Please choose one of the answers listed"),
    (1, "1,1", "was sent twice"),
    (1, "1,", "Please choose one of the answers listed"),
    (2, "0", "Please enter a number from 1 to 50 for “How many moves did the round take?”."),
    (2, "51", "from 1 to 50"),
    (2, "3.5", "Please enter a whole number"),
    (2, "١٢", "Please enter a number for"),   # Arabic-Indic digits: ASCII only
    (3, "2,5", "with a point for decimals"),
    (3, "1e3", "Please enter a number for"),
    (3, "60.01", "from 0 to 60"),
    (3, "-0.1", "from 0 to 60"),
    (4, "x" * 21, "is 21 characters long; the most it may be is 20."),
])
def test_an_answer_the_question_cannot_take_is_refused(study: StudyConfig, index: int, raw: str,
                                                      message: str) -> None:
    with pytest.raises(AnswerRefused) as exc:
        read_answer(study.questionnaire.questions[index], raw)
    assert message in str(exc.value)


def test_an_open_question_takes_its_own_length_limit() -> None:
    q = OpenQuestion(id="why", text="Why?", max_length=3)
    assert read_answer(q, "abc") == StoredAnswer(None, "abc")
    with pytest.raises(AnswerRefused, match="is 4 characters long; the most it may be is 3"):
        read_answer(q, "abcd")
    assert OpenQuestion(id="why", text="Why?").limit == 5000
    assert "max_length" not in OpenQuestion(id="why", text="Why?").model_dump()


def test_quiz_answers_are_marked_exactly(study: StudyConfig) -> None:
    goal, moves, cost = study.quiz.questions
    assert is_correct(goal, read_answer(goal, "1")) and not is_correct(goal, read_answer(goal, "2"))
    assert is_correct(moves, read_answer(moves, "2,1"))
    assert not is_correct(moves, read_answer(moves, "1"))      # a subset is wrong
    assert not is_correct(moves, read_answer(moves, "1,2,3"))  # so is a superset
    assert is_correct(cost, read_answer(cost, "1")) and not is_correct(cost, read_answer(cost, "2"))
    decimal = NumberQuestion(type="number", id="d", text="How much?", correct=2.5)
    assert is_correct(decimal, read_answer(decimal, "2.50")) and not is_correct(decimal, read_answer(decimal, "2.4"))


def test_options_are_shown_in_the_order_written(study: StudyConfig) -> None:
    m = MultipleChoiceQuestion.model_validate(CHOICES)
    assert m.values() == [3, 1, 2] and m.label_of(1) == "A"
    assert read_answer(m, "1,2,3") == StoredAnswer(None, "3,1,2")


def test_the_quiz_page_comes_right_after_the_instructions(study: StudyConfig) -> None:
    kinds = [p["kind"] for p in plan_session(study, ["value"], ["A"], seed=1).pages]
    assert kinds == ["instructions", "quiz", "trials", "questionnaire", "post_test", "demographics", "complete"]


def test_the_snapshot_keeps_what_is_written(study: StudyConfig) -> None:
    snap = snapshot_of(study)
    assert snap["quiz"]["max_attempts"] == 2 and snap["quiz"]["questions"][1]["correct"] == [1, 2]
    assert "correct" not in snap["questionnaire"]["questions"][0]
    assert "levels" not in snap["questionnaire"]["questions"][0]
    assert StudyConfig.from_snapshot(snap) == study  # a stored session reads it back the same


def test_a_study_without_them_dumps_as_before() -> None:
    from teamstudy.core.settings import REPO_ROOT

    nav1 = snapshot_of(load_study(REPO_ROOT / "studies" / "tasc-nav1.yaml"))
    assert "quiz" not in nav1 and "questions" not in nav1["questionnaire"]
    assert all("max_length" not in o for o in nav1["questionnaire"].get("open_questions", []))


def _with_test_trials(base: StudyConfig, counts: dict[str, int], goal_order: str) -> StudyConfig:
    data = snapshot_of(base)
    for c in data["conditions"]:
        if c["name"] in counts:
            c["test_trials"] = counts[c["name"]]
    data["trials"]["goal_order"] = goal_order
    return StudyConfig.model_validate(data)


@pytest.mark.parametrize("goal_order", ["random", "yaml"])
def test_a_condition_may_play_more_or_fewer_trials_than_there_are_goals(goal_order: str) -> None:
    from teamstudy.core.settings import REPO_ROOT

    nav2 = load_study(REPO_ROOT / "studies" / "tasc-nav2.yaml")
    study = _with_test_trials(nav2, {"legibility": 7, "value": 2}, goal_order)
    goals = ["A", "B", "C"]
    plan = plan_session(study, ["legibility", "value"], goals, seed=4)
    tests = [(c, g) for c, g, practice in plan.trials if not practice]
    legibility = [g for c, g in tests if c == "legibility"]
    value = [g for c, g in tests if c == "value"]
    assert len(legibility) == 7 and len(value) == 2
    # Every goal once per round of three: rounds 1 and 2 hold each goal once.
    assert sorted(legibility[:3]) == goals and sorted(legibility[3:6]) == goals
    assert len(set(value)) == 2
    if goal_order == "yaml":
        assert legibility == ["A", "B", "C", "A", "B", "C", "A"] and value == ["A", "B"]
    assert "test_trials" in snapshot_of(study)["conditions"][0]
    assert "test_trials" not in snapshot_of(nav2)["conditions"][0]  # unset: the hash is kept
    # Unset, the draws are those of a study written before the key existed.
    same = _with_test_trials(nav2, {"legibility": 3, "value": 3}, nav2.trials.goal_order)
    assert plan_session(same, ["legibility", "value"], goals, seed=9).trials == \
        plan_session(nav2, ["legibility", "value"], goals, seed=9).trials
