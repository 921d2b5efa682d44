"""How a load test's sessions are told apart: ``teamstudy loadtest`` gives each the participant id
``loadtest-<run>-<slot>-<n>`` (a field only the simulation key may set), so that every count and
export can leave them out unless asked for them."""

from __future__ import annotations

__all__ = ["LOADTEST_PREFIX", "is_loadtest"]

#: The participant id prefix of a load test's sessions.
LOADTEST_PREFIX = "loadtest-"


def is_loadtest(participant_id: str | None) -> bool:
    """Whether a session's participant id marks it as a load test's."""
    return bool(participant_id) and str(participant_id).startswith(LOADTEST_PREFIX)
