"""Load and validate study YAML, reporting every error with its file, line and YAML path.

``teamstudy validate`` and the server (``StudyCatalog.from_directory``, which ``teamstudy serve``
runs before it starts) both call :func:`load_study` through :func:`load_studies` or directly, so
they accept and refuse the same files with the same messages. The checks, in order:

1. the file is UTF-8 YAML with a mapping at the top, and its aliases stay under a cap
   (``yaml_source``); these stop the file, the rest are all reported together;
2. no key appears twice in a mapping (``yaml_source``);
3. the schema, with every task's parameters checked by the task's own strict model (``schema``);
4. the task's estimated size is within :class:`~teamstudy.tasks.task_size.TaskLimits`, checked
   before the task is built: a task too big to solve is refused, naming its size.

Problems come back in line order.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from teamstudy.study.problems import StudyError, StudyProblem, format_path
from teamstudy.study.schema import StudyConfig, TaskConfig
from teamstudy.study.validation_messages import located_messages
from teamstudy.study.yaml_source import line_of, read_study_yaml
from teamstudy.tasks.registry import build_task, estimate_size
from teamstudy.core.settings import get_settings
from teamstudy.tasks.task_size import GIB, TaskLimits

__all__ = [
    "StudyError", "StudyProblem", "canonical_json", "config_hash", "load_studies", "load_study",
]


def canonical_json(data: Any) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def config_hash(config: dict[str, Any]) -> str:
    """A short content hash that names one resolved configuration."""
    return hashlib.sha256(canonical_json(config).encode()).hexdigest()[:16]


def settings_task_limits() -> TaskLimits:
    """The task size limit of the settings (MAX_TASK_STATES, MAX_TASK_MEMORY_GIB), which
    ``validate`` and ``serve`` both read."""
    settings = get_settings()
    return TaskLimits(max_states=settings.max_task_states,
                      max_memory_bytes=int(settings.max_task_memory_gib * GIB))


def load_study(path: Path | str, *, limits: TaskLimits | None = None) -> StudyConfig:
    """Parse and validate one study file; raises StudyError listing every problem, in line order.

    ``limits`` bounds the task's size (states and memory to build and solve it); by default the
    settings' limit (``settings_task_limits``).
    """
    path = Path(path)
    name = str(path)
    source = read_study_yaml(path)

    def problem(loc: tuple[Any, ...], message: str) -> StudyProblem:
        return StudyProblem(name, line_of(source.node, loc), format_path(loc), message)

    problems = list(source.problems)
    study: StudyConfig | None = None
    try:
        study = StudyConfig.model_validate(source.data)
    except ValidationError as exc:
        problems += [problem(loc, message) for loc, message in located_messages(exc, StudyConfig)]
    task = study.task if study is not None else _valid_task(source.data.get("task"))
    if task is not None:
        size = estimate_size(task.type, task.params)
        too_big = (limits or settings_task_limits()).problem(size)
        if too_big is not None:
            problems.append(problem(("task", "params", *size.where), too_big))
        elif study is not None:
            try:  # the parameter models have checked everything the task checks; a last guard
                build_task(task.type, task.params)
            except ValueError as exc:
                problems.append(problem(("task", "params"), str(exc)))
    if problems:
        raise StudyError(sorted(problems, key=lambda p: p.line or 0))
    assert study is not None
    return study


def _valid_task(data: Any) -> TaskConfig | None:
    """The task section on its own, when it is valid although the study is not: its size is
    checked all the same, so that every problem is reported at once."""
    try:
        return TaskConfig.model_validate(data)
    except ValidationError:
        return None


STUDY_SUFFIXES = (".yaml", ".yml")


def load_studies(directory: Path, *, limits: TaskLimits | None = None) -> dict[str, StudyConfig]:
    """Every ``*.yaml`` (or ``*.yml``) study in ``directory`` by id; raises StudyError listing all
    problems of all files (file by file, each in line order)."""
    return load_study_files(sorted(p for p in directory.iterdir() if p.suffix in STUDY_SUFFIXES),
                            limits=limits)


def load_study_files(paths: list[Path], *, limits: TaskLimits | None = None) -> dict[str, StudyConfig]:
    """The given study files by id, as the server loads them: a study id used twice is an error."""
    studies: dict[str, StudyConfig] = {}
    first_file: dict[str, Path] = {}
    problems: list[StudyProblem] = []
    for path in paths:
        try:
            study = load_study(path, limits=limits)
        except StudyError as exc:
            problems.extend(exc.problems)
            continue
        if study.id in studies:
            problems.append(StudyProblem(str(path), None, "id",
                                         f"study id {study.id!r} is used twice (also in {first_file[study.id]})"))
        first_file.setdefault(study.id, path)
        studies[study.id] = study
    if problems:
        raise StudyError(problems)
    return studies
