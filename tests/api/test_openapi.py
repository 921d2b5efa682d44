"""The OpenAPI document tells the truth (issue 7, point 10): schemathesis generates requests for
every operation from the document, on both databases, with and without the researcher token, and
every answer must be a documented status, content type and body; no server errors."""

from __future__ import annotations

import pytest
import schemathesis
from hypothesis import HealthCheck, Phase, given, settings as hypothesis_settings
from schemathesis.checks import (
    content_type_conformance,
    not_a_server_error,
    response_schema_conformance,
    status_code_conformance,
)

from teamstudy.tasks.registry import PLUGINS
from teamstudy.main import create_app

TOKEN = "s3cret-token"
# Bounded: enough examples per operation to reach every branch of its validation, few enough that
# the whole run (about 20 operations, two databases, two clients) takes well under a minute.
EXAMPLES = 30
CHECKS = [not_a_server_error, status_code_conformance, content_type_conformance, response_schema_conformance]


@pytest.mark.parametrize("who", ["anonymous", "researcher"])
def test_every_answer_is_documented(settings, catalog, who) -> None:  # type: ignore[no-untyped-def]
    """Every operation, EXAMPLES generated requests each (schemathesis's pytest plugin does not
    run under pytest 9 yet, so the operations are looped over here)."""
    app = create_app(settings.model_copy(update={"researcher_token": TOKEN}), catalog)
    api = schemathesis.openapi.from_asgi("/openapi.json", app)
    headers = {"Authorization": f"Bearer {TOKEN}"} if who == "researcher" else {}
    failures: list[str] = []
    operations = [result.ok() for result in api.get_all_operations()]
    assert len(operations) >= 19

    for operation in operations:
        @given(case=operation.as_strategy())
        @hypothesis_settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
                             suppress_health_check=list(HealthCheck), phases=[Phase.generate])
        def call(case) -> None:  # type: ignore[no-untyped-def]
            case.call_and_validate(headers=headers, checks=CHECKS)

        try:
            call()
        except Exception as exc:  # noqa: BLE001 - every operation's failure is reported at the end
            failures.append(f"{operation.label}: {exc}")
    assert not failures, "\n\n".join(failures)


def test_the_document_names_errors_and_choices(client) -> None:
    doc = client.get("/openapi.json").json()
    error = doc["components"]["schemas"]["ErrorBody"]["properties"]["detail"]
    assert error["type"] == "string"
    create = doc["paths"]["/api/studies/{study_id}/sessions"]["post"]["responses"]
    assert sorted(create) == ["201", "403", "404", "410", "413", "422", "503"]  # 410: the study is full
    assert create["422"]["content"]["application/json"]["schema"]["$ref"].endswith("/ErrorBody")
    move = doc["paths"]["/api/sessions/{session_id}/events"]["post"]["responses"]
    assert "409" in move and "HTTPValidationError" not in str(doc)
    start = doc["paths"]["/s/{study_id}/start"]["post"]["responses"]
    assert "303" in start and "text/html" in start["403"]["content"]
    zipped = doc["paths"]["/api/researcher/export.zip"]["get"]["responses"]["200"]["content"]
    assert list(zipped) == ["application/zip"]
    models = doc["components"]["schemas"]
    assert "idle" in models["MoveEvent"]["properties"]["action"]["enum"]
    assert models["PredictEvent"]["properties"]["goal"]["enum"] == ["A", "B", "C", "D"]  # the tower asks none
    # One route takes every task's events, told apart by their type.
    body = doc["paths"]["/api/sessions/{session_id}/events"]["post"]["requestBody"]["content"]["application/json"]["schema"]
    variants = {ref["$ref"].rsplit("/", 1)[-1] for ref in body["oneOf"]}
    assert {"MoveEvent", "PredictEvent", "PressEvent", "DropEvent"} <= variants
    assert len(variants) == sum(len(p.events) for p in PLUGINS.values())
    assert models["DropEvent"]["properties"]["type"]["const"] == "drop"
    condition = models["NewSession"]["properties"]["condition"]["anyOf"][0]
    assert condition["enum"] == ["autonomous", "effort", "equal", "explicit", "implicit", "legibility", "manual", "semi",
                                 "value"]
