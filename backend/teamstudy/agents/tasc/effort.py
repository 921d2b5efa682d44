"""F(s, a) = Pr[E | a]: how effortful a person perceives a robot action to be (TASC eq. 2)."""

from __future__ import annotations

from collections.abc import Mapping

__all__ = ["effort"]


def effort(action: str, table: Mapping[str, float]) -> float:
    """Look up Pr[E | a]; the navigation study used 0.9 diagonal, 0.5 cardinal, 0.0 idle."""
    try:
        return float(table[action])
    except KeyError:
        raise ValueError(f"no effort value for action {action!r}") from None
