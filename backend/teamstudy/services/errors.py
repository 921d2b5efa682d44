"""Errors a service raises; the API maps each to an HTTP status."""

from __future__ import annotations

from typing import Any

__all__ = ["Conflict", "Forbidden", "InvalidRequest", "NotFound", "ServiceError", "TurnedAway"]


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
