"""Recruitment ids and session ids out of the access log: each is logged as its pseudonym.

uvicorn's access log (the ``uvicorn.access`` logger) prints each request target with its query
string, e.g. ``GET /s/tasc-nav1?workerId=A1B2C3&assignmentId=...`` and ``/play/<session id>``. The
filter here rewrites the target before any handler formats it: the value of each recruitment
parameter (MTurk's and Prolific's) and every UUID in the target become ``p:`` + the keyed hash the
export uses (``services.export.pseudonym``), so a worker's log pseudonym is their
``participant_id`` in the export, and the same session reads the same across log lines.
"""

from __future__ import annotations

import logging
import re
from functools import lru_cache
from urllib.parse import unquote, unquote_plus

from teamstudy.core.worker_identity import PLATFORMS, normalized_id, platform_of_worker_param, worker_key
from teamstudy.services.export import pseudonym

__all__ = ["RECRUITMENT_PARAMS", "AccessLogScrubber", "install_access_log_scrubber", "scrub_target"]

# Matched without regard to case: a variant spelling is dropped too, not logged in clear.
RECRUITMENT_PARAMS = frozenset(
    name.lower() for name in (*(n for p in PLATFORMS.values() for n in p.id_params), "turkSubmitTo")
)
_UUID = re.compile(r"[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}", re.IGNORECASE)


def _alias(key: bytes, value: str) -> str:
    return "p:" + pseudonym(key, value)


def _as_exported(name: str, value: str) -> str:
    """A worker id as the export pseudonymizes it (its platform's spelling and namespace), so a
    worker's log pseudonym is their participant_id; other values as they are."""
    platform = platform_of_worker_param(name)
    if platform is None:
        return value
    try:
        return worker_key(platform, normalized_id(platform, value))
    except ValueError:
        return value


@lru_cache(maxsize=4096)
def scrub_target(target: str, key: bytes) -> str:
    """``target`` (path and query, as sent) with recruitment values and UUIDs as pseudonyms.

    Values are hashed as the app reads them (percent-decoded; UUIDs in lower case), so the
    pseudonym does not depend on how a client chose to encode the id. Remembered for the most
    recent targets: a participant's page sends the same one (``/api/sessions/<id>/events``) with
    every move, and the log line should cost next to nothing.
    """
    path, sep, query = target.partition("?")
    segments = []
    for segment in path.split("/"):
        plain = unquote(segment)
        segments.append(_alias(key, plain.lower()) if _UUID.fullmatch(plain) else segment)
    params = []
    for item in query.split("&") if sep else []:
        name, eq, value = item.partition("=")
        if eq and unquote_plus(name).lower() in RECRUITMENT_PARAMS:
            item = f"{name}={_alias(key, _as_exported(unquote_plus(name), unquote_plus(value)))}"
        params.append(item)
    scrubbed = "/".join(segments) + sep + "&".join(params)
    return _UUID.sub(lambda m: _alias(key, m[0].lower()), scrubbed)


class AccessLogScrubber(logging.Filter):
    """A filter for ``uvicorn.access`` that rewrites the request target in a record's arguments.

    uvicorn logs ``'%s - "%s %s HTTP/%s" %d'`` with ``(client, method, target, version, status)``;
    the record keeps that shape, so uvicorn's own formatter still works.
    """

    def __init__(self, key: bytes) -> None:
        super().__init__()
        self._key = key

    def filter(self, record: logging.LogRecord) -> bool:
        args = record.args
        if isinstance(args, tuple) and len(args) >= 3 and isinstance(args[2], str):
            record.args = (*args[:2], scrub_target(args[2], self._key), *args[3:])
        return True


def install_access_log_scrubber(key: bytes, logger_name: str = "uvicorn.access") -> AccessLogScrubber:
    """Put one scrubber on the access logger, replacing any installed before (each app built in a
    process would otherwise add one more)."""
    logger = logging.getLogger(logger_name)
    for old in [f for f in logger.filters if isinstance(f, AccessLogScrubber)]:
        logger.removeFilter(old)
    scrubber = AccessLogScrubber(key)
    logger.addFilter(scrubber)
    return scrubber
