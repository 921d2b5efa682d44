"""The size estimate agrees with the MDPs the tasks really build, and the limits sit where chosen."""

from __future__ import annotations

import tracemalloc

import pytest

from teamstudy.mdp import policy_iteration, value_iteration
from teamstudy.tasks.gridworld.task import GridworldTask
from teamstudy.tasks.registry import estimate_size
from teamstudy.tasks.task_size import DEFAULT_TASK_LIMITS, GIB, TaskLimits, TaskSize, solve_memory_bytes
from teamstudy.tasks.tower.state_space import StateSpace, count_legal_pairs, count_states
from teamstudy.tasks.tower.task import TowerTask

SIZES = ("small", "medium", "large")


def tower_params(n: int, towers: int = 3) -> dict:
    blocks = list(range(n))
    return {
        "blocks": [{"color": "#777777", "size": SIZES[b % 3]} for b in blocks],
        "towers": [{"name": f"T{t}", "order": blocks[t:] + blocks[:t]} for t in range(towers)],
    }


def grid_params(width: int, height: int, goals: int) -> dict:
    return {
        "width": width, "height": height, "start": [0, 0], "costs": {"idle": -1, "cardinal": -1, "diagonal": -1},
        "goals": [{"name": f"G{i}", "cell": [width - 1, i]} for i in range(goals)],
    }


def test_the_tower_state_count_matches_the_built_space() -> None:
    # By hand: 1 block is in storage, prep or on the table (3); 2 blocks: both off the table, each
    # in storage or prep (4), one on the table and the other off it (2 x 2), both stacked (2) = 10.
    assert [count_states(n) for n in (1, 2, 3)] == [3, 10, 38]
    assert count_states(7) == 37_200 and count_states(8) == 297_856  # the figures state_space.py gives
    for n in range(1, 8):
        assert count_states(n) == StateSpace(n).n_states


def test_the_tower_legal_pair_count_matches_the_built_space() -> None:
    # By hand, 1 block: in storage idle and place_prep (2), in prep idle, place_table and
    # removeblock_prep (3), on the table idle and removeblock_table (2), and the terminal's idle: 8.
    assert count_legal_pairs(1) == 8
    for n in range(1, 8):
        assert count_legal_pairs(n) == StateSpace(n).legal_moves.state.size
    assert estimate_size("tower-v1", tower_params(7)).kept_pairs == count_legal_pairs(7) == 185_489


@pytest.mark.parametrize("blocks", [2, 4, 6])
def test_the_tower_estimate_is_the_built_mdp_shape(blocks: int) -> None:
    params = tower_params(blocks)
    size = estimate_size("tower-v1", params)
    mdps = TowerTask.from_params(params).goal_mdps
    assert (size.states, size.actions, size.goals) == (*next(iter(mdps.values())).next_state.shape, len(mdps))
    assert size.what == f"a {blocks}-block tower" and size.where == ("blocks",)


def test_the_gridworld_estimate_is_the_built_mdp_shape() -> None:
    params = grid_params(7, 5, 3)
    size = estimate_size("gridworld-v1", params)
    mdps = GridworldTask.from_params(params).goal_mdps
    assert (size.states, size.actions, size.goals) == (36, 9, 3)
    assert all(m.next_state.shape == (36, 9) for m in mdps.values()) and len(mdps) == 3


def measured_peak(build_and_solve) -> int:
    tracemalloc.start()
    try:
        build_and_solve()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_the_memory_estimate_bounds_the_measured_peak_closely() -> None:
    def tower() -> None:
        for mdp in TowerTask.from_params(tower_params(6)).goal_mdps.values():
            policy_iteration(mdp, gamma=0.9)

    def grid() -> None:
        for mdp in GridworldTask.from_params(grid_params(60, 60, 4)).goal_mdps.values():
            value_iteration(mdp, gamma=0.9, epsilon=0.01)

    for run, size in ((tower, estimate_size("tower-v1", tower_params(6))),
                      (grid, estimate_size("gridworld-v1", grid_params(60, 60, 4)))):
        peak = measured_peak(run)
        assert peak <= size.memory_bytes <= 2 * peak, (size.what, peak, size.memory_bytes)


def test_the_default_limits_let_eight_blocks_through_and_refuse_nine() -> None:
    eight, nine = (estimate_size("tower-v1", tower_params(n)) for n in (8, 9))
    assert DEFAULT_TASK_LIMITS.problem(estimate_size("tower-v1", tower_params(7))) is None
    assert DEFAULT_TASK_LIMITS.problem(eight) is None
    assert DEFAULT_TASK_LIMITS.problem(nine) == (
        "a 9-block tower has 2,681,217 states and 37 actions (about 1.7 GiB to build and solve its 3 goal "
        "MDPs); the limit is 1,000,000 states and 2.0 GiB"
    )
    # Lean: 13,404,033 legal pairs (count_legal_pairs) at 16 bytes per goal and 48 shared, 192 per state.
    assert nine.kept_pairs == 13_404_033
    assert nine.memory_bytes == 13_404_033 * (16 * 3 + 48) + 2_681_217 * 192


def test_memory_alone_can_refuse_a_task() -> None:
    # A small grid with very many goals: few states, one MDP per goal.
    size = TaskSize("a 100x100 grid with 5000 goals", states=10_001, actions=9, goals=5000)
    assert size.memory_bytes == solve_memory_bytes(10_001, 9, 5000) == 10_001 * 9 * 120_024
    assert size.memory_bytes > 2 * GIB
    assert "about 10.1 GiB" in (DEFAULT_TASK_LIMITS.problem(size) or "")
    assert TaskLimits(max_states=10, max_memory_bytes=10**12).problem(size) is not None
    assert TaskLimits(max_states=10**6, max_memory_bytes=10**12).problem(size) is None
