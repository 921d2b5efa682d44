"""TASC (Chang et al.): weigh legibility, effort and value over per-goal MDPs (Algorithm 1)."""

from teamstudy.agents.tasc.agent import TascAgent, TascDomain, Weights
from teamstudy.agents.tasc.decision import Candidate, Decision

__all__ = ["Candidate", "Decision", "TascAgent", "TascDomain", "Weights"]
