"""The parameters of ``gridworld-v1`` as a study's ``task.params`` gives them, checked strictly.

Every key the navigation task reads is declared here with the default the task has always used;
anything else is an error. Cells are ``[x, y]`` pairs of integers and must lie inside the grid.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Annotated, Any, Literal

from pydantic import Field, StrictInt, model_validator

from teamstudy.tasks.gridworld.rules import ACTIONS, CARDINAL, Actor, Cell
from teamstudy.tasks.params import (
    FiniteFloat,
    Location,
    Name,
    TaskParams,
    located_problems,
    repeats,
    unknown_key,
)

__all__ = ["ACTION_KINDS", "ActionName", "GoalParams", "GridworldParams", "cost_table_problems"]

#: The action classes a cost or effort table may price instead of single actions.
ACTION_KINDS = ("idle", "cardinal", "diagonal")
#: One name of ACTIONS (tests check that the two agree).
ActionName = Literal["idle", "N", "NE", "E", "SE", "S", "SW", "W", "NW"]
#: ``[x, y]``: YAML gives a list, read as a pair of integers.
CellParam = Annotated[tuple[StrictInt, StrictInt], Field(strict=False)]


class GoalParams(TaskParams):
    """One goal: its name (shown to the participant, recorded per trial) and its cell."""

    #: The goal's name: shown to the participant, and the trial's ``goal`` in the export.
    name: Name
    #: The goal's cell, ``[x, y]`` (x the column from the left, y the row from the top, from 0).
    cell: CellParam


class GridworldParams(TaskParams):
    """``task.params`` of a navigation study (see GridSpec for what each one means)."""

    #: Columns of the grid.
    width: int = Field(ge=1)
    #: Rows of the grid.
    height: int = Field(ge=1)
    #: Where both agents start, ``[x, y]``.
    start: CellParam
    #: The possible goals; each test trial has one (every goal once per condition).
    goals: list[GoalParams] = Field(min_length=1)
    #: Blocked cells, ``[x, y]`` each.
    obstacles: list[CellParam] = []
    #: Reward of each action away from a goal, per action name or per kind (idle/cardinal/diagonal).
    costs: dict[str, FiniteFloat]
    #: The action set; idle is always in it. Default: all of ACTIONS.
    actions: list[ActionName] | None = None
    #: The reward of the move that reaches the trial's goal.
    goal_reward: FiniteFloat = 100.0
    #: Who moves first in each trial (turns alternate).
    first_mover: Actor = "robot"
    #: A trial fails after this many moves (both agents') without reaching its goal.
    step_cap: int = Field(60, ge=1)

    @property
    def action_set(self) -> tuple[str, ...]:
        """The actions in ACTIONS order, idle included."""
        chosen = ACTIONS if self.actions is None else self.actions
        return tuple(a for a in ACTIONS if a in chosen or a == "idle")

    @model_validator(mode="after")
    def _fits_together(self) -> GridworldParams:
        problems: list[tuple[Location, str]] = []
        obstacles = set(self.obstacles)
        grid = (f"the {self.width}x{self.height} grid "
                f"(x from 0 to {self.width - 1}, y from 0 to {self.height - 1})")

        def check_cell(loc: Location, cell: Cell, *, free: bool) -> None:
            x, y = cell
            if not (0 <= x < self.width and 0 <= y < self.height):
                problems.append((loc, f"({x}, {y}) is outside {grid}"))
            elif free and cell in obstacles:
                problems.append((loc, f"({x}, {y}) is an obstacle"))

        check_cell(("start",), self.start, free=True)
        first_name = dict(repeats(g.name for g in self.goals))
        first_cell = dict(repeats(g.cell for g in self.goals))
        for i, goal in enumerate(self.goals):
            if i in first_name:
                problems.append((("goals", i, "name"),
                                 f"goal name {goal.name!r} is already used by goals[{first_name[i]}]"))
            check_cell(("goals", i, "cell"), goal.cell, free=True)
            if i in first_cell:
                problems.append((("goals", i, "cell"), f"{goal.cell} is already the cell of goals[{first_cell[i]}]"))
        for i, cell in enumerate(self.obstacles):
            check_cell(("obstacles", i), cell, free=False)
        problems += [(("costs", *loc), message)
                     for loc, message in cost_table_problems(self.costs, self.action_set)]
        if problems:
            raise located_problems(problems)
        return self


def cost_table_problems(
    table: Mapping[str, Any], actions: tuple[str, ...] = ACTIONS
) -> list[tuple[Location, str]]:
    """What is wrong with a table keyed by action name or kind (a cost table, an effort table).

    Returns ``(location in the table, message)`` pairs: each unknown key at that key, with the
    closest known key suggested; actions of ``actions`` left without a value at the table itself.
    """
    known = (*ACTION_KINDS, *ACTIONS)
    problems: list[tuple[Location, str]] = []
    for key in table:
        if key not in known:
            hint = f"use action names ({', '.join(ACTIONS)}) or kinds ({', '.join(ACTION_KINDS)})"
            problems.append(((str(key),), unknown_key(str(key), known, hint)))
    missing = [a for a in actions if a not in table and _kind(a) not in table]
    if missing:
        problems.append(((), f"no value for {missing}; give one per action or per kind ({', '.join(ACTION_KINDS)})"))
    return problems


def _kind(action: str) -> str:
    return "idle" if action == "idle" else "cardinal" if action in CARDINAL else "diagonal"
