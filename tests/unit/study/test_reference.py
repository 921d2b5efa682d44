"""The study reference (docs/study-reference.md) and the JSON Schema (docs/study-schema.json) are
generated from the schema and kept in step with it; the schema checks what the loader checks."""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path

import jsonschema_rs
import pytest
import yaml

from teamstudy.agents.registry import AGENTS
from teamstudy.core.settings import REPO_ROOT
from teamstudy.study.reference import (
    REFERENCE_PATH, SCHEMA_PATH, KeyRow, reference_rows, study_json_schema, study_reference_markdown,
)
from teamstudy.study.schema import QUESTION_TYPES
from teamstudy.tasks.registry import PLUGINS

STUDIES = sorted((REPO_ROOT / "studies").glob("*.yaml"))


def test_the_committed_reference_is_the_generated_one() -> None:
    assert REFERENCE_PATH.read_text(encoding="utf-8") == study_reference_markdown(), (
        "docs/study-reference.md differs from the schema: run "
        "`teamstudy schema --markdown --out docs/study-reference.md` and commit it")


def test_the_committed_json_schema_is_the_generated_one() -> None:
    assert json.loads(SCHEMA_PATH.read_text(encoding="utf-8")) == study_json_schema(), (
        "docs/study-schema.json differs from the schema: run "
        "`teamstudy schema --json --out docs/study-schema.json` and commit it")


def _rows() -> dict[str, KeyRow]:
    return {f"{section}/{r.path}": r for section, rows in reference_rows().items() for r in rows}


@pytest.mark.parametrize(("key", "type_", "default", "bounds", "description", "example"), [
    # Read off schema.py by hand; the examples are the first shipped study (by file name) to use the key.
    ("study/assignment.per_cell", "integer", "50", "≥ 1", "target of included participants per cell (completed, no exclusion rule applied); the study closes when every cell has it", "20"),
    ("study/assignment.lease_minutes", "number", "30", "> 0; ≤ 10080",
     "an unfinished session holds its cell this long", "30"),
    ("study/trials.practice_trials", "integer", "0", "≥ 0; ≤ 10", None, "1"),
    ("study/id", "string", "required", "length ≤ 100; pattern `^[a-z0-9][a-z0-9_-]*$`", None,
     '"chaski-teaming"'),
    ("study/design", 'one of "between", "within"', "required", "", None, '"between"'),
    ("study/conditions[].robot.color", "string", "required", "pattern `^#[0-9a-fA-F]{6}$`", "#rrggbb", None),
    ("study/post_study.choices", "list of string or null", "null", "items ≥ 2", None,
     '["Manual", "Semi-autonomous", "Autonomous"]'),
    # A task's parameters, through the task registry (nav 1 is the first gridworld study by name).
    ("task: gridworld-v1/task.params.width", "integer", "required", "≥ 1", None, "10"),
    ("task: gridworld-v1/task.params.start", "[integer, integer]", "required", "", None, "[4, 1]"),
    ("task: gridworld-v1/task.params.step_cap", "integer", "60", "≥ 1", None, None),
    # A teammate's section, through the agent registry.
    ("agent: tasc/agent.solver.discount", "number", "0.9", "> 0; < 1", None, None),
    # The typed questions: the union in the study's table, each type's keys in a section of its own.
    ("study/quiz.questions", "list of mapping (by `type`: `single_choice`, `multiple_choice` or "
     "`number`; see below)", "required", "items ≥ 1; items ≤ 200", None, None),
    ("study/questionnaire.questions", "list of mapping (by `type`: `text`, `single_choice`, "
     "`multiple_choice` or `number`; see below)", "[]", "items ≤ 200", None, None),
    ("questions[] (type: single_choice)/questions[].type", '"single_choice"', "required", "", None,
     '"single_choice"'),
    ("questions[] (type: single_choice)/questions[].options[].label", "string", "required",
     "length ≥ 1; length ≤ 500", None, None),
    ("questions[] (type: multiple_choice)/questions[].correct", "list of integer or null", "null", "",
     None, None),
    ("questions[] (type: number)/questions[].unit", "string", '""', "length ≤ 40",
     'Shown after the field ("years", "minutes").', None),
    ("questions[] (type: text)/questions[].max_length", "integer or null", "null", "≥ 1; ≤ 5000", None,
     None),
])
def test_a_key_s_row(key: str, type_: str, default: str, bounds: str, description: str | None,
                     example: str | None) -> None:
    row = _rows()[key]
    assert row.type == type_
    assert row.default == default
    assert row.bounds == bounds
    if description is not None:
        assert row.description == description
    if example is not None:
        assert row.example == example


def test_every_registered_task_and_teammate_has_its_section() -> None:
    sections = reference_rows()
    assert [k for k in sections if k.startswith("task: ")] == [f"task: {t}" for t in PLUGINS]
    assert [k for k in sections if k.startswith("agent: ")] == [f"agent: {a}" for a in AGENTS]
    for task_id, task in PLUGINS.items():
        keys = {r.path.removeprefix("task.params.").split(".")[0].split("[")[0]
                for r in sections[f"task: {task_id}"]}
        assert keys == set(task.task_class.params_model.model_fields)


def test_every_question_type_has_its_section() -> None:
    sections = reference_rows()
    assert [k for k in sections if k.startswith("questions[] ")] == [
        f"questions[] (type: {t})" for t in QUESTION_TYPES]
    for kind, model in QUESTION_TYPES.items():
        rows = sections[f"questions[] (type: {kind})"]
        assert rows[0].path == "questions[].type" and rows[0].type == json.dumps(kind)
        keys = {r.path.removeprefix("questions[].").split(".")[0].split("[")[0] for r in rows}
        assert keys == set(model.model_fields)
    text = study_reference_markdown()
    # The quiz asks no free text: the text type's section says where it may be, without the quiz.
    assert ("An item of `questionnaire.questions` or `post_test[].questions` with `type: text`: "
            "its keys.") in text
    assert ("An item of `quiz.questions`, `questionnaire.questions` or `post_test[].questions` with "
            "`type: number`: its keys.") in text
    assert "- [`questions[]` with `type: single_choice`](#questions-with-type-single_choice)" in text


def test_every_key_is_described() -> None:
    missing = [f"{section}: {r.path}" for section, rows in reference_rows().items() for r in rows
               if not r.description]
    assert not missing, ("keys without a description (give the field a `#:` comment or a "
                         "description=): " + ", ".join(missing))


def test_the_markdown_shows_every_row() -> None:
    text = study_reference_markdown()
    for section, rows in reference_rows().items():
        for r in rows:
            assert f"| `{r.path}` |" in text, (section, r.path)
    assert "yaml-language-server: $schema=" in text


def _validator() -> jsonschema_rs.Validator:
    return jsonschema_rs.validator_for(study_json_schema())


@pytest.mark.parametrize("path", STUDIES, ids=[p.stem for p in STUDIES])
def test_every_shipped_study_fits_the_json_schema(path: Path) -> None:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    errors = [e.message for e in _validator().iter_errors(data)]
    assert errors == []


def test_the_json_schema_refuses_what_the_loader_refuses() -> None:
    nav1 = yaml.safe_load((REPO_ROOT / "studies" / "tasc-nav1.yaml").read_text(encoding="utf-8"))
    validator = _validator()
    assert validator.is_valid(nav1)
    typo = {**nav1, "assignmnet": {"per_cell": 10}}
    width = copy.deepcopy(nav1)
    width["task"]["params"]["width"] = 10.7
    per_cell = copy.deepcopy(nav1)
    per_cell["assignment"]["per_cell"] = 0
    solver = copy.deepcopy(nav1)
    solver["agent"]["solver"] = {"discount": 1.5}
    colour = copy.deepcopy(nav1)
    colour["conditions"][0]["robot"] = {"name": "R", "color": "red"}
    for bad in (typo, width, per_cell, solver, colour):
        assert not validator.is_valid(bad)


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "teamstudy.cli", "schema", *args], cwd=REPO_ROOT,
                          capture_output=True, text=True, timeout=120)


def test_the_command_writes_both_forms(tmp_path: Path) -> None:
    out = _cli("--markdown", "--out", str(tmp_path / "ref.md"))
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "ref.md").read_text(encoding="utf-8") == study_reference_markdown()
    out = _cli("--json")
    assert out.returncode == 0 and json.loads(out.stdout) == study_json_schema()


def test_the_command_refuses_a_folder_that_is_not_there(tmp_path: Path) -> None:
    out = _cli("--json", "--out", str(tmp_path / "nowhere" / "schema.json"))
    assert out.returncode == 2
    target, folder = tmp_path / "nowhere" / "schema.json", tmp_path / "nowhere"
    assert out.stderr.strip() == f"teamstudy: cannot write {target}: no folder {folder}"
    assert _cli().returncode == 2  # --markdown or --json is required (argparse's one-line usage)
