"""How big a task's MDPs will be, estimated from its parameters before anything is built.

A study file can ask for a task far too big to solve: a 10-block tower has 26.8 million states,
and building and solving its three goal MDPs would need about 17 GiB. The study loader estimates
every task's size first and refuses one above :class:`TaskLimits`, naming the size, so that
``teamstudy validate`` catches it and ``teamstudy serve`` never starts allocating.
"""

from __future__ import annotations

from dataclasses import dataclass

from teamstudy.tasks.params import Location

__all__ = ["DEFAULT_TASK_LIMITS", "GIB", "TaskLimits", "TaskSize", "solve_memory_bytes"]

GIB = 2**30
MIB = 2**20


def solve_memory_bytes(states: int, actions: int, goals: int, kept_pairs: int | None = None) -> int:
    """Peak memory, in bytes, of building every goal's MDP and solving them one after another.

    Dense (``kept_pairs`` None, a gridworld), per state-action pair: 24 bytes per goal (an int64
    successor and a float64 reward, as the task keeps every goal's MDP, and the undominated pairs
    the solver keeps beside it when they are few, ``DeterministicMDP.candidates``), and 24 shared
    by the goals (the solver's working arrays).

    Lean (a task that builds only the ``kept_pairs`` pairs that can win a Bellman maximum and never
    its dense arrays: the tower's legal moves, ``DeterministicMDP.lazy``), per kept pair: 16 bytes
    per goal (its successor and reward), 48 shared (the pairs' state, action, successor and
    zero reward the goals share, and the solver's Q), and 192 bytes per state (the state index, the
    goals' rewards, policies and values, and the evaluation's arrays).

    Notes
    -----
    An upper estimate (a 7-block tower: 24 MiB; 8 blocks: 0.19 GiB; a 60 x 60 grid with 4 goals:
    3.7 MiB): ``tests/unit/tasks/test_task_size.py`` checks that smaller tasks' peaks, as
    tracemalloc measures them, are below it and above half of it.
    """
    if kept_pairs is None:
        return states * actions * (24 * goals + 24)
    return kept_pairs * (16 * goals + 48) + states * 192


@dataclass(frozen=True)
class TaskSize:
    """The size of one configured task.

    Attributes
    ----------
    what : the task in words, for messages ("a 10-block tower with 3 towers").
    states : MDP states, the terminal state included.
    actions : actions per state.
    goals : one MDP is built and solved per goal.
    where : the parameter that drives the size, relative to ``task.params`` (for the error's line).
    kept_pairs : the state-action pairs a lean task builds (the tower's legal moves); None when
        every pair is built (see ``solve_memory_bytes``).
    """

    what: str
    states: int
    actions: int
    goals: int
    where: Location = ()
    kept_pairs: int | None = None

    @property
    def memory_bytes(self) -> int:
        return solve_memory_bytes(self.states, self.actions, self.goals, self.kept_pairs)


@dataclass(frozen=True)
class TaskLimits:
    """The largest task a study may configure.

    The defaults, 1,000,000 states and 2 GiB, let the shipped 7-block tower (37,201 states, about
    24 MiB) and an 8-block one (297,857 states, about 0.19 GiB) through, and refuse 9 blocks
    (2,681,217 states, about 1.7 GiB: too many states). A gridworld may have up to about a 1000 x 1000 grid, if its goals fit in memory.
    """

    max_states: int = 1_000_000
    max_memory_bytes: int = 2 * GIB

    def problem(self, size: TaskSize) -> str | None:
        """Why ``size`` is over the limits, naming the size; None if it is within them."""
        if size.states <= self.max_states and size.memory_bytes <= self.max_memory_bytes:
            return None
        return (
            f"{size.what} has {size.states:,} states and {size.actions} actions "
            f"(about {_amount(size.memory_bytes)} to build and solve its {size.goals} goal MDPs); "
            f"the limit is {self.max_states:,} states and {_amount(self.max_memory_bytes)}"
        )


def _amount(n_bytes: int) -> str:
    if n_bytes >= GIB:
        return f"{n_bytes / GIB:,.1f} GiB"
    if n_bytes >= MIB:
        return f"{n_bytes / MIB:,.1f} MiB"
    return f"{n_bytes / 1024:,.1f} KiB"


DEFAULT_TASK_LIMITS = TaskLimits()
