"""Runtime settings, read from the environment (and `.env`) by pydantic-settings."""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

from pydantic import Field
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
    # PostgreSQL's connection pool, per worker process. Each worker runs up to 40 requests at once
    # (anyio's thread pool), so 20 kept connections + 20 more at peak cover it without opening and
    # closing connections under load (the old 5 + 10 reopened ~2,000 connections in a 70 s test).
    # No pre-ping (a round trip before every checkout): a connection that a database restart
    # closed fails its request once and the pool drops it; connections are recycled after 30 min.
    db_pool_size: int = Field(20, ge=1, le=500)
    db_max_overflow: int = Field(20, ge=0, le=500)
    db_pool_recycle_s: int = Field(1800, ge=10)
    db_pool_pre_ping: bool = False
    studies_dir: Path = REPO_ROOT / "studies"
    cache_dir: Path = REPO_ROOT / "data" / "cache"
    host: str = "127.0.0.1"
    port: int = 8000
    # The researcher pages and API answer only with this token (a login form or a Bearer header);
    # unset, the researcher side is closed.
    researcher_token: str | None = None
    # ``?condition=NAME`` on a study link overrides assignment, for pilots. Off unless turned on
    # here or by ``teamstudy serve --pilot`` (the start-up banner then says so).
    allow_condition_override: bool = False
    # Clients holding this key (the CLI's ``simulate``) may set the fields that belong to the
    # server: ``simulated``, ``seed``, ``participant_id`` and a drag's ``drag_ms``. Unset, one is
    # generated once and kept in data/simulation.key, where a local ``simulate`` finds it.
    simulation_key: str | None = None
    # The only origins an MTurk ``turkSubmitTo`` may name (the completion form posts there).
    mturk_submit_origins: list[str] = ["https://www.mturk.com", "https://workersandbox.mturk.com"]
    # The sites that show a HIT's page in their frame: production workers use worker.mturk.com,
    # sandbox workers workersandbox.mturk.com (and www.mturk.com, the older worker site).
    mturk_frame_origins: list[str] = ["https://worker.mturk.com", "https://workersandbox.mturk.com",
                                      "https://www.mturk.com"]
    # The only hosts a Prolific completion URL may name (always https).
    prolific_completion_hosts: list[str] = ["app.prolific.com", "app.prolific.co"]
    # Participant routes refuse larger bodies with 413.
    max_body_bytes: int = 64 * 1024
    # Researcher login: after this many failures from one client address within the window, that
    # address is locked out for the window. The address comes from the trusted proxy header.
    login_max_failures: int = 5
    login_window_seconds: int = 900
    # The largest task a study may configure (estimated before anything is built): the defaults
    # let an 8-block tower through and refuse 9 blocks (tasks/task_size.py).
    max_task_states: int = 1_000_000
    max_task_memory_gib: float = 2.0
    # How long a researcher login cookie lasts.
    login_cookie_hours: int = 12
    # Prolific's API token (``teamstudy prolific``: Settings > API tokens on Prolific) and its API.
    prolific_token: str | None = None
    prolific_api_url: str = "https://api.prolific.com"
    # Key of the keyed hash that pseudonymizes recruitment ids in exports; unset, one is generated
    # once and kept in data/pseudonym.key.
    pseudonym_key: str | None = None

    def pseudonym_key_bytes(self) -> bytes:
        return (self.pseudonym_key or self._kept_secret("pseudonym.key")).encode()

    def simulation_key_value(self) -> str:
        return self.simulation_key or self._kept_secret("simulation.key")

    def _kept_secret(self, name: str) -> str:
        return _kept_secret(self.cache_dir.parent / name)


@lru_cache(maxsize=64)
def _kept_secret(path: Path) -> str:
    """A random secret generated once and kept (mode 600) at ``path``, read once per process:
    the simulation key is compared on every drop of a simulated tower step."""
    if not path.exists():
        import secrets

        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{secrets.token_hex(4)}.tmp")
        tmp.write_text(secrets.token_hex(32))
        tmp.chmod(0o600)
        try:
            os.link(tmp, path)  # atomic: two processes starting at once agree on one secret
        except FileExistsError:
            pass
        finally:
            tmp.unlink()
    return path.read_text().strip()


@lru_cache
def get_settings() -> Settings:
    return Settings()
