"""Value iteration with MDPToolbox's stopping rules (``mdptoolbox.mdp.ValueIteration``)."""

from __future__ import annotations

import math

import numpy as np

from teamstudy.mdp.bellman import span, sweep
from teamstudy.mdp.errors import MDPError
from teamstudy.mdp.model import DeterministicMDP, StochasticMDP, TabularMDP
from teamstudy.mdp.solution import Solution

__all__ = ["iteration_bound", "value_iteration"]


def _min_column_probability(mdp: TabularMDP) -> np.ndarray:
    """h[j] = min over (s, a) of P(j | s, a)."""
    if isinstance(mdp, DeterministicMDP):
        # A column has a non-zero minimum only if every state-action pair leads to it, so only if
        # every action 0 does (the first candidate of every state: the dense arrays of a lazy MDP
        # are made only then).
        h = np.zeros(mdp.n_states)
        if mdp.candidates is not None:
            idle = mdp.candidates.next_state[: mdp.n_states]
            if idle.size and (idle != idle[0]).any():
                return h
        first = mdp.next_state.flat[0]
        if (mdp.next_state == first).all():
            h[first] = 1.0
        return h
    assert isinstance(mdp, StochasticMDP)
    h = np.full(mdp.n_states, np.inf)
    for p in mdp.transitions:
        h = np.minimum(h, p.min(axis=0).toarray().ravel())
    return h


def iteration_bound(mdp: TabularMDP, *, gamma: float, epsilon: float) -> int | None:
    """MDPToolbox's bound on value-iteration sweeps (``_boundIter``; Puterman Thm 6.6.6).

    Returns
    -------
    int or None
        ``ceil(log(epsilon (1 - gamma) / gamma / span(T V0 - V0)) / log(gamma k))`` with
        ``k = 1 - sum_j min_{s,a} P(j | s, a)`` and ``V0 = 0``. ``None`` where MDPToolbox's formula
        is undefined (a first sweep with zero span, or k = 0: it would raise there): value
        iteration then stops on epsilon alone, which it does within two sweeps in both cases.

    Notes
    -----
    O(nnz(P)) here; MDPToolbox builds a dense (A, S) array per state, O(S^2 A).
    """
    if not 0.0 < gamma < 1.0:
        raise MDPError("the iteration bound needs 0 < gamma < 1")
    k = 1.0 - float(_min_column_probability(mdp).sum())
    _, first = sweep(mdp, np.zeros(mdp.n_states), gamma)
    first_span = span(first)
    if first_span == 0.0 or gamma * k <= 0.0:
        return None
    bound = math.log((epsilon * (1 - gamma) / gamma) / first_span) / math.log(gamma * k)
    return int(math.ceil(bound))


def value_iteration(
    mdp: TabularMDP,
    *,
    gamma: float = 0.9,
    epsilon: float = 0.01,
    max_iter: int = 1000,
) -> Solution:
    """Solve an MDP by value iteration, sweep for sweep as ``mdptoolbox.mdp.ValueIteration``.

    Parameters
    ----------
    mdp : DeterministicMDP or StochasticMDP
    gamma : float
        Discount factor in (0, 1]. The paper used 0.9.
    epsilon : float
        Stopping criterion (MDPToolbox's default 0.01).
    max_iter : int
        Sweep limit when ``gamma == 1``. As in MDPToolbox, for ``gamma < 1`` it is replaced by
        :func:`iteration_bound` (MDPToolbox overwrites ``max_iter`` with that bound).

    Returns
    -------
    Solution
        V starts at 0; each sweep applies the Bellman operator; the run stops after the first
        sweep whose ``span(V_k - V_{k-1})`` is below ``epsilon (1 - gamma) / gamma`` (``epsilon``
        when ``gamma == 1``), or after sweep number ``max_iter``, whichever comes first.

    Raises
    ------
    MDPError
        If ``gamma`` is outside (0, 1], ``epsilon <= 0`` or ``max_iter <= 0``.

    Notes
    -----
    Each sweep is O(S A) (deterministic) or O(nnz(P)) (stochastic), vectorized.
    """
    if not 0.0 < gamma <= 1.0:
        raise MDPError(f"gamma must be in (0, 1], got {gamma}")
    if epsilon <= 0:
        raise MDPError(f"epsilon must be > 0, got {epsilon}")
    if max_iter <= 0:
        raise MDPError(f"max_iter must be > 0, got {max_iter}")
    if gamma < 1.0:
        limit = iteration_bound(mdp, gamma=gamma, epsilon=epsilon)
        threshold = epsilon * (1 - gamma) / gamma
    else:
        limit = max_iter
        threshold = epsilon
    values = np.zeros(mdp.n_states)
    iteration = 0
    while True:
        iteration += 1
        policy, new_values = sweep(mdp, values, gamma)
        variation = span(new_values - values)
        values = new_values
        if variation < threshold:
            return Solution(values, policy, iteration, "epsilon")
        if iteration == limit:
            return Solution(values, policy, iteration, "max_iter")
