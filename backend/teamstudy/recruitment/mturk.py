"""Posting a study to Mechanical Turk as an ExternalQuestion HIT (boto3)."""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from decimal import Decimal
from typing import Any
from xml.etree import ElementTree
from xml.sax.saxutils import escape

from teamstudy.recruitment.errors import InsecureURL, InvalidHitRequest, MTurkError
from teamstudy.recruitment.payments import BonusPlan, Ledger, Outcome, open_action
from teamstudy.recruitment.review import Decision
from teamstudy.recruitment.roster import Submission
from teamstudy.study.level_view import neutral_config
from teamstudy.study.schema import Bonus, Review, StudyConfig

__all__ = [
    "SANDBOX_ENDPOINT", "HitRequest", "create_hit", "external_question", "hit_parameters",
    "list_submissions", "mturk_client", "pay_bonuses", "review", "submitted_code",
]

SANDBOX_ENDPOINT = "https://mturk-requester-sandbox.us-east-1.amazonaws.com"
# The paper's eligibility: US residents with at least an 85% approval rating.
LOCALE_QUALIFICATION = "00000000000000000071"
APPROVAL_QUALIFICATION = "000000000000000000L0"


@dataclass(frozen=True)
class HitRequest:
    """What the command line gives for a HIT: its URL, and the reward and assignments when they
    override the study's ``recruitment.mturk`` (every other setting comes from the study)."""

    url: str
    reward: str | None = None
    assignments: int | None = None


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
    hit = study.recruitment.hit
    if not request.url.startswith("https://"):
        raise InsecureURL(f"MTurk shows only https:// external questions (got {request.url})")
    reward = request.reward if request.reward is not None else hit.reward
    if reward is None:
        raise InvalidHitRequest("no reward: give --reward (US dollars, such as 1.50) or set "
                                "recruitment.mturk.reward in the study")
    if not re.fullmatch(r"\d+(\.\d{1,2})?", reward) or Decimal(reward) <= 0:
        raise InvalidHitRequest(f"--reward must be US dollars per assignment, such as 1.50 "
                                f"(got {reward!r})")
    assignments = request.assignments if request.assignments is not None else hit.assignments
    if assignments is None:
        raise InvalidHitRequest("no assignments: give --assignments or set "
                                "recruitment.mturk.assignments in the study")
    if assignments < 1:
        raise InvalidHitRequest("--assignments must be at least 1")
    qualifications: list[dict[str, Any]] = []
    if hit.countries:
        qualifications.append({
            "QualificationTypeId": LOCALE_QUALIFICATION,
            "Comparator": "EqualTo" if len(hit.countries) == 1 else "In",
            "LocaleValues": [{"Country": c} for c in hit.countries],
            "ActionsGuarded": "DiscoverPreviewAndAccept"})
    if hit.min_approval_percent > 0:
        qualifications.append({
            "QualificationTypeId": APPROVAL_QUALIFICATION, "Comparator": "GreaterThanOrEqualTo",
            "IntegerValues": [hit.min_approval_percent], "ActionsGuarded": "DiscoverPreviewAndAccept"})
    # A worker reads the listing before having a level: the study's neutral wording.
    study = neutral_config(study)
    hit = study.recruitment.hit
    description = hit.description or " ".join(study.description.split()) or study.title
    return {
        "Title": hit.title or study.title,
        "Description": description,
        "Keywords": ", ".join(hit.keywords),
        "Reward": reward,
        "MaxAssignments": assignments,
        "LifetimeInSeconds": int(hit.lifetime_hours * 3600),
        "AssignmentDurationInSeconds": int(hit.duration_minutes * 60),
        "AutoApprovalDelayInSeconds": int(hit.auto_approve_days * 86400),
        "Question": external_question(request.url, hit.frame_height),
        "RequesterAnnotation": study.id,
        "QualificationRequirements": qualifications,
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
    params = hit_parameters(study, request)
    response = _call(client, "create_hit", "MTurk refused the HIT", **params)
    hit = response["HIT"]
    return {"hit_id": hit["HITId"], "hit_type_id": hit.get("HITTypeId", ""), "group_id": hit.get("HITGroupId", "")}


class _Refused(MTurkError):
    """MTurk answered and refused the request (nothing was done)."""


def _call(client: Any, operation: str, refused: str, **params: Any) -> Any:
    """One MTurk request, its failures said in one line.

    Raises
    ------
    MTurkError
        No credentials, or MTurk unreachable (EndpointConnectionError, a timeout: the request
        may or may not have arrived).
    _Refused
        MTurk answered with an error (a ClientError): nothing was done.
    """
    from botocore.exceptions import BotoCoreError, ClientError, NoCredentialsError

    try:
        return getattr(client, operation)(**params)
    except NoCredentialsError as exc:
        raise MTurkError(NO_CREDENTIALS) from exc
    except ClientError as exc:
        message = exc.response.get("Error", {}).get("Message") or str(exc)
        raise _Refused(f"{refused}: {' '.join(message.split())}") from exc
    except BotoCoreError as exc:
        raise MTurkError(f"the request to MTurk failed: {' '.join(str(exc).split())}") from exc


#: The assignment statuses list asks for: all three, to show what was already reviewed.
ASSIGNMENT_STATUSES = ["Submitted", "Approved", "Rejected"]
#: The name of the completion form's code field (frontend/templates/complete.html).
CODE_FIELD = "completionCode"


def submitted_code(answer: str | None) -> str | None:
    """The completion code in an assignment's Answer (QuestionFormAnswers XML), or None."""
    if not answer:
        return None
    try:
        root = ElementTree.fromstring(answer)
    except ElementTree.ParseError:
        return None
    for node in root.iter():
        if node.tag.rsplit("}", 1)[-1] != "Answer":
            continue
        fields = {child.tag.rsplit("}", 1)[-1]: (child.text or "") for child in node}
        if fields.get("QuestionIdentifier") == CODE_FIELD:
            return fields.get("FreeText", "").strip() or None
    return None


def list_submissions(client: Any, hit_ids: Sequence[str]) -> list[Submission]:
    """Every assignment of the HITs, page by page (ListAssignmentsForHIT, 100 a page).

    Raises
    ------
    MTurkError
        When MTurk cannot be reached or refuses (an unknown HIT id).
    """
    out = []
    for hit_id in hit_ids:
        params: dict[str, Any] = {"HITId": hit_id, "MaxResults": 100, "AssignmentStatuses": ASSIGNMENT_STATUSES}
        while True:
            page = _call(client, "list_assignments_for_hit", f"MTurk refused to list HIT {hit_id}", **params)
            for a in page.get("Assignments", []):
                out.append(Submission(
                    id=a["AssignmentId"], worker_id=a["WorkerId"], group_id=a.get("HITId", hit_id),
                    status=a["AssignmentStatus"], code=submitted_code(a.get("Answer")),
                    submitted_at=_iso(a.get("SubmitTime")), reviewable=a["AssignmentStatus"] == "Submitted",
                    approved=a["AssignmentStatus"] == "Approved"))
            if not page.get("NextToken"):
                break
            params["NextToken"] = page["NextToken"]
    return out


def _iso(value: Any) -> str:
    return value.isoformat() if hasattr(value, "isoformat") else str(value or "")


def review(client: Any, decisions: Sequence[Decision], rules: Review, ledger: Ledger, *,
           study_id: str, sandbox: bool) -> list[Outcome]:
    """Approve or reject each decided assignment once (ApproveAssignment / RejectAssignment),
    recorded in the ledger before and after.

    Raises
    ------
    MTurkError
        When MTurk cannot be reached: the run stops there, the current row left pending.
    """
    out = []
    for d in decisions:
        sub = d.submission
        token, state = open_action(ledger, study_id=study_id, platform="mturk", sandbox=sandbox,
                                   submission=sub, session_id=d.session_id, kind="review",
                                   action=d.action, reason=";".join(d.grounds))
        if state is not None and state[0] == "done":
            out.append(Outcome(sub.id, sub.worker_id, d.action, "already"))
            continue
        try:
            if d.action == "approve":
                _call(client, "approve_assignment", "MTurk refused the approval",
                      AssignmentId=sub.id, RequesterFeedback=rules.approve_feedback)
            else:
                _call(client, "reject_assignment", "MTurk refused the rejection",
                      AssignmentId=sub.id, RequesterFeedback=rules.reject_feedback)
        except _Refused as exc:
            ledger.settle(token, "failed", message=str(exc)[:1000])
            out.append(Outcome(sub.id, sub.worker_id, d.action, "failed", str(exc)))
            continue
        ledger.settle(token, "done")
        out.append(Outcome(sub.id, sub.worker_id, d.action, "done", ";".join(d.grounds)))
    return out


def pay_bonuses(client: Any, plans: Sequence[BonusPlan], rule: Bonus, ledger: Ledger, *,
                study_id: str, sandbox: bool) -> list[Outcome]:
    """Send each planned bonus once (SendBonus with a UniqueRequestToken per participant).

    A bonus already ``paid`` in the ledger is skipped; one left ``pending`` or ``failed`` by an
    earlier run is first looked up in MTurk's ListBonusPayments for the assignment (found: it is
    recorded paid, not sent) and otherwise resent with the same token.

    Raises
    ------
    MTurkError
        When MTurk cannot be reached: the run stops there, the current row left pending.
    """
    out = []
    for plan in plans:
        sub = plan.submission
        token, state = open_action(ledger, study_id=study_id, platform="mturk", sandbox=sandbox,
                                   submission=sub, session_id=plan.session_id, kind="bonus",
                                   action="bonus", amount=str(plan.amount), reason=rule.reason)
        if state is not None and state[0] == "paid":
            out.append(Outcome(sub.id, sub.worker_id, "bonus", "already", str(plan.amount)))
            continue
        if state is not None:  # an earlier run stopped before it knew: ask MTurk
            listed = _call(client, "list_bonus_payments", "MTurk refused to list bonuses",
                           AssignmentId=sub.id)
            if listed.get("BonusPayments"):
                ledger.settle(token, "paid", message="found in ListBonusPayments")
                out.append(Outcome(sub.id, sub.worker_id, "bonus", "already", str(plan.amount)))
                continue
        try:
            _call(client, "send_bonus", "MTurk refused the bonus", WorkerId=sub.worker_id,
                  BonusAmount=str(plan.amount), AssignmentId=sub.id, Reason=rule.reason,
                  UniqueRequestToken=token)
        except _Refused as exc:
            if "UniqueRequestToken" in str(exc):  # MTurk has this token's payment already
                ledger.settle(token, "paid", message=str(exc)[:1000])
                out.append(Outcome(sub.id, sub.worker_id, "bonus", "already", str(plan.amount)))
            else:
                ledger.settle(token, "failed", message=str(exc)[:1000])
                out.append(Outcome(sub.id, sub.worker_id, "bonus", "failed", str(exc)))
            continue
        ledger.settle(token, "paid")
        out.append(Outcome(sub.id, sub.worker_id, "bonus", "paid", str(plan.amount)))
    return out
