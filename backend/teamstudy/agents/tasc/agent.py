"""The TASC teammate for turn-based tasks (Algorithm 1 with eqs. 1-7)."""

from __future__ import annotations

from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from teamstudy.agents.tasc.action_prediction import predict_turn_based
from teamstudy.agents.tasc.decision import Candidate, Decision
from teamstudy.agents.tasc.effort import effort
from teamstudy.agents.tasc.goal_inference import goal_posterior, most_likely_goal
from teamstudy.agents.tasc.legibility import legibility
from teamstudy.agents.tasc.selection import choose, weighted_score
from teamstudy.agents.tasc.value import value_scores

__all__ = ["TascAgent", "TascDomain", "Weights"]


class TascDomain(Protocol):
    """What TASC needs of a task; the task adapters provide it without importing agents."""

    @property
    def goal_names(self) -> tuple[str, ...]: ...

    def state_index(self, state: Hashable) -> int: ...

    def legal_actions(self, state: Hashable) -> Sequence[str]: ...

    def successor(self, state: Hashable, action: str) -> Hashable: ...

    def goal_distances(self, state: Hashable) -> np.ndarray: ...


@dataclass(frozen=True)
class Weights:
    """w_V, w_F, w_L; the paper's conditions sum to 1 (Equal is 0.333 each)."""

    value: float
    effort: float
    legibility: float


class TascAgent:
    """Picks the robot's move in a turn-based task.

    Parameters
    ----------
    domain : the task adapter.
    goal_values : (G, S) array, V_{G_i}(s) from each goal's solved MDP, goals in domain order.
    weights : the condition's weights.
    effort_table : Pr[E | a] per action name.
    """

    def __init__(
        self,
        domain: TascDomain,
        goal_values: np.ndarray,
        weights: Weights,
        effort_table: Mapping[str, float],
    ) -> None:
        self.domain = domain
        self.goal_values = np.asarray(goal_values, dtype=np.float64)
        self.weights = weights
        self.effort_table = dict(effort_table)
        self.goal_names = tuple(domain.goal_names)

    def values_at(self, state: Hashable) -> np.ndarray:
        """V_{G_i}(state) for every goal."""
        return self.goal_values[:, self.domain.state_index(state)]

    def update_belief(self, before: Hashable, after: Hashable, previous: np.ndarray) -> np.ndarray:
        """C_G after a human move from ``before`` to ``after`` (eq. 6)."""
        return goal_posterior(self.values_at(before), self.values_at(after), previous)

    def decide(self, state: Hashable, belief: np.ndarray, robot_goal: int | None = None) -> Decision:
        """One pass of Algorithm 1's loop body from ``state``.

        ``robot_goal`` is given when the robot is told the goal (nav 2); otherwise G_R = G_H, the
        most likely goal under ``belief``.
        """
        belief = np.asarray(belief, dtype=np.float64)
        goal_r = most_likely_goal(belief) if robot_goal is None else robot_goal
        a_p = predict_turn_based()
        after_prediction = self.domain.successor(state, a_p)
        actions = list(self.domain.legal_actions(after_prediction))
        successors = [self.domain.successor(after_prediction, a) for a in actions]

        base_values = self.values_at(state)
        delta_v = np.array([self.values_at(s2) - base_values for s2 in successors])
        values = value_scores(delta_v, belief)

        base_distance = self.domain.goal_distances(state)
        legibilities = np.array(
            [
                legibility(base_distance - self.domain.goal_distances(s2), goal_r, idle=(a == "idle"))
                for a, s2 in zip(actions, successors)
            ]
        )
        efforts = np.array([effort(a, self.effort_table) for a in actions])
        w = self.weights
        scores = weighted_score(efforts, values, legibilities, w_f=w.effort, w_v=w.value, w_l=w.legibility)
        chosen = actions[choose(scores)]
        return Decision(
            belief={g: float(p) for g, p in zip(self.goal_names, belief)},
            robot_goal=self.goal_names[goal_r],
            predicted_human_action=a_p,
            candidates={
                a: Candidate(float(l), float(f), float(v), float(sc))
                for a, l, f, v, sc in zip(actions, legibilities, efforts, values, scores)
            },
            chosen=chosen,
        )
