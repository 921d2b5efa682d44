"""A questionnaire's open questions (Chaski 4.2: three open-ended questions after the statements):
the schema's defaults, the shared id namespace, the snapshot (left out when empty, so that the
shipped studies keep their hashes), and which ones the page flow calls unanswered."""

from __future__ import annotations

import copy
import json

import pytest

from teamstudy.services import flow
from teamstudy.services.catalog import snapshot_of
from teamstudy.study.loader import config_hash, load_study
from teamstudy.core.settings import REPO_ROOT
from teamstudy.study.schema import OpenQuestion, Questionnaire, StudyConfig

PAPER_QUESTIONS = [
    {"id": "performance", "text": "How would you describe the robot's performance?"},
    {"id": "contribution", "text": "What did the robot contribute to the team's effort?", "required": True},
    {"id": "fluency", "text": "How fluent was the teamwork?"},
]
PAGE = {"kind": "questionnaire", "condition": "equal"}


@pytest.fixture(scope="module")
def nav1() -> StudyConfig:
    return load_study(REPO_ROOT / "studies" / "tasc-nav1.yaml")


def with_open_questions(study: StudyConfig, questions: list[dict]) -> StudyConfig:
    data = copy.deepcopy(snapshot_of(study))
    data["questionnaire"]["open_questions"] = questions
    return StudyConfig.model_validate(data)


def test_an_open_question_is_optional_by_default_and_needs_a_text() -> None:
    assert OpenQuestion(id="fluency", text="How fluent was it?").required is False
    with pytest.raises(ValueError, match="an open question needs a text"):
        OpenQuestion(id="fluency", text=" \n")
    with pytest.raises(ValueError, match="text\n  Field required"):
        OpenQuestion.model_validate({"id": "fluency"})


def test_ids_are_one_namespace_with_the_items() -> None:
    items = [{"id": "q1", "text": "One"}, {"id": "q2", "text": "Two"}]
    with pytest.raises(ValueError) as exc:
        Questionnaire.model_validate({"items": items, "open_questions": [
            {"id": "q2", "text": "Why?"}, {"id": "why", "text": "How?"}, {"id": "why", "text": "When?"}]})
    text = str(exc.value)
    assert "question id 'q2' is used twice (first at items[1])" in text
    assert "question id 'why' is used twice (first at open_questions[1])" in text


def test_a_questionnaire_without_open_questions_dumps_as_before(nav1: StudyConfig) -> None:
    assert "open_questions" not in nav1.questionnaire.model_dump(mode="json")
    assert "open_questions" not in snapshot_of(nav1)["questionnaire"]
    assert config_hash(snapshot_of(nav1)) == "8d9539627440ce6c"  # test_loader.SHIPPED_HASHES
    # An empty list written out in the YAML is the same configuration as none.
    assert config_hash(snapshot_of(with_open_questions(nav1, []))) == "8d9539627440ce6c"


def test_open_questions_are_in_the_snapshot_and_read_back(nav1: StudyConfig) -> None:
    study = with_open_questions(nav1, PAPER_QUESTIONS)
    dumped = snapshot_of(study)["questionnaire"]["open_questions"]
    assert dumped == [
        {"id": "performance", "text": "How would you describe the robot's performance?", "required": False},
        {"id": "contribution", "text": "What did the robot contribute to the team's effort?", "required": True},
        {"id": "fluency", "text": "How fluent was the teamwork?", "required": False},
    ]
    assert config_hash(snapshot_of(study)) != "8d9539627440ce6c"
    again = StudyConfig.from_snapshot(json.loads(json.dumps(snapshot_of(study))))
    assert again.questionnaire.open_questions == study.questionnaire.open_questions


def test_only_a_required_open_question_left_blank_is_unanswered(nav1: StudyConfig) -> None:
    study = with_open_questions(nav1, PAPER_QUESTIONS)
    items = [i.id for i in nav1.questionnaire.items]
    all_items = {i: "3" for i in items}
    assert flow.unanswered(study, PAGE, {}) == [*items, "contribution"]  # the page's order
    assert flow.unanswered(study, PAGE, all_items) == ["contribution"]
    # White space alone (a text box of line breaks) says nothing: still unanswered.
    assert flow.unanswered(study, PAGE, all_items | {"contribution": " \n\t"}) == ["contribution"]
    assert flow.unanswered(study, PAGE, all_items | {"contribution": "It fetched bags."}) == []
    # The questionnaire's own required is about its statements, not its open questions.
    optional = study.model_copy(update={"questionnaire": study.questionnaire.model_copy(update={"required": False})})
    assert flow.unanswered(optional, PAGE, {}) == ["contribution"]
