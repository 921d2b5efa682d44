"""MTurk HIT creation (botocore's Stubber: no network) and the platform links."""

from __future__ import annotations

import boto3
import pytest
from botocore.stub import ANY, Stubber

from teamstudy.core.settings import REPO_ROOT
from teamstudy.recruitment.links import study_links
from teamstudy.recruitment.mturk import HitRequest, create_hit, external_question, hit_parameters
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
