"""The benchmark's navigation section reports values equal to pymdptoolbox's (figures aside)."""

from __future__ import annotations

import re
import warnings


def test_bench_navigation_values_agree() -> None:
    import mdptoolbox.mdp
    from scipy.sparse import SparseEfficiencyWarning

    from teamstudy.bench import bench_navigation

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SparseEfficiencyWarning)
        lines = bench_navigation(mdptoolbox.mdp)
    assert lines[0].startswith("Navigation: every goal's MDP of nav 1 and nav 2 (7 MDPs, 101 states")
    diff = float(re.search(r"goals: ([0-9.e+-]+)", lines[-1]).group(1))
    assert diff < 1e-6
