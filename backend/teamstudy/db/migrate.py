"""Bring a database to the newest schema with the Alembic migrations."""

from __future__ import annotations

from alembic import command
from alembic.config import Config

from teamstudy.core.settings import REPO_ROOT

__all__ = ["alembic_config", "upgrade"]


def alembic_config(url: str) -> Config:
    config = Config(str(REPO_ROOT / "alembic.ini"))
    config.set_main_option("script_location", str(REPO_ROOT / "migrations"))
    config.set_main_option("sqlalchemy.url", url.replace("%", "%%"))
    return config


def upgrade(url: str) -> None:
    command.upgrade(alembic_config(url), "head")
