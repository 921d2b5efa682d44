"""Counterbalancing: the cells of a design and the choice of the least-filled one."""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence

import numpy as np

from teamstudy.study.schema import StudyConfig

__all__ = ["balanced_latin_square", "cell_key", "cells", "least_filled"]


def balanced_latin_square(k: int) -> list[list[int]]:
    """Williams' balanced Latin square: every condition precedes every other equally often.

    For even k, k orders; for odd k, the k orders and their reverses (2k).
    """
    first = [0]
    low, high = 1, k - 1
    while len(first) < k:
        first.append(low)
        low += 1
        if len(first) < k:
            first.append(high)
            high -= 1
    rows = [[(c + r) % k for c in first] for r in range(k)]
    if k % 2:
        rows += [list(reversed(row)) for row in rows]
    return rows


def cells(config: StudyConfig) -> list[tuple[str, ...]]:
    """The design's cells: one condition each (between) or one condition order each (within)."""
    names = [c.name for c in config.conditions]
    if config.design == "between":
        return [(n,) for n in names]
    if config.assignment.counterbalance == "permutations" and len(names) <= 3:
        return [tuple(p) for p in itertools.permutations(names)]
    return [tuple(names[i] for i in row) for row in balanced_latin_square(len(names))]


def cell_key(order: Sequence[str]) -> str:
    return ",".join(order)


def least_filled(counts: Mapping[str, int], options: Sequence[tuple[str, ...]], rng: np.random.Generator) -> tuple[str, ...]:
    """The cell with the fewest participants; ties at random (with ``rng``)."""
    fewest = min(counts.get(cell_key(c), 0) for c in options)
    tied = [c for c in options if counts.get(cell_key(c), 0) == fewest]
    return tied[int(rng.integers(len(tied)))]
