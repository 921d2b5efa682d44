"""Every registered task passes one conformance check, as Gymnasium's check_env does."""

from __future__ import annotations

import numpy as np
import pytest

from teamstudy.core.settings import REPO_ROOT
from teamstudy.study.loader import load_studies
from teamstudy.study.runtime import StudyRuntime
from teamstudy.tasks.registry import TASKS

STUDIES = load_studies(REPO_ROOT / "studies")


def test_registry_ids_are_versioned() -> None:
    assert all("-v" in task_id for task_id in TASKS)


@pytest.mark.parametrize("study_id", sorted(STUDIES))
def test_task_and_agent_conform(study_id: str, cache_dir) -> None:
    runtime = StudyRuntime(STUDIES[study_id], cache_dir)
    task = runtime.task
    assert set(task.goal_mdps) == set(task.goal_names)
    start = task.initial_state()
    for goal, mdp in task.goal_mdps.items():
        assert mdp.n_actions == len(task.actions)
        assert 0 <= task.state_index(start) < mdp.n_states - 1  # the last state is the terminal
        # Idle is always legal and every legal move's successor is a state of the MDP.
        assert "idle" in task.legal_actions(start)
        for action in task.legal_actions(start):
            nxt = task.successor(start, action)
            assert 0 <= task.state_index(nxt) < mdp.n_states
            assert task.state_from_json(task.state_json(nxt)) == nxt
    for name, agent in runtime.agents.items():
        belief = np.full(len(task.goal_names), 1 / len(task.goal_names))
        decision = agent.decide_simultaneous(start, belief, None) if runtime.is_tower else agent.decide(start, belief)
        assert decision.chosen in task.legal_actions(start)
        assert list(decision.candidates) == list(task.legal_actions(start))
        for c in decision.candidates.values():
            assert 0 <= c.legibility <= 1 and 0 <= c.effort <= 1 and 0 <= c.value <= 1
