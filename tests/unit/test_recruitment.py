"""MTurk HIT creation (botocore's Stubber: no network) and the platform links."""

from __future__ import annotations

from pathlib import Path

import boto3
import pytest
from botocore.stub import ANY, Stubber

from teamstudy.core.settings import REPO_ROOT
from teamstudy.recruitment.errors import InsecureURL, InvalidHitRequest, MTurkError
from teamstudy.recruitment.links import direct_link, platform_links, study_links
from teamstudy.recruitment.mturk import (
    SANDBOX_ENDPOINT,
    HitRequest,
    create_hit,
    external_question,
    hit_parameters,
    mturk_client,
)
from teamstudy.study.loader import load_study

STUDY = load_study(REPO_ROOT / "studies" / "tasc-nav1.yaml")


def test_create_hit_posts_an_external_question() -> None:
    client = boto3.client("mturk", region_name="us-east-1", aws_access_key_id="x", aws_secret_access_key="y")
    request = HitRequest(url="https://study.example.org/s/tasc-nav1", reward="1.50", assignments=9)
    expected = hit_parameters(STUDY, request)
    assert "<ExternalURL>https://study.example.org/s/tasc-nav1</ExternalURL>" in expected["Question"]
    assert expected["MaxAssignments"] == 9 and expected["Reward"] == "1.50"
    quals = {q["QualificationTypeId"]: q for q in expected["QualificationRequirements"]}
    assert quals["000000000000000000L0"]["IntegerValues"] == [85]  # the paper: >= 85% approval
    assert quals["00000000000000000071"]["LocaleValues"] == [{"Country": "US"}]
    with Stubber(client) as stub:
        stub.add_response("create_hit", {"HIT": {"HITId": "HIT123", "HITTypeId": "T9", "HITGroupId": "G7"}},
                          {**expected, "Question": ANY})
        assert create_hit(client, STUDY, request) == {"hit_id": "HIT123", "hit_type_id": "T9", "group_id": "G7"}
        stub.assert_no_pending_responses()


def test_external_question_escapes_the_url_and_refuses_http() -> None:
    assert "&amp;" in external_question("https://x.org/s/a?b=1&c=2", 800)
    with pytest.raises(ValueError, match="https"):
        hit_parameters(STUDY, HitRequest(url="http://x.org/s/a", reward="1.00", assignments=1))


def test_links() -> None:
    links = study_links(STUDY, "https://study.example.org/")
    assert links["direct"] == "https://study.example.org/s/tasc-nav1"
    assert links["prolific_study_url"].endswith(
        "?PROLIFIC_PID={{%PROLIFIC_PID%}}&STUDY_ID={{%STUDY_ID%}}&SESSION_ID={{%SESSION_ID%}}")


@pytest.mark.parametrize("url", [
    "https://study.example.org", "https://study.example.org:8443/", "http://127.0.0.1:8000",
    "http://127.0.0.2", "http://localhost:8000", "http://[::1]:8000",
])
def test_platform_links_take_https_or_this_machine(url: str) -> None:
    links = study_links(STUDY, url)
    assert links["mturk_external_question"] == f"{url.rstrip('/')}/s/tasc-nav1"


@pytest.mark.parametrize("url", [
    "http://study.example.org", "http://192.168.1.20:8000", "http://localhost.example.org",
    "http://10.0.0.1",
])
def test_platform_links_refuse_plain_http_elsewhere(url: str) -> None:
    with pytest.raises(InsecureURL, match="need an https base URL") as info:
        platform_links(STUDY, url)
    assert "\n" not in str(info.value)
    with pytest.raises(InsecureURL):
        study_links(STUDY, url)


def test_a_lab_link_may_be_http() -> None:
    assert direct_link(STUDY, "http://192.168.1.20:8000/") == "http://192.168.1.20:8000/s/tasc-nav1"
    for url in ("study.example.org", "ftp://study.example.org"):
        with pytest.raises(InsecureURL, match="must look like https://"):
            direct_link(STUDY, url)


@pytest.mark.parametrize("reward", ["abc", "1.505", "0", "0.00", "-1", "1e3", "1,50", ""])
def test_hit_parameters_refuse_a_reward_that_is_not_dollars_and_cents(reward: str) -> None:
    with pytest.raises(InvalidHitRequest, match="--reward must be US dollars"):
        hit_parameters(STUDY, HitRequest(url="https://x.org/s/a", reward=reward, assignments=1))


@pytest.mark.parametrize("reward", ["1.50", "1", "0.5", "12.00"])
def test_hit_parameters_pass_a_reward_as_given(reward: str) -> None:
    assert hit_parameters(STUDY, HitRequest(url="https://x.org/s/a", reward=reward,
                                            assignments=1))["Reward"] == reward


def no_aws_credentials(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    for name in ("AWS_ACCESS_KEY_ID", "AWS_SECRET_ACCESS_KEY", "AWS_SESSION_TOKEN", "AWS_PROFILE",
                 "AWS_DEFAULT_PROFILE", "AWS_CONTAINER_CREDENTIALS_RELATIVE_URI",
                 "AWS_CONTAINER_CREDENTIALS_FULL_URI", "AWS_WEB_IDENTITY_TOKEN_FILE"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("AWS_SHARED_CREDENTIALS_FILE", str(tmp_path / "none"))
    monkeypatch.setenv("AWS_CONFIG_FILE", str(tmp_path / "none"))
    monkeypatch.setenv("AWS_EC2_METADATA_DISABLED", "true")


def test_mturk_client_says_when_there_are_no_credentials(monkeypatch: pytest.MonkeyPatch,
                                                        tmp_path: Path) -> None:
    no_aws_credentials(monkeypatch, tmp_path)
    with pytest.raises(MTurkError, match="^no AWS credentials: set AWS_ACCESS_KEY_ID and "
                                         "AWS_SECRET_ACCESS_KEY"):
        mturk_client(sandbox=True)
    monkeypatch.setenv("AWS_ACCESS_KEY_ID", "x")
    monkeypatch.setenv("AWS_SECRET_ACCESS_KEY", "y")
    assert mturk_client(sandbox=True).meta.endpoint_url == SANDBOX_ENDPOINT


def test_create_hit_says_in_one_line_what_mturk_refused() -> None:
    client = boto3.client("mturk", region_name="us-east-1", aws_access_key_id="x",
                          aws_secret_access_key="y")
    request = HitRequest(url="https://study.example.org/s/tasc-nav1", reward="1.50", assignments=9)
    with Stubber(client) as stub:
        stub.add_client_error("create_hit", "RequestError",
                              "This Requester has insufficient funds\nin their account.")
        with pytest.raises(MTurkError) as info:
            create_hit(client, STUDY, request)
    assert str(info.value) == ("MTurk refused the HIT: This Requester has insufficient funds in "
                               "their account.")


def study_with(recruitment: dict, tmp_path: Path):  # type: ignore[no-untyped-def]
    """tasc-nav1 with more recruitment keys, loaded as a study file is."""
    import yaml

    data = yaml.safe_load((REPO_ROOT / "studies" / "tasc-nav1.yaml").read_text())
    data["recruitment"] = {**data["recruitment"], **recruitment}
    path = tmp_path / "nav1.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_study(path)


def test_the_hit_settings_come_from_the_study(tmp_path: Path) -> None:
    study = study_with({"mturk": {
        "title": "A robot game (10 minutes)", "keywords": ["robot", "game"], "reward": "2.25",
        "assignments": 12, "countries": ["US", "CA", "GB"], "min_approval_percent": 95,
        "lifetime_hours": 24, "duration_minutes": 45, "auto_approve_days": 1.5, "frame_height": 0,
    }}, tmp_path)
    params = hit_parameters(study, HitRequest(url="https://x.org/s/tasc-nav1"))
    assert {k: params[k] for k in ("Title", "Keywords", "Reward", "MaxAssignments", "LifetimeInSeconds",
                                   "AssignmentDurationInSeconds", "AutoApprovalDelayInSeconds")} == {
        "Title": "A robot game (10 minutes)", "Keywords": "robot, game", "Reward": "2.25",
        "MaxAssignments": 12, "LifetimeInSeconds": 86400, "AssignmentDurationInSeconds": 2700,
        "AutoApprovalDelayInSeconds": 129600}
    assert "<FrameHeight>0</FrameHeight>" in params["Question"]
    assert params["QualificationRequirements"] == [
        {"QualificationTypeId": "00000000000000000071", "Comparator": "In",
         "LocaleValues": [{"Country": "US"}, {"Country": "CA"}, {"Country": "GB"}],
         "ActionsGuarded": "DiscoverPreviewAndAccept"},
        {"QualificationTypeId": "000000000000000000L0", "Comparator": "GreaterThanOrEqualTo",
         "IntegerValues": [95], "ActionsGuarded": "DiscoverPreviewAndAccept"}]
    # The command line's reward and assignments win over the study's.
    assert hit_parameters(study, HitRequest(url="https://x.org/s/a", reward="3.00", assignments=2))[
        "Reward"] == "3.00"
    anyone = study_with({"mturk": {"countries": [], "min_approval_percent": 0}}, tmp_path)
    assert hit_parameters(anyone, HitRequest(url="https://x.org/s/a", reward="1.00", assignments=1))[
        "QualificationRequirements"] == []


def test_the_defaults_are_the_paper_s_and_a_study_without_them_keeps_its_hash() -> None:
    params = hit_parameters(STUDY, HitRequest(url="https://x.org/s/a", reward="1.50", assignments=9))
    assert (params["LifetimeInSeconds"], params["AssignmentDurationInSeconds"],
            params["AutoApprovalDelayInSeconds"], params["Keywords"]) == (
        72 * 3600, 3600, 3 * 86400, "research, robot, game, study")
    assert "mturk" not in STUDY.recruitment.model_dump() and "bonus" not in STUDY.recruitment.model_dump()
    with pytest.raises(InvalidHitRequest, match="^no reward: give --reward"):
        hit_parameters(STUDY, HitRequest(url="https://x.org/s/a", assignments=9))
    with pytest.raises(InvalidHitRequest, match="^no assignments: give --assignments"):
        hit_parameters(STUDY, HitRequest(url="https://x.org/s/a", reward="1.50"))


@pytest.mark.parametrize(("key", "value", "message"), [
    ("reward", "abc", "String should match pattern"),
    ("reward", "0.00", "must be more than 0"),
    ("countries", ["usa"], "String should match pattern"),
    ("min_approval_percent", 101, "less than or equal to 100"),
    ("lifetime_hours", 9000, "less than or equal to 8760"),
    ("auto_approve_days", 31, "less than or equal to 30"),
    ("title", "x" * 129, "at most 128 characters"),
    ("assignments", 0, "greater than or equal to 1"),
    ("lifetime", 3, "unknown key 'lifetime'; did you mean 'lifetime_hours'"),
])
def test_hit_settings_out_of_mturk_s_bounds_are_refused(key: str, value: object, message: str,
                                                        tmp_path: Path) -> None:
    from teamstudy.study.loader import StudyError

    with pytest.raises(StudyError, match=message) as info:
        study_with({"mturk": {key: value}}, tmp_path)
    assert f"recruitment.mturk.{key}" in str(info.value)


def test_review_and_bonus_keys_are_checked(tmp_path: Path) -> None:
    from teamstudy.study.loader import StudyError

    study = study_with({"review": {"reject_for": ["wrong_completion_code"]},
                        "bonus": {"measure": "reward", "per_unit": "0.01", "cap": "1.00"}}, tmp_path)
    assert study.recruitment.review_rules.reject_for == ["wrong_completion_code"]
    assert study.recruitment.bonus is not None and study.recruitment.bonus.cap == "1.00"
    assert STUDY.recruitment.review_rules.reject_for == []  # default: reject for nothing
    with pytest.raises(StudyError, match="recruitment.review.reject_for"):
        study_with({"review": {"reject_for": ["slow"]}}, tmp_path)
    with pytest.raises(StudyError, match="at least 100 characters"):
        study_with({"review": {"reject_feedback": "No."}}, tmp_path)
    with pytest.raises(StudyError, match="recruitment.bonus.cap"):
        study_with({"bonus": {"measure": "reward", "per_unit": "0.01"}}, tmp_path)
