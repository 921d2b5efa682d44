"""The loaded studies, and one runnable StudyRuntime per configuration hash."""

from __future__ import annotations

import threading
from pathlib import Path
from typing import Any

from sqlalchemy.orm import Session

from teamstudy.db.models import ConfigSnapshot
from teamstudy.study.loader import config_hash, load_studies
from teamstudy.study.runtime import StudyRuntime
from teamstudy.study.schema import COMPILED, StudyConfig
from teamstudy.tasks.registry import plugin

__all__ = ["StudyCatalog", "snapshot_of"]


def snapshot_of(study: StudyConfig) -> dict[str, Any]:
    """The resolved configuration a session runs with (defaults filled in), as JSON data, with what
    its task adds under ``compiled`` (e.g. a compiled plan; nothing for most tasks, whose snapshot
    is the study alone)."""
    extras = plugin(study.task.type).snapshot_extras(study.task.params)
    return {**study.model_dump(mode="json"), **({COMPILED: extras} if extras else {})}


class StudyCatalog:
    """Studies by id, as read from YAML at start-up; runtimes are built lazily and shared."""

    def __init__(self, studies: dict[str, StudyConfig], cache_dir: Path | None = None) -> None:
        self.studies = studies
        self.cache_dir = cache_dir
        self._runtimes: dict[str, StudyRuntime] = {}
        self._lock = threading.Lock()
        self.hashes = {sid: config_hash(snapshot_of(s)) for sid, s in studies.items()}

    @classmethod
    def from_directory(cls, directory: Path, cache_dir: Path | None = None) -> StudyCatalog:
        return cls(load_studies(directory), cache_dir)

    def warm(self) -> None:
        """Solve every loaded study's MDPs now rather than on the first participant's request."""
        for sid, study in self.studies.items():
            self._runtime(self.hashes[sid], study)

    def _runtime(self, digest: str, study: StudyConfig) -> StudyRuntime:
        with self._lock:
            runtime = self._runtimes.get(digest)
            if runtime is None:
                runtime = self._runtimes[digest] = StudyRuntime(study, self.cache_dir)
            return runtime

    def runtime_for_loaded(self, study_id: str) -> StudyRuntime:
        return self._runtime(self.hashes[study_id], self.studies[study_id])

    def runtime_for(self, db: Session, digest: str) -> StudyRuntime:
        """The runtime of a stored snapshot: a session keeps the configuration it started with."""
        with self._lock:
            runtime = self._runtimes.get(digest)
        if runtime is not None:
            return runtime
        snapshot = db.get(ConfigSnapshot, digest)
        if snapshot is None:
            raise LookupError(f"configuration {digest} is not stored")
        return self._runtime(digest, StudyConfig.from_snapshot(snapshot.config))
