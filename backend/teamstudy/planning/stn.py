"""Simple temporal networks: named time points, interval constraints, the distance graph, APSP.

A constraint ``X_j - X_i in [lo, hi]`` becomes two edges of the distance graph (Dechter, Meiri and
Pearl 1991): ``W[i, j] = hi`` (an upper bound on ``X_j - X_i``) and ``W[j, i] = -lo``. Missing edges
are ``inf``. The network is consistent iff the graph has no negative cycle; its all-pairs shortest
paths ``D`` are then the minimal network: ``X_j - X_i`` can take exactly the values in
``[-D[j, i], D[i, j]]``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy.sparse.csgraph import NegativeCycleError, csgraph_from_dense, floyd_warshall

from teamstudy.planning.errors import InconsistentNetwork, PlanningError

__all__ = [
    "STN",
    "Constraint",
    "all_pairs_shortest_paths",
    "distance_graph",
    "negative_cycle",
    "tighten",
]

INF = math.inf
# Bounds are seconds from a plan; sums of a few hundred such numbers stay far above this.
TOLERANCE = 1e-9


@dataclass(frozen=True)
class Constraint:
    """``X_target - X_source`` lies in ``[lo, hi]``; either bound may be infinite."""

    source: str
    target: str
    lo: float = -INF
    hi: float = INF


@dataclass(frozen=True)
class STN:
    """A simple temporal network: time points by name and binary interval constraints.

    Raises
    ------
    PlanningError
        On a repeated or unknown time point, or a constraint with ``lo > hi``.
    """

    points: tuple[str, ...]
    constraints: tuple[Constraint, ...] = ()

    def __post_init__(self) -> None:
        if len(set(self.points)) != len(self.points):
            raise PlanningError("time point names must be unique")
        known = set(self.points)
        for c in self.constraints:
            if c.source not in known or c.target not in known:
                raise PlanningError(f"constraint {c} names an unknown time point")
            if c.lo > c.hi:
                raise PlanningError(f"constraint {c} has lo > hi")

    def index(self) -> dict[str, int]:
        """The position of each time point in the distance matrix."""
        return {name: i for i, name in enumerate(self.points)}


def distance_graph(stn: STN) -> np.ndarray:
    """The dense distance graph of ``stn``.

    Returns
    -------
    ndarray of shape (n, n)
        ``W[i, j]`` = the tightest upper bound on ``X_j - X_i`` among the constraints, ``inf``
        where there is none, ``0`` on the diagonal.

    Notes
    -----
    O(n^2 + m) for n time points and m constraints.
    """
    index = stn.index()
    n = len(stn.points)
    w = np.full((n, n), INF)
    np.fill_diagonal(w, 0.0)
    for c in stn.constraints:
        i, j = index[c.source], index[c.target]
        w[i, j] = min(w[i, j], c.hi)
        w[j, i] = min(w[j, i], -c.lo)
    return w


def negative_cycle(w: np.ndarray) -> tuple[list[int], float] | None:
    """One negative cycle of the distance graph ``w`` (Bellman-Ford from a virtual source).

    Returns
    -------
    (list of int, float) or None
        The indices of the cycle in order and its weight, or ``None`` if there is none.

    Notes
    -----
    O(n^3) on a dense graph; used only to name the cycle once a negative one is known to exist.
    """
    n = w.shape[0]
    dist = np.zeros(n)
    pred = np.full(n, -1)
    finite = np.isfinite(w)
    np.fill_diagonal(finite, False)
    src, dst = np.nonzero(finite)
    weights = w[src, dst]
    last = -1
    for _ in range(n + 1):
        last = -1
        cand = dist[src] + weights
        for e in np.nonzero(cand < dist[dst] - TOLERANCE)[0]:
            # Edge by edge so that a relaxation in this pass is seen by the next edge.
            if dist[src[e]] + weights[e] < dist[dst[e]] - TOLERANCE:
                dist[dst[e]] = dist[src[e]] + weights[e]
                pred[dst[e]] = src[e]
                last = int(dst[e])
        if last < 0:
            return None
    # ``last`` was relaxed in pass n + 1: walking n predecessors back lands on the cycle.
    node = last
    for _ in range(n):
        node = int(pred[node])
    cycle = [node]
    cur = int(pred[node])
    while cur != node:
        cycle.append(cur)
        cur = int(pred[cur])
    cycle.reverse()
    weight = float(sum(w[cycle[k], cycle[(k + 1) % len(cycle)]] for k in range(len(cycle))))
    return cycle, weight


def _raise_cycle(w: np.ndarray, names: Sequence[str] | None) -> None:
    found = negative_cycle(w)
    if found is None:  # pragma: no cover - FW and Bellman-Ford agree on a cycle
        raise InconsistentNetwork((), -INF)
    cycle, weight = found
    labels = tuple(names[i] for i in cycle) if names is not None else tuple(map(str, cycle))
    raise InconsistentNetwork(labels, weight)


def all_pairs_shortest_paths(
    w: np.ndarray,
    *,
    names: Sequence[str] | None = None,
    method: Literal["numpy", "csgraph"] = "numpy",
) -> np.ndarray:
    """All-pairs shortest paths of a distance graph: the minimal network of an STN.

    Parameters
    ----------
    w : ndarray of shape (n, n)
        A distance graph (``inf`` where there is no edge).
    names : sequence of str, optional
        Time point names, for the error message.
    method : {"numpy", "csgraph"}
        ``numpy``: Floyd-Warshall with one vectorized min-plus update per pivot.
        ``csgraph``: ``scipy.sparse.csgraph.floyd_warshall`` on ``csgraph_from_dense(w,
        null_value=inf)``, so that zero-weight edges are kept (plain dense input drops them).

    Returns
    -------
    ndarray of shape (n, n)
        ``D[i, j]`` = the length of a shortest path from i to j.

    Raises
    ------
    InconsistentNetwork
        If the graph has a negative cycle; ``.cycle`` names its time points.

    Notes
    -----
    O(n^3) time, O(n^2) memory.
    """
    w = np.asarray(w, dtype=float)
    if method == "csgraph":
        graph = csgraph_from_dense(w, null_value=INF)
        try:
            d = floyd_warshall(graph, directed=True)
        except NegativeCycleError:
            _raise_cycle(w, names)
        d = np.minimum(d, np.where(np.eye(len(w), dtype=bool), 0.0, INF))
        return d
    d = w.copy()
    np.fill_diagonal(d, np.minimum(np.diag(d), 0.0))
    for k in range(d.shape[0]):
        np.minimum(d, d[:, k, None] + d[None, k, :], out=d)
        if d[k, k] < -TOLERANCE:
            _raise_cycle(w, names)
    if (np.diag(d) < -TOLERANCE).any():
        _raise_cycle(w, names)
    return d


def tighten(d: np.ndarray, source: int, target: int, weight: float) -> np.ndarray:
    """The minimal network after adding the edge ``source -> target`` (``X_t - X_s <= weight``).

    Parameters
    ----------
    d : ndarray of shape (n, n)
        A minimal network (all-pairs shortest paths of a consistent network).

    Returns
    -------
    ndarray
        A new minimal network; ``d`` itself is unchanged.

    Raises
    ------
    InconsistentNetwork
        If the edge closes a negative cycle (``d[target, source] + weight < 0``).

    Notes
    -----
    O(n^2): every new shortest path uses the new edge at most once.
    """
    if d[target, source] + weight < -TOLERANCE:
        raise InconsistentNetwork((str(source), str(target)), float(d[target, source] + weight))
    if weight >= d[source, target]:
        return d
    return np.minimum(d, d[:, source, None] + weight + d[None, target, :])
