"""Layers import downward only; algorithm code never imports web or database code."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from teamstudy.core.settings import REPO_ROOT

PACKAGE = REPO_ROOT / "backend" / "teamstudy"
ALGORITHMS = {"mdp", "planning", "tasks", "agents"}
# What each layer may import from teamstudy (besides itself).
ALLOWED = {
    "core": set(),
    "mdp": set(),
    "planning": {"mdp"},
    "tasks": {"mdp", "planning"},
    "agents": {"mdp", "planning", "tasks"},
    "study": {"mdp", "planning", "tasks", "agents", "core"},
    "db": {"core"},
    "services": {"mdp", "planning", "tasks", "agents", "study", "db", "core"},
    "api": {"services", "study", "db", "core"},
    "sim": {"study", "core", "main", "db", "services"},
    "recruitment": {"study", "core"},
    # Above the export: reads its CSVs; reaches tasks only through the registry's plug-ins.
    "analysis": {"tasks", "core"},
}
WEB_OR_DB = {"fastapi", "starlette", "sqlalchemy", "alembic", "uvicorn", "httpx", "jinja2", "psycopg"}


def imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return names


MODULES = sorted(p for p in PACKAGE.rglob("*.py") if p.parent != PACKAGE)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_imports_point_downward(path: Path) -> None:
    layer = path.relative_to(PACKAGE).parts[0]
    for name in imports(path):
        top = name.split(".")[0]
        if top == "teamstudy" and "." in name:
            target = name.split(".")[1]
            if target != layer:
                assert target in ALLOWED[layer], f"{layer} must not import teamstudy.{target}"
        if layer in ALGORITHMS:
            assert top not in WEB_OR_DB, f"algorithm layer {layer} imports {top}"
