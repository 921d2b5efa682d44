"""Minimal dispatchable networks (MMT 1998): hand-computed cases and brute-force checks."""

import math

import numpy as np
import pytest
from teamstudy.planning.dispatchable import minimal_dispatchable_network
from teamstudy.planning.stn import STN, Constraint, distance_graph

from tests.unit.planning.independent import apsp
from tests.unit.planning.networks import random_stn

INF = math.inf


def test_triangle_with_a_dominated_lower_edge() -> None:
    # A->B [1,5], B->C [2,4], A->C [0,8]. APSP: AC 8, CA -3, AB 5, BA -1, BC 4, CB -2.
    # CA (-3) = CB (-2) + BA (-1) and CB is negative: lower-dominated. AC 8 != AB + BC = 9: kept.
    stn = STN(
        ("A", "B", "C"),
        (Constraint("A", "B", 1, 5), Constraint("B", "C", 2, 4), Constraint("A", "C", 0, 8)),
    )
    net = minimal_dispatchable_network(stn)
    assert net.edge_list() == [
        ("A", "B", 5.0),
        ("A", "C", 8.0),
        ("B", "A", -1.0),
        ("B", "C", 4.0),
        ("C", "B", -2.0),
    ]


def test_chain_drops_the_implied_upper_and_zero_edges() -> None:
    # A->B [0,5], B->C [0,5]: AC 10 = AB + BC (BC >= 0) is upper-dominated; CA 0 = CB + BA with
    # BA = 0 >= 0 is upper-dominated too.
    stn = STN(("A", "B", "C"), (Constraint("A", "B", 0, 5), Constraint("B", "C", 0, 5)))
    net = minimal_dispatchable_network(stn)
    assert net.edge_list() == [("A", "B", 5.0), ("B", "A", 0.0), ("B", "C", 5.0), ("C", "B", 0.0)]


def test_rigid_component_collapses_to_its_first_member() -> None:
    # B is exactly 3 after A: one component, led by A; C is 1..4 after B, i.e. 4..7 after A.
    stn = STN(("B", "A", "C"), (Constraint("A", "B", 3, 3), Constraint("B", "C", 1, 4)))
    net = minimal_dispatchable_network(stn)
    assert net.leader.tolist() == [1, 1, 2]
    assert net.offset.tolist() == [3.0, 0.0, 0.0]
    assert net.edge_list() == [("A", "C", 7.0), ("C", "A", -4.0)]


def _expanded_graph(net) -> np.ndarray:
    """The kept edges plus each member's rigid link to its leader, as a distance graph."""
    w = net.edges.copy()
    np.fill_diagonal(w, 0.0)
    for i, lead in enumerate(net.leader):
        if lead != i:
            w[lead, i] = min(w[lead, i], net.offset[i])
            w[i, lead] = min(w[i, lead], -net.offset[i])
    return w


@pytest.mark.parametrize("seed", range(40))
def test_filtered_network_keeps_the_apsp(seed: int) -> None:
    stn, _ = random_stn(seed, n=5)
    net = minimal_dispatchable_network(stn)
    full = apsp(distance_graph(stn).tolist())
    assert full is not None
    np.testing.assert_allclose(np.array(apsp(_expanded_graph(net).tolist())), np.array(full))
