"""The navigation rules and each goal's MDP, on hand-checked cases."""

from __future__ import annotations

import numpy as np
import pytest

from teamstudy.mdp import value_iteration
from teamstudy.tasks.gridworld.goal_mdp import ILLEGAL_MOVE_REWARD, cell_index, goal_mdp
from teamstudy.tasks.gridworld.rules import (
    ACTIONS,
    GridSpec,
    GridTrial,
    count_counter_moves,
    legal_actions,
    opposite,
)
from teamstudy.tasks.gridworld.task import expand_costs

COSTS = expand_costs({"idle": -1, "cardinal": -1, "diagonal": -2})


def spec(**kw) -> GridSpec:
    base = dict(
        width=4, height=3, start=(1, 1), goals=(("L", (0, 0)), ("R", (3, 2))),
        obstacles=frozenset({(2, 1)}), costs=COSTS, goal_reward=100.0, step_cap=6,
    )
    base.update(kw)
    return GridSpec(**base)


def test_action_order_and_opposites() -> None:
    assert ACTIONS == ("idle", "N", "NE", "E", "SE", "S", "SW", "W", "NW")
    assert [opposite(a) for a in ACTIONS] == ["idle", "S", "SW", "W", "NW", "N", "NE", "E", "SE"]


@pytest.mark.parametrize(
    ("cell", "expected"),
    [
        ((0, 0), ("idle", "E", "SE", "S")),  # top-left corner: N decreases y, off the grid
        ((3, 2), ("idle", "N", "W")),  # bottom-right corner; NW is the obstacle (2,1)
        ((1, 1), ("idle", "N", "NE", "SE", "S", "SW", "W", "NW")),  # E is the obstacle (2,1)
    ],
)
def test_legal_actions(cell, expected) -> None:
    assert legal_actions(spec(), cell) == expected


def test_trial_turns_reward_and_goal() -> None:
    s = spec()
    trial = GridTrial.begin(s, "L")
    assert trial.next_actor == "robot"
    trial, out = trial.step(s, "robot", "N")  # (1,1) -> (1,0), cardinal -1
    assert (out.before, out.after, out.reward) == ((1, 1), (1, 0), -1.0)
    with pytest.raises(ValueError, match="robot's turn|human's turn"):
        trial.step(s, "robot", "W")
    with pytest.raises(ValueError, match="leaves the grid"):
        trial.step(s, "human", "N")
    trial, out = trial.step(s, "human", "W")  # reaches L: -1 + 100
    assert out.reward == 99.0
    assert trial.terminated and trial.done and not trial.truncated
    assert trial.reward == 98.0
    assert trial.moves == 2


def test_trial_fails_at_the_step_cap() -> None:
    s = spec(step_cap=3)
    trial = GridTrial.begin(s, "R")
    for actor in ("robot", "human", "robot"):
        trial, _ = trial.step(s, actor, "idle")
    assert trial.truncated and not trial.terminated
    assert trial.reward == -3.0


def test_counter_moves() -> None:
    moves = [("robot", "E"), ("human", "W"), ("robot", "idle"), ("human", "S"),
             ("robot", "NE"), ("human", "SW"), ("robot", "N"), ("human", "N")]
    assert count_counter_moves(moves) == 2


def test_spec_rejects_bad_configuration() -> None:
    with pytest.raises(ValueError, match="outside"):
        spec(start=(9, 9))
    with pytest.raises(ValueError, match="obstacle"):
        spec(start=(2, 1))


def test_goal_mdp_structure_and_values() -> None:
    s = spec()
    mdp = goal_mdp(s, "L")
    terminal = s.width * s.height
    goal = cell_index(s, (0, 0))
    assert (mdp.next_state[goal] == terminal).all() and (mdp.reward[goal] == 100).all()
    assert (mdp.next_state[terminal] == terminal).all() and (mdp.reward[terminal] == 0).all()
    start = cell_index(s, (1, 1))
    e = ACTIONS.index("E")
    assert mdp.next_state[start, e] == start and mdp.reward[start, e] == ILLEGAL_MOVE_REWARD
    v = value_iteration(mdp).values
    # One move from the goal: -cost + 0.9 * 100; diagonal costs 2 here.
    assert v[cell_index(s, (1, 0))] == pytest.approx(-1 + 0.9 * 100)
    assert v[cell_index(s, (1, 1))] == pytest.approx(max(-2 + 0.9 * 100, -1 + 0.9 * (-1 + 90)))
    assert v[goal] == 100 and v[terminal] == 0
    assert np.isfinite(v).all()


def test_a_four_connected_action_set() -> None:
    from teamstudy.tasks.gridworld.task import GridworldTask

    task = GridworldTask.from_params({
        "width": 3, "height": 3, "start": [1, 1], "goals": [{"name": "A", "cell": [0, 0]}],
        "costs": {"idle": -1, "cardinal": -1}, "actions": ["N", "E", "S", "W"],
    })
    assert task.spec.actions == ("idle", "N", "E", "S", "W")
    assert task.legal_actions((1, 1)) == ("idle", "N", "E", "S", "W")
    v = value_iteration(task.goal_mdps["A"]).values
    # (1,1) needs two cardinal moves to reach (0,0): -1 + 0.9 * (-1 + 0.9 * 100).
    assert v[cell_index(task.spec, (1, 1))] == pytest.approx(-1 + 0.9 * 89)
    # An action outside ACTIONS is refused by the parameter model's enum, at its list index.
    with pytest.raises(ValueError, match=r"actions\.0\s+Input should be 'idle', 'N', 'NE'"):
        GridworldTask.from_params({**{"width": 3, "height": 3, "start": [1, 1], "costs": {"idle": -1},
                                      "goals": [{"name": "A", "cell": [0, 0]}]}, "actions": ["UP"]})
