"""Runtime settings, read from the environment (and `.env`) by pydantic-settings."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from pydantic_settings import BaseSettings, SettingsConfigDict

__all__ = ["REPO_ROOT", "Settings", "get_settings"]

REPO_ROOT = Path(__file__).resolve().parents[3]


class Settings(BaseSettings):
    """Where the data live and where the server listens.

    ``DATABASE_URL`` names the database (default: the embedded SQLite file ``data/teamstudy.db``);
    ``STUDIES_DIR`` the folder of study YAML files; ``CACHE_DIR`` where solved MDPs are kept;
    ``HOST``/``PORT`` the listening address.
    """

    model_config = SettingsConfigDict(env_file=".env", extra="ignore")

    database_url: str = f"sqlite:///{REPO_ROOT / 'data' / 'teamstudy.db'}"
    studies_dir: Path = REPO_ROOT / "studies"
    cache_dir: Path = REPO_ROOT / "data" / "cache"
    host: str = "127.0.0.1"
    port: int = 8000


@lru_cache
def get_settings() -> Settings:
    return Settings()
