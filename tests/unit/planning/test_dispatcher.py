"""Dispatching: enabled and live points, neighbour propagation, windows against a full APSP."""

import math

import numpy as np
import pytest
from teamstudy.planning.dispatchable import DispatchableNetwork, minimal_dispatchable_network
from teamstudy.planning.dispatcher import enabled, execute, live, start_dispatch
from teamstudy.planning.errors import NotDispatchable
from teamstudy.planning.stn import STN, Constraint, distance_graph

from tests.unit.planning.independent import apsp
from tests.unit.planning.networks import random_stn

INF = math.inf


def exact_windows(stn: STN, times: dict[int, float]) -> tuple[np.ndarray, np.ndarray]:
    """Windows from a full APSP of the network with the executed times fixed (Z is point 0)."""
    w = distance_graph(stn)
    for p, t in times.items():
        w[0, p] = min(w[0, p], t)
        w[p, 0] = min(w[p, 0], -t)
    d = np.array(apsp(w.tolist()))
    return -d[:, 0], d[0, :]


def full_apsp_network(stn: STN) -> DispatchableNetwork:
    """A dispatcher graph with every APSP edge (no filtering, no rigid collapse)."""
    d = np.array(apsp(distance_graph(stn).tolist()))
    edges = d.copy()
    np.fill_diagonal(edges, INF)
    n = len(stn.points)
    return DispatchableNetwork(stn.points, np.arange(n), np.zeros(n), edges, d)


def greedy_runs(net: DispatchableNetwork, seed: int, runs: int = 30):
    """Random dispatches: at each step a live enabled point at a random time that passes no ub."""
    rng = np.random.default_rng(seed)
    for _ in range(runs):
        state = start_dispatch(net)
        state = execute(net, state, 0, 0.0)
        trace = [(0, 0.0, state)]
        while not state.executed.all():
            en = np.nonzero(enabled(net, state))[0]
            pending = ~state.executed
            deadline = state.ub[pending].min()
            starts = np.maximum(state.lb[en], state.now)
            ok = en[starts <= deadline + 1e-9]
            assert len(ok), "dispatch is stuck: no enabled point can go before a deadline passes"
            p = int(rng.choice(ok))
            lo = max(state.lb[p], state.now)
            hi = min(state.ub[p], deadline)
            t = (
                float(rng.integers(math.ceil(lo), math.floor(hi) + 1))
                if hi >= math.ceil(lo)
                else lo
            )
            assert live(net, state, t)[p]
            state = execute(net, state, p, t)
            trace.append((p, t, state))
        yield trace


def test_hand_computed_dispatch() -> None:
    # Z -> A [0, 10], A -> B [2, 3]: after A at 4, B's window is [6, 7].
    stn = STN(("Z", "A", "B"), (Constraint("Z", "A", 0, 10), Constraint("A", "B", 2, 3)))
    net = minimal_dispatchable_network(stn)
    state = execute(net, start_dispatch(net), "Z", 0.0)
    assert enabled(net, state).tolist() == [False, True, False]  # B must follow A
    state = execute(net, state, "A", 4.0)
    assert (state.lb[2], state.ub[2]) == (6.0, 7.0)
    assert not live(net, state, 5.0)[2] and live(net, state, 6.5)[2]
    with pytest.raises(NotDispatchable):
        execute(net, state, "B", 8.0)


def test_upper_bound_through_an_unexecuted_dominating_point_is_sound_not_exact() -> None:
    # A->B [0,5], C-B in [-3,5], A->C [0,10]: A->C (10 = 5 + 5) is dominated by B->C, and B need
    # not precede C. After A at 0 the exact window of C is [0, 10]; locally only [0, inf] is known
    # until B executes (it is due by 5); then the bound is exact.
    stn = STN(
        ("A", "B", "C"),
        (Constraint("A", "B", 0, 5), Constraint("B", "C", -3, 5), Constraint("A", "C", 0, 10)),
    )
    net = minimal_dispatchable_network(stn)
    state = execute(net, start_dispatch(net), "A", 0.0)
    assert enabled(net, state)[2] and state.lb[2] == 0.0 and state.ub[2] == INF
    state = execute(net, state, "B", 5.0)
    assert (state.lb[2], state.ub[2]) == (2.0, 10.0)  # C - B in [-3, 5], B at 5


@pytest.mark.parametrize("seed", range(25))
def test_full_apsp_dispatch_windows_are_exact(seed: int) -> None:
    stn, _ = random_stn(seed, n=5)
    net = full_apsp_network(stn)
    for trace in greedy_runs(net, seed, runs=5):
        times: dict[int, float] = {}
        for p, t, state in trace:
            times[p] = t
            lb, ub = exact_windows(stn, times)
            np.testing.assert_allclose(state.lb, lb)
            np.testing.assert_allclose(state.ub, ub)


@pytest.mark.parametrize("seed", range(40))
def test_minimal_network_dispatch_is_correct_and_windows_sound(seed: int) -> None:
    stn, _ = random_stn(seed, n=5, rigid=0.15)
    net = minimal_dispatchable_network(stn)
    d = net.apsp
    for trace in greedy_runs(net, seed):
        times: dict[int, float] = {}
        for p, t, state in trace:
            for q in np.nonzero(net.leader == p)[0]:
                times[int(q)] = float(state.times[q])
            lb, ub = exact_windows(stn, times)
            en = enabled(net, state)
            # Lower bounds of enabled points, raised to now, are exact; upper bounds never cut.
            np.testing.assert_allclose(
                np.maximum(state.lb[en], state.now), np.maximum(lb[en], state.now)
            )
            assert (state.ub >= ub - 1e-9).all()
            assert (state.lb <= lb + 1e-9).all()
        final = trace[-1][2].times
        # Every constraint holds: X_j - X_i <= D[i, j] for all pairs.
        assert (final[None, :] - final[:, None] <= d + 1e-9).all()
