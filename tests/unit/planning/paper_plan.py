"""The paper's plan (Table 1, section 4.2) as plain JSON data, written out by hand for the tests.

Bags per part are our choice (the paper does not say): S1 middle blue squares, S1 top green
rectangles, S2 top pink squares, S3 middle yellow triangles, S3 top blue open squares and red
squares. This fixture imports nothing of ours: ``backend/teamstudy/planning/paper_plan.py`` must
build the same plan.
"""

HUMAN_BUILDS = {
    "s1_base": (45, 80),
    "s1_middle": (90, 145),
    "s1_top": (15, 50),
    "s2_base": (45, 90),
    "s2_top": (45, 90),
    "s3_base": (5, 70),
    "s3_middle": (35, 95),
    "s3_top": (25, 70),
}
BAGS = {
    "bag_blue_squares": "s1_middle",
    "bag_green_rectangles": "s1_top",
    "bag_pink_squares": "s2_top",
    "bag_yellow_triangles": "s3_middle",
    "bag_blue_open_squares": "s3_top",
    "bag_red_squares": "s3_top",
}
BUILD_ORDER = [
    ("s1_base", "s1_middle"),
    ("s1_middle", "s1_top"),
    ("s2_base", "s2_top"),
    ("s3_base", "s3_middle"),
    ("s3_middle", "s3_top"),
    ("s1_top", "s3_base"),  # rule 4: S1 and S2 finished before S3 begins
    ("s2_top", "s3_base"),
]


def paper_plan_json() -> dict:
    """The plan in the JSON form of ``EqualPartnersPlan.to_json``."""
    activities = [
        {"name": n, "durations": [{"agent": "human", "lo": lo, "hi": hi}]}
        for n, (lo, hi) in HUMAN_BUILDS.items()
    ]
    activities += [
        {
            "name": n,
            "durations": [
                {"agent": "human", "lo": 15, "hi": 30},
                {"agent": "robot", "lo": 65, "hi": 120},
            ],
        }
        for n in BAGS
    ]
    orderings = [{"before": a, "after": b, "min_gap": 0, "max_gap": None} for a, b in BUILD_ORDER]
    orderings += [
        {"before": bag, "after": part, "min_gap": 0, "max_gap": None} for bag, part in BAGS.items()
    ]
    return {
        "name": "chaski-paper",
        "horizon": None,
        "agents": [{"name": "human", "human": True}, {"name": "robot", "human": False}],
        "activities": activities,
        "orderings": orderings,
        "deadlines": [],
        "occupancy": [],
        # Rule 2: at most one bag between the completions of structures (so the robot fetches >= 3).
        "at_most": [
            {
                "agent": "human",
                "counted": list(BAGS),
                "boundaries": ["s1_top", "s2_top", "s3_top"],
                "k": 1,
            }
        ],
    }
