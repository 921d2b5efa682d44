"""Cooperative tasks: pure game rules plus an adapter that exports each goal's MDP."""
