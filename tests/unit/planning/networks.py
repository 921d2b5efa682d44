"""Random consistent STNs for the network tests: constraints drawn around a hidden schedule."""

from __future__ import annotations

import numpy as np
from teamstudy.planning.stn import STN, Constraint


def random_stn(
    seed: int, n: int = 5, *, p_edge: float = 0.5, rigid: float = 0.1
) -> tuple[STN, np.ndarray]:
    """An STN over ``Z, P1..Pn`` that the hidden integer schedule (returned) satisfies."""
    rng = np.random.default_rng(seed)
    names = ("Z", *(f"P{i}" for i in range(1, n + 1)))
    t = np.concatenate([[0], rng.integers(0, 30, n)]).astype(float)
    cons = [Constraint("Z", p, 0.0, 60.0) for p in names[1:]]
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            if rng.random() < p_edge:
                gap = t[j] - t[i]
                if rng.random() < rigid:
                    cons.append(Constraint(names[i], names[j], gap, gap))
                else:
                    cons.append(
                        Constraint(
                            names[i], names[j], gap - rng.integers(0, 8), gap + rng.integers(0, 8)
                        )
                    )
    return STN(names, tuple(cons)), t
