"""Robot teammates: named by position by default, by condition when the study says so; the
preference question's choices from those names; the Prolific completion code; devices."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from teamstudy.core.settings import REPO_ROOT
from teamstudy.study.loader import load_study
from teamstudy.study.schema import DEFAULT_ROBOTS, Recruitment, StudyConfig
from teamstudy.study.teammates import preference_choices, robot_at, teammates

NAV2 = load_study(REPO_ROOT / "studies" / "tasc-nav2.yaml")


def with_robots(robots: list[dict] | None) -> StudyConfig:
    data = NAV2.model_dump()
    for condition, robot in zip(data["conditions"], robots or [None, None]):
        condition["robot"] = robot
    return StudyConfig.model_validate(data)


def test_by_default_robots_are_named_by_the_position_they_are_met_in() -> None:
    for order in (["value", "legibility"], ["legibility", "value"]):
        robots = teammates(NAV2, order)
        assert [(robots[c].name, robots[c].color) for c in order] == [("Robot Blue", "#1f5fbf"),
                                                                      ("Robot Orange", "#b04a00")]
        assert preference_choices(NAV2, order) == ["Robot Blue", "Robot Orange", "No preference"]
    assert len({r.name for r in DEFAULT_ROBOTS}) == len({r.color for r in DEFAULT_ROBOTS}) == 8
    assert robot_at(8).name == "Robot 9" and robot_at(8).color == DEFAULT_ROBOTS[0].color


def test_robots_named_per_condition_keep_their_names_whatever_the_order() -> None:
    study = with_robots([{"name": "Ada", "color": "#112233"}, {"name": "Bo", "color": "#445566"}])
    assert preference_choices(study, ["legibility", "value"]) == ["Bo", "Ada", "No preference"]
    assert teammates(study, ["value", "legibility"])["legibility"].color == "#445566"


@pytest.mark.parametrize("robots, fragment", [
    ([{"name": "Ada", "color": "#112233"}, None], "a robot is named for some conditions but not for legibility"),
    ([{"name": "Ada", "color": "#112233"}, {"name": "ADA", "color": "#445566"}], "robot name 'ada' is used twice"),
    ([{"name": "Ada", "color": "#112233"}, {"name": "Bo", "color": "#112233"}], "robot colour '#112233' is used twice"),
    ([{"name": "", "color": "#112233"}, {"name": "Bo", "color": "#445566"}], "at least 1 character"),
    ([{"name": "Ada\n", "color": "#112233"}, {"name": "Bo", "color": "#445566"}], "should match pattern"),
])
def test_bad_robots_are_refused(robots, fragment) -> None:
    with pytest.raises(ValidationError, match=fragment):
        with_robots(robots)


def test_the_prolific_code_and_its_link() -> None:
    assert NAV2.recruitment.prolific_code == "TEAMSTUDY"
    derived = Recruitment.model_validate({"prolific_completion_url": "https://app.prolific.com/submissions/complete?cc=X1"})
    assert derived.prolific_code == "X1"
    with pytest.raises(ValidationError, match="has no cc=CODE"):
        StudyConfig.model_validate({**NAV2.model_dump(), "recruitment": {
            "platform": "prolific", "prolific_completion_url": "https://app.prolific.com/submissions/complete"}})
    with pytest.raises(ValidationError, match="Prolific expects one code"):
        StudyConfig.model_validate({**NAV2.model_dump(), "recruitment": {
            "prolific_completion_code": "A1", "prolific_completion_url": "https://app.prolific.com/submissions/complete?cc=B2"}})


def test_devices_default_to_both_and_refuse_repeats() -> None:
    assert NAV2.devices == ["desktop", "phone"]
    with pytest.raises(ValidationError, match="device 'desktop' is used twice"):
        StudyConfig.model_validate({**NAV2.model_dump(), "devices": ["desktop", "desktop"]})


def test_an_old_snapshot_without_the_new_keys_reads_with_their_defaults() -> None:
    data = NAV2.model_dump(mode="json")
    for key in ("devices",):
        data.pop(key)
    data["post_study"] = {"question": "Which?", "choices": ["The first robot", "The second robot", "No preference"]}
    data["recruitment"].pop("prolific_completion_code")
    for c in data["conditions"]:
        c.pop("robot")
    for item in data["questionnaire"]["items"]:
        item.pop("required")
    data["questionnaire"].pop("required")
    old = StudyConfig.from_snapshot(data)
    assert old.devices == ["desktop", "phone"] and old.recruitment.prolific_code == "TEAMSTUDY"
    assert preference_choices(old, ["value", "legibility"]) == ["The first robot", "The second robot", "No preference"]
    assert all(old.questionnaire.is_required(i) for i in old.questionnaire.items)


def test_fixed_preference_answers_a_participant_can_tell_apart() -> None:
    import pydantic

    from teamstudy.study.schema import PostStudy
    from teamstudy.tasks.tower.params import TowerPacingParams

    assert PostStudy(choices=["Robot A", "Robot B"]).choices == ["Robot A", "Robot B"]
    with pytest.raises(pydantic.ValidationError, match="the same answer is listed twice: Robot A"):
        PostStudy(choices=["Robot A", "robot\u00a0a"])
    # A cap under 0.1 s would round a move's charge to nothing.
    assert TowerPacingParams(drag_cap_s=0.1).pacing().cap_ms == 100
    with pytest.raises(pydantic.ValidationError):
        TowerPacingParams(drag_cap_s=0.0001)


def test_a_robot_colour_must_show_on_the_white_page() -> None:
    from teamstudy.study.schema import Robot, contrast_with_white

    # Hand-computed: #767676 is the classic 4.54:1 grey; #949494 is 3.03:1; #959595 is 2.99:1.
    assert contrast_with_white("#767676") == pytest.approx(4.54, abs=0.01)
    assert contrast_with_white("#000000") == pytest.approx(21.0)
    assert Robot(name="Robot Grey", color="#949494").color == "#949494"
    with pytest.raises(ValidationError, match="too light to see on the white page"):
        Robot(name="Robot Yellow", color="#959595")
    assert all(contrast_with_white(r.color) >= 4.5 for r in DEFAULT_ROBOTS)
