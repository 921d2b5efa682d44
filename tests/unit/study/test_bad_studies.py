"""Issue 7 point 15: ``teamstudy validate`` and the server's loader agree on every bad study file.

``bad_studies/`` holds one file per rule (points 12-14, the Prolific completion URL, the database's
column widths). Each file's header says what must be reported: ``# expect: LINE PATH: FRAGMENT``,
one line per problem in report order (``-`` where no line or path applies). Every file goes
through ``teamstudy validate`` (one subprocess for all of them) and through
``StudyCatalog.from_directory`` on a directory holding only that file; both must report exactly
those problems, with the same text, and neither a traceback. A few also go through
``teamstudy serve``, which must refuse to start (exit 2) with the same messages.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from teamstudy.core.settings import REPO_ROOT
from teamstudy.services.catalog import StudyCatalog
from teamstudy.study.loader import StudyError, StudyProblem

BAD_STUDIES = Path(__file__).parent / "bad_studies"
FILES = sorted(BAD_STUDIES.glob("*.yaml"))
EXPECT = re.compile(rb"^# expect: (\d+|-) (\S+): (.+)$", re.MULTILINE)


@dataclass(frozen=True)
class Expected:
    line: int | None
    path: str
    fragment: str


def expectations(path: Path) -> list[Expected]:
    """The ``# expect:`` lines of a bad study file (read as bytes: one file is not UTF-8)."""
    return [
        Expected(None if line == b"-" else int(line), "" if where == b"-" else where.decode(), fragment.decode())
        for line, where, fragment in EXPECT.findall(path.read_bytes())
    ]


def copy_alone(path: Path, tmp_path: Path) -> Path:
    """``path`` copied into a directory of its own (the server loads a whole directory)."""
    directory = tmp_path / path.stem
    directory.mkdir()
    return Path(shutil.copy(path, directory / path.name))


def catalog_problems(copy: Path) -> list[StudyProblem]:
    with pytest.raises(StudyError) as exc:
        StudyCatalog.from_directory(copy.parent)
    return exc.value.problems


def run_cli(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "teamstudy.cli", *args], cwd=REPO_ROOT, capture_output=True, text=True,
        env={**os.environ, **(env or {})}, timeout=300,
    )


def test_the_corpus_has_a_file_per_rule() -> None:
    assert len(FILES) >= 30
    for path in FILES:
        assert expectations(path), f"{path.name} says nothing about what it expects"


def test_validate_and_the_server_report_the_same_problems(tmp_path: Path) -> None:
    copies = [copy_alone(path, tmp_path) for path in FILES]
    # One validate run for every file: it prints each invalid file's problems in argument order.
    validate = run_cli("validate", *map(str, copies))
    assert validate.returncode == 1
    assert "Traceback" not in validate.stderr + validate.stdout
    assert validate.stdout == ""  # no file is valid
    reported: list[str] = []
    for path, copy in zip(FILES, copies, strict=True):
        problems = catalog_problems(copy)
        found = [(p.line, p.path, p.message) for p in problems]
        wanted = expectations(path)
        assert len(found) == len(wanted), (path.name, found)
        for (line, where, message), expected in zip(found, wanted, strict=True):
            assert (line, where) == (expected.line, expected.path), (path.name, found)
            assert expected.fragment in message, (path.name, found)
        assert all(p.file == str(copy) for p in problems)
        reported.append(str(StudyError(problems)))
    assert validate.stderr == "".join(f"{text}\n" for text in reported)


@pytest.mark.parametrize("name", ["p13_tower_too_big", "p13_alias_bomb", "p12_unknown_param_goal_rewrad"])
def test_serve_refuses_to_start(name: str, tmp_path: Path) -> None:
    copy = copy_alone(BAD_STUDIES / f"{name}.yaml", tmp_path)
    out = run_cli("serve", env={"STUDIES_DIR": str(copy.parent), "DATABASE_URL": f"sqlite:///{tmp_path / 'x.db'}"})
    assert out.returncode == 2
    assert "Traceback" not in out.stderr
    assert "refusing to start, a study is invalid" in out.stderr
    assert str(StudyError(catalog_problems(copy))) in out.stderr
