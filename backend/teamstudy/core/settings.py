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
    # The researcher pages and API answer only with this token (a login form or a Bearer header);
    # unset, the researcher side is closed.
    researcher_token: str | None = None
    # ``?condition=NAME`` on a study link overrides assignment (for pilots and development). Turn it
    # off in production so that a participant cannot pick a condition.
    allow_condition_override: bool = True
    # Key of the keyed hash that pseudonymizes recruitment ids in exports; unset, one is generated
    # once and kept in data/pseudonym.key.
    pseudonym_key: str | None = None

    def pseudonym_key_bytes(self) -> bytes:
        if self.pseudonym_key:
            return self.pseudonym_key.encode()
        path = self.cache_dir.parent / "pseudonym.key"
        if not path.exists():
            import secrets

            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(secrets.token_hex(32))
            path.chmod(0o600)
        return path.read_text().strip().encode()


@lru_cache
def get_settings() -> Settings:
    return Settings()
