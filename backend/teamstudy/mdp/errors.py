"""Errors raised by the MDP layer."""


class MDPError(ValueError):
    """An MDP is malformed or a solver was given settings it cannot use."""
