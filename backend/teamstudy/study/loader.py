"""Load and validate study YAML, reporting each error with its file, line and YAML path."""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from teamstudy.study.schema import StudyConfig
from teamstudy.tasks.gridworld.task import expand_costs
from teamstudy.tasks.registry import build_task

__all__ = ["StudyError", "StudyProblem", "config_hash", "load_study", "load_studies", "canonical_json"]


@dataclass(frozen=True)
class StudyProblem:
    file: str
    line: int | None
    path: str
    message: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line else self.file
        return f"{where} {self.path}: {self.message}" if self.path else f"{where} {self.message}"


class StudyError(ValueError):
    """A study file is invalid; ``problems`` lists every error found."""

    def __init__(self, problems: list[StudyProblem]) -> None:
        self.problems = problems
        super().__init__("\n".join(str(p) for p in problems))


def _format_path(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def _line_of(node: yaml.Node | None, loc: tuple[Any, ...]) -> int | None:
    """1-based line of the deepest YAML node that ``loc`` reaches."""
    line = node.start_mark.line + 1 if node is not None else None
    for part in loc:
        if isinstance(node, yaml.MappingNode):
            match = next((v for k, v in node.value if k.value == str(part)), None)
        elif isinstance(node, yaml.SequenceNode) and isinstance(part, int) and part < len(node.value):
            match = node.value[part]
        else:
            match = None
        if match is None:
            break
        node = match
        line = node.start_mark.line + 1
    return line


def canonical_json(data: Any) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def config_hash(config: dict[str, Any]) -> str:
    """A short content hash that names one resolved configuration."""
    return hashlib.sha256(canonical_json(config).encode()).hexdigest()[:16]


def load_study(path: Path | str) -> StudyConfig:
    """Parse and validate one study file; raises StudyError listing every problem."""
    path = Path(path)
    name = str(path)
    try:
        text = path.read_text(encoding="utf-8")
        node = yaml.compose(text)
        data = yaml.safe_load(text)
    except OSError as exc:
        raise StudyError([StudyProblem(name, None, "", f"cannot read: {exc.strerror}")]) from exc
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = mark.line + 1 if mark else None
        raise StudyError([StudyProblem(name, line, "", f"not valid YAML: {exc}")]) from exc
    if not isinstance(data, dict):
        raise StudyError([StudyProblem(name, 1, "", "a study file must be a YAML mapping")])
    try:
        study = StudyConfig.model_validate(data)
    except ValidationError as exc:
        problems = []
        for err in exc.errors():
            loc = tuple(p for p in err["loc"] if p not in ("function-after",))
            message = err["msg"].removeprefix("Value error, ")
            problems.append(StudyProblem(name, _line_of(node, loc), _format_path(loc), message))
        raise StudyError(problems) from exc
    problems = []
    try:
        build_task(study.task.type, study.task.params)
    except (KeyError, TypeError, ValueError) as exc:
        loc = ("task", "params")
        problems.append(StudyProblem(name, _line_of(node, loc), _format_path(loc), _task_message(exc)))
    try:
        if study.agent.effort is not None:
            expand_costs(study.agent.effort)
    except ValueError as exc:
        loc = ("agent", "effort")
        problems.append(StudyProblem(name, _line_of(node, loc), _format_path(loc), str(exc)))
    if problems:
        raise StudyError(problems)
    return study


def _task_message(exc: Exception) -> str:
    if isinstance(exc, KeyError):
        return f"missing parameter {exc.args[0]!r}"
    return str(exc)


def load_studies(directory: Path) -> dict[str, StudyConfig]:
    """Every ``*.yaml`` study in ``directory`` by id; raises StudyError listing all problems."""
    studies: dict[str, StudyConfig] = {}
    problems: list[StudyProblem] = []
    for path in sorted(directory.glob("*.yaml")):
        try:
            study = load_study(path)
        except StudyError as exc:
            problems.extend(exc.problems)
            continue
        if study.id in studies:
            problems.append(StudyProblem(str(path), None, "id", f"study id {study.id!r} is used twice"))
        studies[study.id] = study
    if problems:
        raise StudyError(problems)
    return studies
