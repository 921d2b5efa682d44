"""Tabular Markov decision processes and their solvers, with MDPToolbox's semantics."""

from teamstudy.mdp.model import DeterministicMDP, StochasticMDP, TabularMDP
from teamstudy.mdp.policy_iteration import policy_iteration
from teamstudy.mdp.solution import Solution
from teamstudy.mdp.value_iteration import iteration_bound, value_iteration

__all__ = [
    "DeterministicMDP",
    "Solution",
    "StochasticMDP",
    "TabularMDP",
    "iteration_bound",
    "policy_iteration",
    "value_iteration",
]
