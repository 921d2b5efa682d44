"""The minimal dispatchable network of an STN (Muscettola, Morris and Tsamardinos, KR 1998).

Steps, as in the paper:

1. All-pairs shortest paths ``D`` (this raises on an inconsistent network).
2. Rigid components: ``i`` and ``j`` are rigidly bound iff ``D[i, j] + D[j, i] = 0``. Each
   component is collapsed to its *leader*, the member executed first (``X_m - X_leader =
   D[leader, m] >= 0`` for every member m; ties go to the lowest index). Members are executed with
   their leader at a fixed offset.
3. On the APSP graph of the leaders, drop every dominated edge (the triangle rule): a non-negative
   edge ``AC`` is upper-dominated by a non-negative edge ``BC`` when ``D[A,B] + D[B,C] = D[A,C]``;
   a negative edge ``AC`` is lower-dominated by a negative edge ``AB`` when ``D[A,B] + D[B,C] =
   D[A,C]``. With rigid components collapsed no two edges dominate each other, so the undominated
   edges are the unique minimal dispatchable graph (the paper's Theorem 2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from teamstudy.planning.stn import INF, STN, TOLERANCE, all_pairs_shortest_paths, distance_graph

__all__ = ["DispatchableNetwork", "dominated_edges", "minimal_dispatchable_network"]


@dataclass(frozen=True)
class DispatchableNetwork:
    """A minimal dispatchable network, over the leaders of the rigid components.

    Attributes
    ----------
    points : tuple of str
        Every time point of the original network.
    leader : ndarray of int, shape (n,)
        The leader of each time point's rigid component (itself for a leader).
    offset : ndarray of float, shape (n,)
        ``X_i = X_leader[i] + offset[i]`` (``>= 0``; 0 for a leader).
    edges : ndarray of float, shape (n, n)
        The dispatchable graph: ``edges[i, j]`` = upper bound on ``X_j - X_i``, kept only between
        leaders and only where undominated; ``inf`` elsewhere (and on the diagonal).
    apsp : ndarray of float, shape (n, n)
        The minimal network of the original STN.
    """

    points: tuple[str, ...]
    leader: np.ndarray
    offset: np.ndarray
    edges: np.ndarray
    apsp: np.ndarray

    @property
    def leaders(self) -> np.ndarray:
        """Indices of the leaders, ascending."""
        return np.nonzero(self.leader == np.arange(len(self.points)))[0]

    def edge_list(self) -> list[tuple[str, str, float]]:
        """The kept edges as ``(source, target, weight)``, sorted."""
        src, dst = np.nonzero(np.isfinite(self.edges))
        return sorted(
            (self.points[i], self.points[j], float(self.edges[i, j])) for i, j in zip(src, dst)
        )


def _rigid_leaders(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = d.shape[0]
    rigid = np.abs(d + d.T) <= TOLERANCE
    # A point is rigid with itself even when the APSP's diagonal is a float's breadth below 0
    # (Johnson's potentials are exact to TOLERANCE only: d[i, i] of about -1e-9 was seen on a
    # consistent network with times near 200 s, which left a point in no component).
    np.fill_diagonal(rigid, True)
    leader = np.arange(n)
    offset = np.zeros(n)
    seen = np.zeros(n, dtype=bool)
    for i in range(n):
        if seen[i]:
            continue
        members = np.nonzero(rigid[i])[0]
        # The leader is the member no other member precedes: d[l, m] >= 0 for every m.
        first = members[np.argmax((d[np.ix_(members, members)] >= -TOLERANCE).all(axis=1))]
        leader[members] = first
        offset[members] = d[first, members]
        seen[members] = True
    return leader, offset


def dominated_edges(a: np.ndarray, *, chunk: int = 64) -> np.ndarray:
    """Which edges of an APSP graph without rigid components the triangle rule removes.

    Parameters
    ----------
    a : ndarray of shape (m, m)
        All-pairs shortest paths of a consistent network with no rigid components.
    chunk : int
        Rows handled per vectorized block (bounds memory at ``chunk * m * m``).

    Returns
    -------
    ndarray of bool, shape (m, m)
        ``True`` where the finite edge ``(A, C)`` is dominated through some third point B.

    Notes
    -----
    O(m^3) time, O(chunk * m^2) memory.
    """
    m = a.shape[0]
    out = np.zeros((m, m), dtype=bool)
    finite = np.isfinite(a)
    eye = np.eye(m, dtype=bool)
    not_b = ~eye  # b must differ from a and from c
    nonneg_bc = (a >= 0) & finite & not_b  # [b, c]
    for start in range(0, m, chunk):
        rows = slice(start, min(start + chunk, m))
        ab = a[rows]  # [a, b]
        through = ab[:, :, None] + a[None, :, :]  # [a, b, c] = D[a,b] + D[b,c]
        with np.errstate(invalid="ignore"):  # inf - inf where an edge is missing: masked below
            tight = np.abs(through - a[rows][:, None, :]) <= TOLERANCE
        tight &= finite[rows][:, None, :] & finite[rows][:, :, None] & finite[None, :, :]
        tight &= not_b[rows][:, :, None]  # b != a
        upper = (tight & nonneg_bc[None, :, :]).any(axis=1)
        neg_ab = (ab < 0)[:, :, None]
        lower = (tight & neg_ab & not_b[None, :, :]).any(axis=1)  # b != c
        acs = a[rows]
        out[rows] = np.where(acs >= 0, upper, lower) & finite[rows] & not_b[rows]
    return out


def minimal_dispatchable_network(
    stn: STN | np.ndarray, *, names: tuple[str, ...] | None = None
) -> DispatchableNetwork:
    """The minimal dispatchable network of an STN (or of a distance graph).

    Parameters
    ----------
    stn : STN or ndarray of shape (n, n)
        The network, or its distance graph.
    names : tuple of str, optional
        Time point names when ``stn`` is a matrix.

    Returns
    -------
    DispatchableNetwork

    Raises
    ------
    InconsistentNetwork
        If the network has no solution.

    Notes
    -----
    O(n^3): APSP, then the triangle rule over every triple of leaders.
    """
    if isinstance(stn, STN):
        w = distance_graph(stn)
        names = stn.points
    else:
        w = np.asarray(stn, dtype=float)
        names = names if names is not None else tuple(str(i) for i in range(len(w)))
    d = all_pairs_shortest_paths(w, names=names)
    leader, offset = _rigid_leaders(d)
    leaders = np.nonzero(leader == np.arange(len(d)))[0]
    sub = d[np.ix_(leaders, leaders)]
    keep = np.isfinite(sub) & ~dominated_edges(sub)
    np.fill_diagonal(keep, False)
    edges = np.full(d.shape, INF)
    edges[np.ix_(leaders, leaders)] = np.where(keep, sub, INF)
    return DispatchableNetwork(tuple(names), leader, offset, edges, d)
