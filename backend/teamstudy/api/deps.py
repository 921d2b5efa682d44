"""Request dependencies as Annotated aliases."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Annotated

from fastapi import Depends, Request
from sqlalchemy.orm import Session

from teamstudy.core.settings import Settings, get_settings
from teamstudy.db.engine import session_factory
from teamstudy.services.catalog import StudyCatalog

__all__ = ["CatalogDep", "DbDep", "SettingsDep"]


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
