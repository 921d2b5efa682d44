"""docker-compose.yml runs PostgreSQL, the migration, then the app with several workers.

(`docker-compose -f docker-compose.yml config -q` validates it where docker-compose is installed;
no Docker engine runs here.)"""

from __future__ import annotations

import re

import yaml

from teamstudy.core.settings import REPO_ROOT


def test_compose_file() -> None:
    compose = yaml.safe_load((REPO_ROOT / "docker-compose.yml").read_text())
    services = compose["services"]
    assert services["db"]["image"].startswith("postgres:15")
    assert "teamstudy migrate" in services["migrate"]["command"]
    assert services["migrate"]["depends_on"]["db"]["condition"] == "service_healthy"
    app = services["app"]
    assert app["depends_on"]["migrate"]["condition"] == "service_completed_successfully"
    workers = int(re.search(r"--workers (\d+)", app["command"]).group(1))
    assert workers > 1
    assert app["environment"]["DATABASE_URL"].startswith("postgresql+psycopg://")
