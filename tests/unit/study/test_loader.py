"""Study files: the shipped studies hold the paper's parameters; errors name file, line and path."""

from __future__ import annotations

from pathlib import Path

import pytest

from teamstudy.core.settings import REPO_ROOT
from teamstudy.study.loader import StudyError, config_hash, load_studies, load_study

GOOD = (REPO_ROOT / "studies" / "tasc-nav1.yaml").read_text()


def test_shipped_studies_hold_the_papers_parameters() -> None:
    studies = load_studies(REPO_ROOT / "studies")
    nav1, nav2 = studies["tasc-nav1"], studies["tasc-nav2"]
    assert nav1.design == "between" and nav2.design == "within"
    assert [tuple(g["cell"]) for g in nav1.task.params["goals"]] == [(0, 4), (9, 5), (2, 9), (8, 9)]
    assert [tuple(g["cell"]) for g in nav2.task.params["goals"]] == [(9, 1), (9, 5), (9, 8)]
    assert nav2.task.params["obstacles"] == []
    weights = {c.name: (c.weights.value, c.weights.effort, c.weights.legibility) for c in nav1.conditions}
    assert weights == {"value": (1.0, 0.0, 0.0), "equal": (0.333, 0.333, 0.333), "legibility": (0.1, 0.1, 0.8)}
    weights2 = {c.name: (c.weights.value, c.weights.effort, c.weights.legibility) for c in nav2.conditions}
    assert weights2 == {"value": (1.0, 0.0, 0.0), "legibility": (0.7, 0.0, 0.3)}
    assert nav2.task.params["costs"] == {"idle": -1, "cardinal": -1, "diagonal": -2}
    assert nav1.agent.solver.discount == 0.9 and nav1.agent.solver.epsilon == 0.01
    assert nav1.agent.effort == {"idle": 0.0, "cardinal": 0.5, "diagonal": 0.9}
    assert nav2.agent.robot_knows_goal and not nav2.task.participant_knows_goal


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "x.yaml"
    path.write_text(text)
    return path


def test_weights_error_names_line_and_path(tmp_path: Path) -> None:
    bad = GOOD.replace("weights: {value: 0.1, effort: 0.1, legibility: 0.8}",
                       "weights: {value: 0.3, effort: 0.1, legibility: 0.8}")
    path = write(tmp_path, bad)
    line = next(i for i, l in enumerate(bad.splitlines(), 1) if "value: 0.3, effort: 0.1" in l)
    with pytest.raises(StudyError) as exc:
        load_study(path)
    assert str(exc.value) == f"{path}:{line} conditions[2].weights: weights must sum to 1 (got 1.2)"


def test_every_error_is_reported(tmp_path: Path) -> None:
    # Issue 7 point 14: schema and task-parameter problems come back together, in line order, each
    # at its own line (before, only the schema error was reported, and a task error at "params:").
    bad = GOOD.replace("design: between", "design: sideways").replace("start: [4, 1]", "start: [40, 1]")
    lines = bad.splitlines()
    with pytest.raises(StudyError) as exc:
        load_study(write(tmp_path, bad))
    found = [(p.line, p.path, p.message) for p in exc.value.problems]
    assert found == [
        (lines.index("design: sideways") + 1, "design", "Input should be 'between' or 'within' (got 'sideways')"),
        (lines.index("    start: [40, 1]") + 1, "task.params.start",
         "(40, 1) is outside the 10x10 grid (x from 0 to 9, y from 0 to 9)"),
    ]


def test_equal_weights_within_tolerance_are_accepted() -> None:
    assert load_study(REPO_ROOT / "studies" / "tasc-nav1.yaml").condition("equal").weights.value == 0.333


def test_config_hash_is_stable_and_content_based() -> None:
    assert config_hash({"a": 1, "b": [1, 2]}) == config_hash({"b": [1, 2], "a": 1})
    assert config_hash({"a": 1}) != config_hash({"a": 2})
