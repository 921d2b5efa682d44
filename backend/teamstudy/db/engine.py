"""Engine and session factory for the database named by DATABASE_URL."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from sqlalchemy import Engine, create_engine, event
from sqlalchemy.engine import make_url
from sqlalchemy.orm import Session, sessionmaker

__all__ = ["get_engine", "session_factory", "is_sqlite"]


def is_sqlite(url: str) -> bool:
    return make_url(url).get_backend_name() == "sqlite"


@lru_cache(maxsize=8)
def get_engine(url: str) -> Engine:
    """One pooled engine per URL. SQLite gets WAL, foreign keys and a generous busy timeout;
    PostgreSQL the pool the settings give (``DB_POOL_SIZE``, ``DB_MAX_OVERFLOW``,
    ``DB_POOL_RECYCLE_S``, ``DB_POOL_PRE_PING``), handing out the most recently used connection
    first so that idle ones can be recycled."""
    if is_sqlite(url):
        database = make_url(url).database
        if database and database != ":memory:":
            Path(database).parent.mkdir(parents=True, exist_ok=True)
        engine = create_engine(url, connect_args={"check_same_thread": False, "timeout": 30})

        @event.listens_for(engine, "connect")
        def _pragmas(dbapi_connection, _record) -> None:  # type: ignore[no-untyped-def]
            cursor = dbapi_connection.cursor()
            cursor.execute("PRAGMA journal_mode=WAL")
            cursor.execute("PRAGMA foreign_keys=ON")
            cursor.execute("PRAGMA synchronous=FULL")
            cursor.close()
            # Take the write lock when a transaction begins, so that two requests for one session
            # queue behind each other instead of failing on a lock upgrade.
            dbapi_connection.isolation_level = None

        @event.listens_for(engine, "begin")
        def _begin_immediate(connection) -> None:  # type: ignore[no-untyped-def]
            connection.exec_driver_sql("BEGIN IMMEDIATE")

        return engine
    from teamstudy.core.settings import get_settings

    settings = get_settings()
    return create_engine(url, pool_size=settings.db_pool_size, max_overflow=settings.db_max_overflow,
                         pool_recycle=settings.db_pool_recycle_s, pool_pre_ping=settings.db_pool_pre_ping,
                         pool_use_lifo=True)


@lru_cache(maxsize=8)
def session_factory(url: str) -> sessionmaker[Session]:
    """The session factory of ``url``'s engine, made once (a request used to build its own)."""
    return sessionmaker(get_engine(url), expire_on_commit=False)
