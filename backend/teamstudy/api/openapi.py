"""The OpenAPI document, completed with what only the loaded studies know: the names a condition,
a goal and an action may take. (The bodies accept any short name; the service refuses one that the
session's study does not have with 422, so the document lists the names that can succeed.)"""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi

from teamstudy.services.catalog import StudyCatalog

__all__ = ["install_openapi"]


def _names(catalog: StudyCatalog) -> dict[tuple[str, str], list[str]]:
    """(model, field) -> the names it may take: conditions, and what each task's adapter says of
    its events (``event_names``: e.g. a move's action, a prediction's goal)."""
    names: dict[tuple[str, str], set[str]] = {("NewSession", "condition"): set()}
    for study_id, study in catalog.studies.items():
        names[("NewSession", "condition")].update(c.name for c in study.conditions)
        adapter = catalog.runtime_for_loaded(study_id).adapter
        for key, values in getattr(adapter, "event_names", dict)().items():
            names.setdefault(key, set()).update(values)
    return {key: sorted(values) for key, values in names.items()}


def _set_enum(prop: dict[str, Any], values: list[str]) -> None:
    """Give a property (perhaps ``anyOf: [string, null]``) its allowed strings."""
    for option in prop.get("anyOf", [prop]):
        if option.get("type") == "string":
            option["enum"] = values


def install_openapi(app: FastAPI, catalog: StudyCatalog) -> None:
    """Build the app's document once, on first request, with the catalog's names as enums."""

    def document() -> dict[str, Any]:
        if app.openapi_schema is None:
            schema = get_openapi(title=app.title, version=app.version, routes=app.routes,
                                 description=app.description)
            models = schema.get("components", {}).get("schemas", {})
            for (model, field), values in _names(catalog).items():
                if model in models:
                    _set_enum(models[model]["properties"][field], values)
            app.openapi_schema = schema
        return app.openapi_schema

    app.openapi = document  # type: ignore[method-assign]
