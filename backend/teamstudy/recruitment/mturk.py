"""Posting a study to Mechanical Turk as an ExternalQuestion HIT (boto3)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any
from xml.sax.saxutils import escape

from teamstudy.study.schema import StudyConfig

__all__ = ["HitRequest", "SANDBOX_ENDPOINT", "create_hit", "external_question", "hit_parameters"]

SANDBOX_ENDPOINT = "https://mturk-requester-sandbox.us-east-1.amazonaws.com"
# The paper's eligibility: US residents with at least an 85% approval rating.
LOCALE_QUALIFICATION = "00000000000000000071"
APPROVAL_QUALIFICATION = "000000000000000000L0"


@dataclass(frozen=True)
class HitRequest:
    url: str
    reward: str
    assignments: int
    frame_height: int = 900
    lifetime_hours: float = 72.0
    duration_minutes: float = 60.0
    auto_approve_days: float = 3.0
    min_approval_percent: int = 85


def external_question(url: str, frame_height: int) -> str:
    return (
        '<ExternalQuestion xmlns="http://mechanicalturk.amazonaws.com/AWSMechanicalTurkDataSchemas/'
        '2006-07-14/ExternalQuestion.xsd">'
        f"<ExternalURL>{escape(url)}</ExternalURL><FrameHeight>{frame_height}</FrameHeight>"
        "</ExternalQuestion>"
    )


def hit_parameters(study: StudyConfig, request: HitRequest) -> dict[str, Any]:
    if not request.url.startswith("https://"):
        raise ValueError("MTurk shows only https:// external questions")
    if request.assignments < 1:
        raise ValueError("--assignments must be at least 1")
    return {
        "Title": study.title,
        "Description": " ".join(study.description.split()) or study.title,
        "Keywords": "research, robot, game, study",
        "Reward": request.reward,
        "MaxAssignments": request.assignments,
        "LifetimeInSeconds": int(request.lifetime_hours * 3600),
        "AssignmentDurationInSeconds": int(request.duration_minutes * 60),
        "AutoApprovalDelayInSeconds": int(request.auto_approve_days * 86400),
        "Question": external_question(request.url, request.frame_height),
        "RequesterAnnotation": study.id,
        "QualificationRequirements": [
            {"QualificationTypeId": LOCALE_QUALIFICATION, "Comparator": "EqualTo",
             "LocaleValues": [{"Country": "US"}], "ActionsGuarded": "DiscoverPreviewAndAccept"},
            {"QualificationTypeId": APPROVAL_QUALIFICATION, "Comparator": "GreaterThanOrEqualTo",
             "IntegerValues": [request.min_approval_percent], "ActionsGuarded": "DiscoverPreviewAndAccept"},
        ],
    }


def mturk_client(*, sandbox: bool) -> Any:
    import boto3

    kwargs: dict[str, Any] = {"region_name": "us-east-1"}
    if sandbox:
        kwargs["endpoint_url"] = SANDBOX_ENDPOINT
    return boto3.client("mturk", **kwargs)


def create_hit(client: Any, study: StudyConfig, request: HitRequest) -> dict[str, str]:
    """Create the HIT; returns its id and group id."""
    response = client.create_hit(**hit_parameters(study, request))
    hit = response["HIT"]
    return {"hit_id": hit["HITId"], "hit_type_id": hit.get("HITTypeId", ""), "group_id": hit.get("HITGroupId", "")}
