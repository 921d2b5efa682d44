"""TASC's solved MDPs are cached on disk by configuration: a restart does not solve again."""

from __future__ import annotations

import numpy as np
import pytest

from teamstudy.agents.tasc import solutions as solutions_module
from teamstudy.core.settings import REPO_ROOT
from teamstudy.study.loader import load_study
from teamstudy.study.runtime import StudyRuntime


def _values(runtime: StudyRuntime) -> np.ndarray:
    return next(iter(runtime.agents.values())).goal_values


def test_solutions_are_cached_by_configuration(tmp_path, monkeypatch) -> None:
    study = load_study(REPO_ROOT / "studies" / "tasc-nav1.yaml")
    first = StudyRuntime(study, tmp_path)
    files = list(tmp_path.glob("solutions-*.npz"))
    assert len(files) == 1

    def no_solving(*_args, **_kwargs):
        raise AssertionError("solved again despite the cache")

    monkeypatch.setattr(solutions_module, "solve_goals", no_solving)
    second = StudyRuntime(study, tmp_path)
    assert np.array_equal(_values(first), _values(second))
    # Every condition's teammate shares one solution (one solve per configuration).
    assert all(a.goal_values is _values(second) or np.array_equal(a.goal_values, _values(second))
               for a in second.agents.values())
    # Another configuration (here another discount) is another file, solved afresh.
    changed = study.model_copy(update={"agent": study.agent.model_copy(
        update={"solver": study.agent.solver.model_copy(update={"discount": 0.8})})})
    with pytest.raises(AssertionError, match="solved again"):
        StudyRuntime(changed, tmp_path)
