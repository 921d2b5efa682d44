"""Posting a study to Mechanical Turk as an ExternalQuestion HIT (boto3)."""

from __future__ import annotations

import re
from dataclasses import dataclass
from decimal import Decimal
from typing import Any
from xml.sax.saxutils import escape

from teamstudy.recruitment.errors import InsecureURL, InvalidHitRequest, MTurkError
from teamstudy.study.schema import StudyConfig

__all__ = [
    "SANDBOX_ENDPOINT", "HitRequest", "create_hit", "external_question", "hit_parameters",
    "mturk_client",
]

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
    """The CreateHIT parameters for a study.

    Raises
    ------
    InsecureURL
        When the URL is not https: MTurk shows only https external questions, loopback included.
    InvalidHitRequest
        When the reward is not an amount of dollars and cents, or there is no assignment.
    """
    if not request.url.startswith("https://"):
        raise InsecureURL(f"MTurk shows only https:// external questions (got {request.url})")
    if not re.fullmatch(r"\d+(\.\d{1,2})?", request.reward) or Decimal(request.reward) <= 0:
        raise InvalidHitRequest(f"--reward must be US dollars per assignment, such as 1.50 "
                                f"(got {request.reward!r})")
    if request.assignments < 1:
        raise InvalidHitRequest("--assignments must be at least 1")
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


NO_CREDENTIALS = (
    "no AWS credentials: set AWS_ACCESS_KEY_ID and AWS_SECRET_ACCESS_KEY (or AWS_PROFILE) to a "
    "requester account's key"
)


def mturk_client(*, sandbox: bool) -> Any:
    """A boto3 MTurk client (the requester sandbox when ``sandbox``).

    Raises
    ------
    MTurkError
        When boto3 finds no credentials; found before any request is sent.
    """
    import boto3

    session = boto3.Session()
    if session.get_credentials() is None:
        raise MTurkError(NO_CREDENTIALS)
    kwargs: dict[str, Any] = {"region_name": "us-east-1"}
    if sandbox:
        kwargs["endpoint_url"] = SANDBOX_ENDPOINT
    return session.client("mturk", **kwargs)


def create_hit(client: Any, study: StudyConfig, request: HitRequest) -> dict[str, str]:
    """Create the HIT; returns its id and group id.

    Raises
    ------
    InsecureURL, InvalidHitRequest
        From ``hit_parameters``, before anything is sent.
    MTurkError
        When the request fails (MTurk unreachable, a parameter refused) or MTurk refuses the HIT.
    """
    from botocore.exceptions import BotoCoreError, ClientError, NoCredentialsError

    params = hit_parameters(study, request)
    try:
        response = client.create_hit(**params)
    except NoCredentialsError as exc:
        raise MTurkError(NO_CREDENTIALS) from exc
    except ClientError as exc:
        message = exc.response.get("Error", {}).get("Message") or str(exc)
        raise MTurkError(f"MTurk refused the HIT: {' '.join(message.split())}") from exc
    except BotoCoreError as exc:
        raise MTurkError(f"the request to MTurk failed: {' '.join(str(exc).split())}") from exc
    hit = response["HIT"]
    return {"hit_id": hit["HITId"], "hit_type_id": hit.get("HITTypeId", ""), "group_id": hit.get("HITGroupId", "")}
