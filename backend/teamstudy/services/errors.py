"""Errors a service raises; the API maps each to an HTTP status."""

from __future__ import annotations

from typing import Any

__all__ = ["Conflict", "Forbidden", "InvalidRequest", "NotFound", "ServiceError", "StudyUnavailable", "TurnedAway"]


class ServiceError(Exception):
    status_code = 400

    def __init__(self, message: str, state: dict[str, Any] | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.state = state


class NotFound(ServiceError):
    status_code = 404


class Conflict(ServiceError):
    """The request does not fit the session's current state (stale step index, finished trial)."""

    status_code = 409


class InvalidRequest(ServiceError):
    """The request is well-formed but not allowed (an illegal move, an unknown condition)."""

    status_code = 422


class TurnedAway(ServiceError):
    """A worker id that already took part in this study (or its group) and may not again, or
    whose session is under way and this entry cannot prove it is theirs."""

    status_code = 403

    def __init__(self, message: str, heading: str = "You have already taken part") -> None:
        super().__init__(message)
        self.heading = heading


class Forbidden(ServiceError):
    """The request sets something this client may not (a field that belongs to the server)."""

    status_code = 403


class StudyUnavailable(ServiceError):
    """A study that takes no new participant now: every cell has its target of included
    participants (``full``, 410 Gone: for good), every place left is held by a participant under
    way (``held``, 503 with Retry-After: a place may free up), or the researcher paused it
    (``paused``, 503 with Retry-After). Participants already under way are never refused."""

    status_code = 410

    def __init__(self, reason: str, message: str, heading: str, status_code: int,
                 retry_after: int | None = None) -> None:
        super().__init__(message)
        self.reason = reason
        self.heading = heading
        self.status_code = status_code
        self.retry_after = retry_after

    @classmethod
    def full(cls, title: str) -> StudyUnavailable:
        return cls("full", f"“{title}” has all the participants it needs, so it has closed. Thank "
                   "you for your interest! No session was started for you. If you came from "
                   "Mechanical Turk or Prolific, please return the task.",
                   "This study is full", 410)

    @classmethod
    def held(cls, title: str) -> StudyUnavailable:
        return cls("held", f"Every place in “{title}” is taken by a participant who is taking "
                   "part right now. A place may free up if one of them stops: please try again "
                   "later (in half an hour or so). No session was started for you.",
                   "This study is full for now", 503, retry_after=1800)

    @classmethod
    def paused(cls, title: str) -> StudyUnavailable:
        return cls("paused", f"The researcher has paused “{title}” for a while, so it cannot "
                   "be started just now. Please try again later. No session was started for you. "
                   "If you came from Mechanical Turk or Prolific and cannot wait, please return "
                   "the task.",
                   "This study is paused", 503, retry_after=3600)
