"""The participant routes' JSON: pydantic-core's, with what FastAPI's own serialization wrote for
numbers JSON has no word for (null), so that a browser's JSON.parse never meets NaN."""

from __future__ import annotations

from datetime import datetime, timezone

from teamstudy.api.responses import FastJSONResponse


def test_the_reply_renders_as_fastapi_did() -> None:
    body = FastJSONResponse({"a": float("nan"), "b": float("inf"), "c": -float("inf"), "d": 1.5,
                             "e": datetime(2026, 12, 17, 6, 0, tzinfo=timezone.utc), "f": "é"}).body
    assert body == '{"a":null,"b":null,"c":null,"d":1.5,"e":"2026-12-17T06:00:00Z","f":"é"}'.encode()
