"""What is wrong with a study file: each problem with its file, line and YAML path."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

__all__ = ["StudyError", "StudyProblem", "format_path"]


@dataclass(frozen=True)
class StudyProblem:
    """One problem in one study file; ``line`` is 1-based, None where no line applies."""

    file: str
    line: int | None
    path: str
    message: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line else self.file
        return f"{where} {self.path}: {self.message}" if self.path else f"{where} {self.message}"


class StudyError(ValueError):
    """A study file is invalid; ``problems`` lists every error found, in file and line order."""

    def __init__(self, problems: Sequence[StudyProblem]) -> None:
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


def format_path(loc: Sequence[Any]) -> str:
    """A pydantic location as the YAML path a researcher reads: ``conditions[2].weights``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out
