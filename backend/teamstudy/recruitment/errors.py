"""The ways a recruitment request fails, each said in one line for the researcher."""

from __future__ import annotations

__all__ = ["InsecureURL", "InvalidHitRequest", "MTurkError", "ProlificError", "RecruitmentError"]


class RecruitmentError(Exception):
    """A recruitment request cannot go ahead; the message is one line the CLI prints as is."""


class InsecureURL(RecruitmentError, ValueError):
    """A link meant for a recruitment platform is not https (http is for this machine only)."""


class InvalidHitRequest(RecruitmentError, ValueError):
    """A HIT's reward, assignments or URL are not something MTurk accepts."""


class MTurkError(RecruitmentError):
    """MTurk cannot be reached or refused the request (no credentials, a refused HIT)."""


class ProlificError(RecruitmentError):
    """Prolific cannot be reached or refused the request (no token, a refused approval)."""
