"""The Equal Partners plan of the paper's experiment (Table 1 and the four rules of section 4.2).

Eight human-only builds of three structures (S1 base/middle/top, S2 base/top, S3
base/middle/top) with Table 1's bounds, and six bag retrievals (human 15-30 s, robot 65-120 s).
Which bag each part needs is ours to choose (the paper does not say): S1 middle blue squares, S1
top green rectangles, S2 top pink squares, S3 middle yellow triangles, S3 top blue open squares and
red squares. A bag must be at the table (its retrieval ended) before the part that needs it begins.

The rules:

1. one bag at a time each: an agent does one activity at a time (always true of a plan);
2. the human retrieves at most one bag between structures: ``AtMostBetween("human", bags,
   boundaries=(S1 top, S2 top, S3 top), k=1)`` (see ``plan``), so the robot fetches at least three;
3. an announced activity is followed through: an activity, once begun, is ended by the same agent
   (no event can abandon it);
4. S1 and S2 are finished before S3 begins: ``S1 top -> S3 base`` and ``S2 top -> S3 base``.

Each structure is built bottom up: ``base -> middle -> top``. This function is for the bench and
the tests; the study's task builds its own plan from its YAML.
"""

from __future__ import annotations

from teamstudy.planning.plan import (
    Activity,
    Agent,
    AtMostBetween,
    Duration,
    EqualPartnersPlan,
    Ordering,
)

__all__ = ["BAG_FOR", "BUILDS", "paper_plan"]

# Table 1: human-only builds, seconds.
BUILDS: dict[str, tuple[float, float]] = {
    "s1_base": (45, 80),
    "s1_middle": (90, 145),
    "s1_top": (15, 50),
    "s2_base": (45, 90),
    "s2_top": (45, 90),
    "s3_base": (5, 70),
    "s3_middle": (35, 95),
    "s3_top": (25, 70),
}
# Which part needs which bag (our choice, stated in the study YAML).
BAG_FOR: dict[str, str] = {
    "bag_blue_squares": "s1_middle",
    "bag_green_rectangles": "s1_top",
    "bag_pink_squares": "s2_top",
    "bag_yellow_triangles": "s3_middle",
    "bag_blue_open_squares": "s3_top",
    "bag_red_squares": "s3_top",
}
HUMAN_RETRIEVAL = (15.0, 30.0)
ROBOT_RETRIEVAL = (65.0, 120.0)
STRUCTURE_ORDER = (
    ("s1_base", "s1_middle"),
    ("s1_middle", "s1_top"),
    ("s2_base", "s2_top"),
    ("s3_base", "s3_middle"),
    ("s3_middle", "s3_top"),
    ("s1_top", "s3_base"),
    ("s2_top", "s3_base"),
)


def paper_plan(
    *, time_scale: float = 1.0, human: str = "human", robot: str = "robot"
) -> EqualPartnersPlan:
    """The paper's plan, every duration multiplied by ``time_scale``.

    Returns
    -------
    EqualPartnersPlan
        14 activities (8 builds, 6 retrievals), 2 agents.
    """
    s = float(time_scale)
    builds = tuple(
        Activity(n, (Duration(human, lo * s, hi * s),)) for n, (lo, hi) in BUILDS.items()
    )
    bags = tuple(
        Activity(
            n,
            (
                Duration(human, HUMAN_RETRIEVAL[0] * s, HUMAN_RETRIEVAL[1] * s),
                Duration(robot, ROBOT_RETRIEVAL[0] * s, ROBOT_RETRIEVAL[1] * s),
            ),
        )
        for n in BAG_FOR
    )
    orderings = tuple(Ordering(a, b) for a, b in STRUCTURE_ORDER) + tuple(
        Ordering(bag, part) for bag, part in BAG_FOR.items()
    )
    rule = AtMostBetween(human, tuple(BAG_FOR), ("s1_top", "s2_top", "s3_top"), 1)
    return EqualPartnersPlan(
        agents=(Agent(human, human=True), Agent(robot)),
        activities=builds + bags,
        orderings=orderings,
        at_most=(rule,),
        name="chaski-paper",
    )
