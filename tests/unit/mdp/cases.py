"""MDPs shared by the solver tests: the studies' navigation MDPs and seeded random ones."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.sparse as sp

from teamstudy.core.settings import REPO_ROOT
from teamstudy.mdp import DeterministicMDP, StochasticMDP
from teamstudy.study.loader import load_study
from teamstudy.tasks.registry import build_task


@lru_cache
def navigation_mdps() -> dict[str, DeterministicMDP]:
    out = {}
    for short, name in (("nav1", "tasc-nav1"), ("nav2", "tasc-nav2")):
        study = load_study(REPO_ROOT / "studies" / f"{name}.yaml")
        task = build_task(study.task.type, study.task.params)
        for goal, mdp in task.goal_mdps.items():
            out[f"{short}-{goal}"] = mdp
    return out


def random_deterministic(seed: int, states: int = 60, actions: int = 5) -> DeterministicMDP:
    rng = np.random.default_rng(seed)
    next_state = rng.integers(0, states, size=(states, actions))
    # Rounded rewards make exact ties between actions common, which the policy check must handle.
    reward = np.round(rng.normal(size=(states, actions)), 1)
    return DeterministicMDP(next_state, reward)


def random_stochastic(seed: int, states: int = 40, actions: int = 4) -> StochasticMDP:
    rng = np.random.default_rng(1000 + seed)
    matrices = []
    for _ in range(actions):
        dense = rng.random((states, states)) * (rng.random((states, states)) < 0.2)
        dense[np.arange(states), rng.integers(0, states, states)] += 0.5
        matrices.append(sp.csr_matrix(dense / dense.sum(axis=1, keepdims=True)))
    reward = rng.normal(size=(states, actions))
    return StochasticMDP(tuple(matrices), reward)
