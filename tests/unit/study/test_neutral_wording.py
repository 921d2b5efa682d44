"""Issue 13: a between-subjects factor's neutral wording, for what is shown before assignment.

``between_factor.neutral`` fills the placeholders of every text shown before a participant has a
level (schema.StudyConfig.pre_assignment_texts); a placeholder of such a text without a neutral
value is refused at load, naming the file, the line and the key (bad_studies/i13_neutral_wording.yaml
checks the messages through ``teamstudy validate`` and the server's loader). Here: which texts are
pre-assignment, what neutral_config shows, the MTurk listing, the analysis report's title, and that
a stored snapshot from before the rule still loads and a study without the key keeps its hash.
"""

from __future__ import annotations

import copy
from pathlib import Path

import pandas as pd
import pytest
from pydantic import ValidationError

from teamstudy.analysis.export_data import StudyData
from teamstudy.core.settings import REPO_ROOT
from teamstudy.recruitment.mturk import HitRequest, hit_parameters
from teamstudy.services.catalog import snapshot_of
from teamstudy.study.level_view import level_config, neutral_config
from teamstudy.study.loader import config_hash, load_study
from teamstudy.study.schema import StudyConfig
from teamstudy.study.validation_messages import located_messages
from teamstudy.study.wording import placeholders

TERCIO = load_study(REPO_ROOT / "studies" / "tercio-authority.yaml")
NAV1 = load_study(REPO_ROOT / "studies" / "tasc-nav1.yaml")
MIXED = load_study(Path(__file__).parent / "examples" / "mixed-design.yaml")


def test_the_pre_assignment_texts_are_the_landing_page_the_preview_and_the_listing() -> None:
    where = [loc for loc, _ in TERCIO.pre_assignment_texts()]
    assert where == [("title",), ("description",), ("instructions", 0), ("instructions", 1),
                     ("instructions", 2), ("instructions", 3), ("recruitment", "payment")]
    named = {loc: placeholders(text) for loc, text in TERCIO.pre_assignment_texts() if placeholders(text)}
    assert named == {("title",): ["co_leader"], ("instructions", 1): ["co_leader"],
                     ("instructions", 2): ["co_leader"]}
    with_hit = StudyConfig.model_validate({**snapshot_of(TERCIO), "recruitment": {
        "platform": "mturk", "mturk": {"title": "Kits with a {co_leader}", "keywords": ["kits", "{co_leader}"]}}})
    assert [loc for loc, _ in with_hit.pre_assignment_texts()][-3:] == [
        ("recruitment", "mturk", "title"), ("recruitment", "mturk", "keywords", 0),
        ("recruitment", "mturk", "keywords", 1)]


def test_neutral_config_fills_the_neutral_wording_and_keeps_the_rest_as_written() -> None:
    shown = neutral_config(TERCIO)
    assert shown.title == "Build the part kits with your co-leader"
    assert shown.instructions[1] == (
        "You work with a co-leader, who only fetches, and an assistant, who fetches and builds. The "
        "co-leader schedules the team and tells you, in the task list and in a speech bubble, what to "
        "start and when. Press Begin when you start a subtask and Done when you finish it.")
    assert shown.instructions[2].endswith("in one round the co-leader decides everything.")
    # Other texts with a neutral value read it too (a researcher's report may show them) ...
    assert [c.label for c in shown.conditions] == [
        "You allocate every subtask", "You pick your own subtasks; the co-leader allocates the rest",
        "The co-leader allocates every subtask"]
    # ... and a text naming a placeholder without one ({Robot}) is kept whole, as written: it is
    # shown only to a participant with a level, who reads their level's.
    assert shown.questionnaire.items[0].text == "{Robot} was intelligent."  # type: ignore[union-attr]
    assert level_config(TERCIO, "human").questionnaire.items[0].text == "The human co-leader was intelligent."  # type: ignore[union-attr]
    # Nothing else changes: not the snapshot (the study as written), not the levels' reading.
    assert snapshot_of(TERCIO)["title"] == "Build the part kits with your {co_leader}"
    assert level_config(TERCIO, "robot").title == "Build the part kits with your robot co-leader"
    assert level_config(TERCIO, "human").title == "Build the part kits with your human co-leader"
    # A study without a between_factor is shown as written: the very same configuration.
    assert neutral_config(NAV1) is NAV1
    assert neutral_config(MIXED).title == "Drive the car with your teammate"
    assert neutral_config(MIXED).instructions[0] == "Your teammate and you take turns moving one car on a small grid."


def _tercio_data() -> dict:
    return copy.deepcopy(snapshot_of(TERCIO))


def test_a_pre_assignment_placeholder_without_a_neutral_value_is_refused() -> None:
    data = _tercio_data()
    del data["between_factor"]["neutral"]
    with pytest.raises(ValidationError) as exc:
        StudyConfig.model_validate(data)
    problems = {".".join(map(str, loc)): message for loc, message in located_messages(exc.value, StudyConfig)}
    assert sorted(problems) == ["instructions.1", "instructions.2", "title"]
    assert "the placeholder {co_leader} is shown before a participant has a level" in problems["title"]
    assert "between_factor.neutral" in problems["title"]
    # A neutral value that no level fills is a typo, reported at its key.
    data = _tercio_data()
    data["between_factor"]["neutral"]["coleader"] = "co-leader"
    with pytest.raises(ValidationError) as exc:
        StudyConfig.model_validate(data)
    ((where, message),) = located_messages(exc.value, StudyConfig)
    assert where == ("between_factor", "neutral", "coleader")
    assert "no level fills {coleader}" in message
    # A neutral value is a placeholder's value: its key is a placeholder's name.
    data = _tercio_data()
    data["between_factor"]["neutral"]["co leader"] = "co-leader"
    with pytest.raises(ValidationError, match="'co leader' cannot be a placeholder's name"):
        StudyConfig.model_validate(data)


def test_a_stored_snapshot_from_before_the_neutral_wording_still_loads() -> None:
    # The sessions of the Tercio study stored before this issue ran with a title whose {co_leader}
    # had no neutral value: their snapshot is read back (StudyConfig.from_snapshot) all the same.
    data = _tercio_data()
    del data["between_factor"]["neutral"]
    stored = StudyConfig.from_snapshot(data)
    assert stored.between_factor.neutral == {}  # type: ignore[union-attr]
    assert neutral_config(stored) is stored
    assert level_config(stored, "robot").title == "Build the part kits with your robot co-leader"


def test_an_empty_neutral_wording_is_left_out_of_the_snapshot() -> None:
    data = _tercio_data()
    del data["between_factor"]["neutral"]
    stored = StudyConfig.from_snapshot(data)
    assert "neutral" not in snapshot_of(stored)["between_factor"]
    assert snapshot_of(stored) == data  # so a study without the key keeps its hash
    assert config_hash(snapshot_of(stored)) == config_hash(data)
    assert snapshot_of(TERCIO)["between_factor"]["neutral"] == {"co_leader": "co-leader", "Co_leader": "Co-leader"}


def test_the_mturk_listing_reads_the_neutral_wording() -> None:
    data = _tercio_data()
    data["recruitment"] = {"platform": "mturk", "mturk": {
        "title": "Kits with a {co_leader}", "description": "Build kits; a {co_leader} schedules.",
        "keywords": ["kits", "{co_leader}"]}}
    listing = hit_parameters(StudyConfig.model_validate(data),
                             HitRequest(url="https://study.example.org/s/tercio-authority", reward="2.00",
                                        assignments=48))
    assert (listing["Title"], listing["Description"], listing["Keywords"]) == (
        "Kits with a co-leader", "Build kits; a co-leader schedules.", "kits, co-leader")
    # Without HIT texts of its own, the listing is the study's title and description.
    default = hit_parameters(TERCIO, HitRequest(url="https://study.example.org/s/tercio-authority",
                                                reward="2.00", assignments=48))
    assert default["Title"] == "Build the part kits with your co-leader"
    assert default["Description"] == ("You fetch and build part kits on a small factory floor with a "
                                      "co-leader and an assistant. The co-leader schedules the team; in "
                                      "some rounds you decide who does what.")


@pytest.mark.parametrize(("config", "title"), [
    (snapshot_of(TERCIO), "Build the part kits with your co-leader"),
    # A snapshot stored before the neutral wording: the title as written.
    ({"title": "Build with your {co_leader}", "between_factor": {"name": "co_leader", "levels": []}},
     "Build with your {co_leader}"),
    ({"title": "Nav {{1}}"}, "Nav {{1}}"),  # no between_factor: as written, as the pages show it
    ({"title": "With {{braces}} and a {co_leader}", "between_factor": {"neutral": {"co_leader": "co-leader"}}},
     "With {braces} and a co-leader"),
])
def test_the_analysis_report_names_the_study_by_its_neutral_title(config: dict, title: str) -> None:
    empty = pd.DataFrame()
    data = StudyData(Path("."), "tercio-authority", config, empty, empty, empty, include_excluded=False)
    assert data.title == title
