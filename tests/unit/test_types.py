"""mypy passes on the algorithm layers (mdp, tasks, agents) and the analysis, every function annotated."""

from __future__ import annotations

import subprocess
import sys

from teamstudy.core.settings import REPO_ROOT


def test_algorithm_layers_type_check() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "mypy", "--config-file", str(REPO_ROOT / "pyproject.toml"),
         "teamstudy/mdp", "teamstudy/tasks", "teamstudy/agents", "teamstudy/analysis"],
        cwd=REPO_ROOT / "backend", capture_output=True, text=True, timeout=600,
    )
    assert result.returncode == 0, result.stdout + result.stderr
