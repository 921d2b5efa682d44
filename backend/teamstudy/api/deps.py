"""Request dependencies as Annotated aliases.

They are ``async def``: FastAPI runs a plain ``def`` dependency in its thread pool, one hand-off
per dependency and request, and none of these blocks (the settings and the catalog are in
``app.state``, the simulation key is read once per process, and a database session connects only
when the endpoint, in the thread pool, first uses it).
"""

from __future__ import annotations

from collections.abc import AsyncIterator
from typing import Annotated

import hmac

from fastapi import Depends, Header, Request
from starlette.concurrency import run_in_threadpool
from sqlalchemy.orm import Session

from teamstudy.core.settings import Settings
from teamstudy.db.engine import session_factory
from teamstudy.services.catalog import StudyCatalog

__all__ = ["CatalogDep", "DbDep", "SettingsDep", "SimulationClientDep", "SIMULATION_KEY_HEADER"]

SIMULATION_KEY_HEADER = "X-Simulation-Key"


async def get_settings_of_app(request: Request) -> Settings:
    """The settings the app was built with (``create_app``). Not a dependency override: FastAPI
    rebuilds an overridden dependency's signature on every request."""
    return request.app.state.settings  # type: ignore[no-any-return]


async def get_db(request: Request) -> AsyncIterator[Session]:
    """A database session for the request. Closed after the endpoint: at once when it holds no
    connection (the endpoint committed or rolled back), in the thread pool when it still does (a
    rollback is a round trip to the database, which the event loop must not wait on)."""
    db = session_factory(request.app.state.settings.database_url)()
    try:
        yield db
    finally:
        if db.in_transaction():
            await run_in_threadpool(db.close)
        else:
            db.close()


async def get_catalog(request: Request) -> StudyCatalog:
    return request.app.state.catalog


SettingsDep = Annotated[Settings, Depends(get_settings_of_app)]
DbDep = Annotated[Session, Depends(get_db)]
CatalogDep = Annotated[StudyCatalog, Depends(get_catalog)]


async def holds_simulation_key(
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
