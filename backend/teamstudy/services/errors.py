"""Errors a service raises; the API maps each to an HTTP status."""

from __future__ import annotations

from typing import Any

__all__ = ["Conflict", "InvalidRequest", "NotFound", "ServiceError", "TurnedAway"]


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
    """A worker id that already took part in this study (or its group) and may not again."""

    status_code = 403
