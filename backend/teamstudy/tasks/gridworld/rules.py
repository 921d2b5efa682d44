"""Pure rules of the navigation gridworld: cells, moves, turns, rewards.

Coordinates are ``(x, y)``: x is the column from the left, y the row from the top, so ``N``
decreases y. Diagonal moves need only their target cell to be free (the paper is silent on
cutting obstacle corners; we allow it, as a plain 8-connected grid does).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Literal

__all__ = [
    "ACTIONS",
    "DELTAS",
    "Actor",
    "Cell",
    "GridSpec",
    "GridTrial",
    "StepOutcome",
    "apply_move",
    "count_counter_moves",
    "is_legal",
    "legal_actions",
    "opposite",
]

Cell = tuple[int, int]
Actor = Literal["human", "robot"]

#: The fixed action order: ties between actions are always broken in this order.
ACTIONS: tuple[str, ...] = ("idle", "N", "NE", "E", "SE", "S", "SW", "W", "NW")
DELTAS: dict[str, Cell] = {
    "idle": (0, 0),
    "N": (0, -1),
    "NE": (1, -1),
    "E": (1, 0),
    "SE": (1, 1),
    "S": (0, 1),
    "SW": (-1, 1),
    "W": (-1, 0),
    "NW": (-1, -1),
}
CARDINAL = frozenset({"N", "E", "S", "W"})
DIAGONAL = frozenset({"NE", "SE", "SW", "NW"})


def opposite(action: str) -> str:
    """The move that exactly undoes ``action`` (idle undoes nothing and is its own opposite)."""
    dx, dy = DELTAS[action]
    return next(a for a, d in DELTAS.items() if d == (-dx, -dy))


@dataclass(frozen=True)
class GridSpec:
    """A navigation task as configured in a study's YAML.

    Attributes
    ----------
    width, height : grid size in cells.
    start : the car's first cell.
    goals : named goal cells, in YAML order (ties between goals go to the first).
    obstacles : cells the car may not enter.
    costs : reward of each action away from a goal (negative: a cost), for every name in ACTIONS.
    goal_reward : reward earned in a goal cell (MDP) and added to a trial that reaches its goal.
    first_mover : who moves first in every trial.
    step_cap : a trial that has not reached its goal after this many moves (both agents) fails.
    actions : the action set, a subset of ACTIONS in that order; idle is always in it.
    """

    width: int
    height: int
    start: Cell
    goals: tuple[tuple[str, Cell], ...]
    obstacles: frozenset[Cell]
    costs: dict[str, float]
    goal_reward: float = 100.0
    first_mover: Actor = "robot"
    step_cap: int = 60
    actions: tuple[str, ...] = ACTIONS

    def __post_init__(self) -> None:
        problems = []
        unknown = [a for a in self.actions if a not in ACTIONS]
        if unknown:
            problems.append(f"unknown actions {unknown}; the action set is a subset of {list(ACTIONS)}")
        object.__setattr__(
            self, "actions", tuple(a for a in ACTIONS if a in self.actions or a == "idle")
        )
        if self.width < 1 or self.height < 1:
            problems.append("grid size must be at least 1 x 1")
        for name, cell in (("start", self.start), *self.goals):
            if not self.in_bounds(cell):
                problems.append(f"{name} {cell} is outside the {self.width}x{self.height} grid")
            elif cell in self.obstacles:
                problems.append(f"{name} {cell} is an obstacle")
        names = [n for n, _ in self.goals]
        if len(set(names)) != len(names):
            problems.append("goal names must be unique")
        if len({c for _, c in self.goals}) != len(self.goals):
            problems.append("goal cells must be distinct")
        if not self.goals:
            problems.append("at least one goal is needed")
        missing = [a for a in self.actions if a not in self.costs]
        if missing:
            problems.append(f"costs missing for {missing}")
        if self.step_cap < 1:
            problems.append("step_cap must be at least 1")
        if problems:
            raise ValueError("; ".join(problems))

    @property
    def goal_names(self) -> tuple[str, ...]:
        return tuple(n for n, _ in self.goals)

    def goal_cell(self, name: str) -> Cell:
        return dict(self.goals)[name]

    def in_bounds(self, cell: Cell) -> bool:
        x, y = cell
        return 0 <= x < self.width and 0 <= y < self.height


def apply_move(cell: Cell, action: str) -> Cell:
    """The cell a move leads to, legal or not."""
    dx, dy = DELTAS[action]
    return (cell[0] + dx, cell[1] + dy)


def is_legal(spec: GridSpec, cell: Cell, action: str) -> bool:
    """Idle is always legal; a move of the action set is legal if it stays on the grid and off
    obstacles."""
    if action == "idle":
        return True
    if action not in spec.actions:
        return False
    target = apply_move(cell, action)
    return spec.in_bounds(target) and target not in spec.obstacles


def legal_actions(spec: GridSpec, cell: Cell) -> tuple[str, ...]:
    """Legal actions from ``cell`` in the fixed action order."""
    return tuple(a for a in spec.actions if is_legal(spec, cell, a))


def euclidean(a: Cell, b: Cell) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


@dataclass(frozen=True)
class StepOutcome:
    """One applied move: who made it, from where to where, and what it earned."""

    actor: Actor
    action: str
    before: Cell
    after: Cell
    reward: float


@dataclass(frozen=True)
class GridTrial:
    """The state of one trial: where the car is, whose turn it is, how it has gone so far.

    ``reward`` is the trial's running total: the cost of every move, plus ``goal_reward`` once the
    car reaches the trial's goal (``terminated``); ``truncated`` marks a trial stopped at the cap.
    """

    goal: str
    position: Cell
    next_actor: Actor
    moves: int = 0
    reward: float = 0.0
    terminated: bool = False
    truncated: bool = False

    @property
    def done(self) -> bool:
        return self.terminated or self.truncated

    @classmethod
    def begin(cls, spec: GridSpec, goal: str) -> GridTrial:
        if goal not in spec.goal_names:
            raise ValueError(f"unknown goal {goal!r}")
        return cls(goal=goal, position=spec.start, next_actor=spec.first_mover)

    def step(self, spec: GridSpec, actor: Actor, action: str) -> tuple[GridTrial, StepOutcome]:
        """Apply ``actor``'s ``action``; raises ValueError for an out-of-turn or illegal move."""
        if self.done:
            raise ValueError("the trial is over")
        if actor != self.next_actor:
            raise ValueError(f"it is the {self.next_actor}'s turn, not the {actor}'s")
        if action not in spec.actions:
            raise ValueError(f"unknown action {action!r}; expected one of {', '.join(spec.actions)}")
        if not is_legal(spec, self.position, action):
            raise ValueError(f"{action} from {self.position} leaves the grid or hits an obstacle")
        after = apply_move(self.position, action)
        reward = spec.costs[action]
        reached = after == spec.goal_cell(self.goal)
        if reached:
            reward += spec.goal_reward
        moves = self.moves + 1
        trial = replace(
            self,
            position=after,
            next_actor="human" if actor == "robot" else "robot",
            moves=moves,
            reward=self.reward + reward,
            terminated=reached,
            truncated=not reached and moves >= spec.step_cap,
        )
        return trial, StepOutcome(actor, action, self.position, after, reward)


def count_counter_moves(moves: list[tuple[Actor, str]]) -> int:
    """Human counter moves: a human move that exactly undoes the robot's move just before it.

    ``moves`` is one trial's (actor, action) sequence in order. A robot idle has nothing to undo,
    so a human move after it is never a counter move.
    """
    count = 0
    for (prev_actor, prev_action), (actor, action) in zip(moves, moves[1:]):
        if (
            prev_actor == "robot"
            and actor == "human"
            and prev_action != "idle"
            and action == opposite(prev_action)
        ):
            count += 1
    return count
