"""Solved MDPs are cached on disk by configuration hash: a restart does not solve again."""

from __future__ import annotations

import numpy as np
import pytest

from teamstudy.core.settings import REPO_ROOT
from teamstudy.study import runtime as runtime_module
from teamstudy.study.loader import load_study
from teamstudy.study.runtime import StudyRuntime


def test_solutions_are_cached_by_configuration(tmp_path, monkeypatch) -> None:
    study = load_study(REPO_ROOT / "studies" / "tasc-nav1.yaml")
    first = StudyRuntime(study, tmp_path)
    files = list(tmp_path.glob("solutions-*.npz"))
    assert len(files) == 1

    def no_solving(*_args, **_kwargs):
        raise AssertionError("solved again despite the cache")

    monkeypatch.setattr(runtime_module, "solve_goals", no_solving)
    second = StudyRuntime(study, tmp_path)
    assert np.array_equal(first.goal_values, second.goal_values)
    assert second.solutions["A"].iterations == first.solutions["A"].iterations
    # Another configuration (here another discount) is another file, solved afresh.
    changed = study.model_copy(update={"agent": study.agent.model_copy(
        update={"solver": study.agent.solver.model_copy(update={"discount": 0.8})})})
    with pytest.raises(AssertionError, match="solved again"):
        StudyRuntime(changed, tmp_path)
