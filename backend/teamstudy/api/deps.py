"""Request dependencies as Annotated aliases."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Annotated

import hmac

from fastapi import Depends, Header, Request
from sqlalchemy.orm import Session

from teamstudy.core.settings import Settings, get_settings
from teamstudy.db.engine import session_factory
from teamstudy.services.catalog import StudyCatalog

__all__ = ["CatalogDep", "DbDep", "SettingsDep", "SimulationClientDep", "SIMULATION_KEY_HEADER"]

SIMULATION_KEY_HEADER = "X-Simulation-Key"


def get_db(settings: Annotated[Settings, Depends(get_settings)]) -> Iterator[Session]:
    db = session_factory(settings.database_url)()
    try:
        yield db
    finally:
        db.close()


def get_catalog(request: Request) -> StudyCatalog:
    return request.app.state.catalog


SettingsDep = Annotated[Settings, Depends(get_settings)]
DbDep = Annotated[Session, Depends(get_db)]
CatalogDep = Annotated[StudyCatalog, Depends(get_catalog)]


def holds_simulation_key(
    settings: SettingsDep,
    x_simulation_key: Annotated[
        str | None, Header(max_length=200, description="simulation clients only (the CLI's simulate)")
    ] = None,
) -> bool:
    """True when the request carries the simulation key (settings.simulation_key_value())."""
    if not x_simulation_key:
        return False
    expected = settings.simulation_key_value()
    return hmac.compare_digest(x_simulation_key.encode("utf-8", "surrogateescape"), expected.encode())


SimulationClientDep = Annotated[bool, Depends(holds_simulation_key)]
