"""Every goal's MDP of a task, solved with the study's solver settings, and cached on disk.

Solutions are named by the hash of the task's configuration and the solver settings, so that a
restart does not solve again; a file is written whole or not at all (a reader never sees half).
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from teamstudy.agents.tasc.config import SolverConfig
from teamstudy.mdp import Solution, policy_iteration, value_iteration

__all__ = ["solution_key", "solve_goals", "solved_goals"]


def solve_goals(goal_mdps: Mapping[str, Any], solver: SolverConfig) -> dict[str, Solution]:
    """Solve every goal's MDP with ``solver``'s settings."""
    out = {}
    for goal, mdp in goal_mdps.items():
        if solver.method == "value_iteration":
            out[goal] = value_iteration(mdp, gamma=solver.discount, epsilon=solver.epsilon,
                                        max_iter=solver.max_iter)
        else:
            out[goal] = policy_iteration(mdp, gamma=solver.discount, max_iter=solver.max_iter)
    return out


def solution_key(task_section: Mapping[str, Any], solver: SolverConfig) -> str:
    """The cache name of a task's solutions: the study's whole ``task`` section (as JSON data) and
    the solver settings, hashed (the same 16 hex digits as a configuration hash)."""
    data = {"task": task_section, "solver": solver.model_dump(mode="json"), "format": 1}
    canonical = json.dumps(data, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return hashlib.sha256(canonical.encode()).hexdigest()[:16]


def _load_cached(path: Path, goals: tuple[str, ...]) -> dict[str, Solution] | None:
    try:
        with np.load(path) as data:
            return {
                g: Solution(data[f"values_{i}"], data[f"policy_{i}"], int(data[f"iterations_{i}"]),
                            str(data[f"stopped_{i}"]))  # type: ignore[arg-type]
                for i, g in enumerate(goals)
            }
    except (OSError, KeyError, ValueError):
        return None


def _store(path: Path, goals: tuple[str, ...], solutions: dict[str, Solution]) -> None:
    arrays: dict[str, Any] = {}
    for i, g in enumerate(goals):
        s = solutions[g]
        arrays.update({f"values_{i}": s.values, f"policy_{i}": s.policy,
                       f"iterations_{i}": s.iterations, f"stopped_{i}": s.stopped_by})
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".npz")
    os.close(fd)
    np.savez(tmp, **arrays)
    os.replace(tmp, path)  # atomic: a reader never sees half a file


def solved_goals(task: Any, task_section: Mapping[str, Any], solver: SolverConfig,
                 cache_dir: Path | None) -> dict[str, Solution]:
    """The task's solved goal MDPs, from ``cache_dir`` when solved before, else solved (and stored)."""
    goals = tuple(task.goal_names)
    path = cache_dir / f"solutions-{solution_key(task_section, solver)}.npz" if cache_dir else None
    cached = _load_cached(path, goals) if path is not None and path.exists() else None
    if cached is None:
        cached = solve_goals(task.goal_mdps, solver)
        if path is not None:
            _store(path, goals, cached)
    return cached
