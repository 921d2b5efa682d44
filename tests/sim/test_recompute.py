"""Every robot decision of simulated nav 1 and nav 2 trials, recomputed from the export alone.

The paper's equations are written again here, and V comes from pymdptoolbox: nothing is imported
from teamstudy's solver, task or agent. Only steps.csv and the configuration JSON are read.
"""

from __future__ import annotations

import csv
import json
import math
from collections import defaultdict
from pathlib import Path

import mdptoolbox.mdp
import numpy as np
import pytest
import scipy.sparse as sp

from teamstudy.core.settings import REPO_ROOT
from teamstudy.db.engine import session_factory
from teamstudy.services.export import export_all
from teamstudy.sim.runner import simulate

MOVES = {"idle": (0, 0), "N": (0, -1), "NE": (1, -1), "E": (1, 0), "SE": (1, 1),
         "S": (0, 1), "SW": (-1, 1), "W": (-1, 0), "NW": (-1, -1)}
ORDER = list(MOVES)
KIND = {"idle": "idle", "N": "cardinal", "E": "cardinal", "S": "cardinal", "W": "cardinal",
        "NE": "diagonal", "SE": "diagonal", "SW": "diagonal", "NW": "diagonal"}


def per_action(table: dict) -> dict:
    return {a: float(table.get(a, table.get(KIND[a]))) for a in ORDER}


class Model:
    """The navigation MDPs of one configuration, solved by pymdptoolbox's ValueIteration."""

    def __init__(self, config: dict) -> None:
        p = config["task"]["params"]
        self.w, self.h = p["width"], p["height"]
        self.goals = [(g["name"], tuple(g["cell"])) for g in p["goals"]]
        self.blocked = {tuple(c) for c in p.get("obstacles", [])}
        costs = per_action(p["costs"])
        self.effort = per_action(config["agent"]["effort"])
        solver = config["agent"]["solver"]
        assert solver["method"] == "value_iteration"
        n = self.w * self.h + 1
        self.values = []
        for _, goal in self.goals:
            P = [sp.lil_matrix((n, n)) for _ in ORDER]
            R = np.zeros((n, len(ORDER)))
            for y in range(self.h):
                for x in range(self.w):
                    s = y * self.w + x
                    for a, name in enumerate(ORDER):
                        if (x, y) == goal:
                            P[a][s, n - 1], R[s, a] = 1, p["goal_reward"]
                        elif self.legal((x, y), name):
                            t = self.move((x, y), name)
                            P[a][s, t[1] * self.w + t[0]], R[s, a] = 1, costs[name]
                        else:
                            P[a][s, s], R[s, a] = 1, -1e6
            for a in range(len(ORDER)):
                P[a][n - 1, n - 1] = 1
            vi = mdptoolbox.mdp.ValueIteration([m.tocsr() for m in P], R, solver["discount"],
                                               solver["epsilon"], solver["max_iter"])
            vi.run()
            self.values.append(np.array(vi.V))

    @staticmethod
    def move(c, a):
        return (c[0] + MOVES[a][0], c[1] + MOVES[a][1])

    def legal(self, c, a) -> bool:
        t = self.move(c, a)
        return a == "idle" or (0 <= t[0] < self.w and 0 <= t[1] < self.h and t not in self.blocked)

    def v(self, c) -> np.ndarray:
        return np.array([vals[c[1] * self.w + c[0]] for vals in self.values])


def eq6(model: Model, s, s2, previous):
    gains = [max(0.0, b - a) for a, b in zip(model.v(s), model.v(s2))]
    total = sum(gains)
    return list(previous) if total == 0 else [g / total for g in gains]


def decide(model: Model, s, belief, goal_r: int, weights: dict):
    """Algorithm 1 with eqs. 3-5 and 7, a_p = idle, ties to the fixed order (1e-9)."""
    actions = [a for a in ORDER if model.legal(s, a)]
    deltas = {a: model.v(model.move(s, a)) - model.v(s) for a in actions}
    scale = max(abs(d) for a in actions for d in deltas[a])
    out = {}
    for a in actions:
        expected = 0.0
        for i in range(len(model.goals)):
            expected = expected + belief[i] * deltas[a][i]
        value = 0.5 if scale == 0 else 0.5 * (expected / scale + 1)
        s2 = model.move(s, a)
        progress = [math.dist(s, g) - math.dist(s2, g) for _, g in model.goals]
        positive = [max(0.0, d) for d in progress]
        if a == "idle" or sum(positive) == 0:
            leg = 1 / len(model.goals)
        else:
            leg = positive[goal_r] / sum(positive)
        eff = model.effort[a]
        score = weights["effort"] * eff + weights["value"] * value + weights["legibility"] * leg
        out[a] = {"legibility": leg, "effort": eff, "value": value, "score": score}
    best = max(c["score"] for c in out.values())
    chosen = next(a for a in actions if out[a]["score"] >= best - 1e-9)
    return out, chosen


@pytest.fixture(scope="module")
def export_dir(tmp_path_factory) -> Path:
    from teamstudy.db.migrate import upgrade

    root = tmp_path_factory.mktemp("recompute")
    url = f"sqlite:///{root / 'sim.db'}"
    upgrade(url)
    simulate(REPO_ROOT / "studies" / "tasc-nav1.yaml", participants=9, seed=11, noise=0.2, database_url=url)
    simulate(REPO_ROOT / "studies" / "tasc-nav2.yaml", participants=4, seed=12, noise=0.2, database_url=url)
    with session_factory(url)() as db:
        export_all(db, root / "export")
    return root / "export"


def test_export_recomputes_every_robot_decision(export_dir: Path) -> None:
    configs = {}
    for path in (export_dir / "configs").glob("*.json"):
        data = json.loads(path.read_text())
        configs[data["hash"]] = data["config"]
    models = {h: Model(c) for h, c in configs.items()}
    with open(export_dir / "steps.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    trials = defaultdict(list)
    for row in rows:
        trials[(row["session_id"], int(row["trial_index"]))].append(row)
    checked = {"tasc-nav1": 0, "tasc-nav2": 0}
    conditions = defaultdict(set)
    for (_, _), steps in trials.items():
        steps.sort(key=lambda r: int(r["step_index"]))
        first = steps[0]
        config, model = configs[first["config_hash"]], models[first["config_hash"]]
        assert first["simulated"] == "1"
        weights = next(c["weights"] for c in config["conditions"] if c["name"] == first["condition"])
        conditions[first["study"]].add(first["condition"])
        names = [n for n, _ in model.goals]
        told = config["agent"]["robot_knows_goal"]
        belief = [1.0 if n == first["goal"] else 0.0 for n in names] if told else [1 / len(names)] * len(names)
        for index, row in enumerate(steps):
            assert int(row["step_index"]) == index
            s = (json.loads(row["state_before"])["x"], json.loads(row["state_before"])["y"])
            s2 = (json.loads(row["state_after"])["x"], json.loads(row["state_after"])["y"])
            assert model.move(s, row["action"]) == s2
            if row["actor"] == "human":
                assert row["decision"] == ""
                if not told:
                    belief = eq6(model, s, s2, belief)
                continue
            recorded = json.loads(row["decision"])
            goal_r = names.index(first["goal"]) if told else int(np.argmax(belief))
            candidates, chosen = decide(model, s, belief, goal_r, weights)
            assert recorded["chosen"] == chosen == row["action"]
            assert recorded["predicted_human_action"] == "idle"
            assert recorded["robot_goal"] == names[goal_r]
            assert list(recorded["belief"]) == names
            assert np.allclose(list(recorded["belief"].values()), belief, atol=1e-9, rtol=0)
            assert list(recorded["candidates"]) == list(candidates)
            for a, c in candidates.items():
                for key in ("legibility", "effort", "value", "score"):
                    assert abs(recorded["candidates"][a][key] - c[key]) < 1e-9, (a, key)
            checked[first["study"]] += 1
    assert checked["tasc-nav1"] > 100 and checked["tasc-nav2"] > 50
    assert conditions == {"tasc-nav1": {"value", "equal", "legibility"},
                          "tasc-nav2": {"value", "legibility"}}


def test_trial_measures_agree_with_the_steps(export_dir: Path) -> None:
    with open(export_dir / "steps.csv", newline="") as fh:
        steps = list(csv.DictReader(fh))
    with open(export_dir / "trials.csv", newline="") as fh:
        trials = list(csv.DictReader(fh))
    by_trial = defaultdict(list)
    for row in steps:
        by_trial[(row["session_id"], row["trial_index"])].append(row)
    configs = {}
    for path in (export_dir / "configs").glob("*.json"):
        data = json.loads(path.read_text())
        configs[data["hash"]] = data["config"]
    opposite = {a: next(b for b, d in MOVES.items() if d == (-dx, -dy)) for a, (dx, dy) in MOVES.items()}
    for t in trials:
        rows = sorted(by_trial[(t["session_id"], t["trial_index"])], key=lambda r: int(r["step_index"]))
        assert float(t["reward"]) == pytest.approx(sum(float(r["reward"]) for r in rows))
        assert int(t["path_length"]) == len(rows)
        counters = sum(
            1 for a, b in zip(rows, rows[1:])
            if a["actor"] == "robot" and b["actor"] == "human" and a["action"] != "idle"
            and b["action"] == opposite[a["action"]]
        )
        assert int(t["human_counter_moves"]) == counters
        params = configs[t["config_hash"]]["task"]["params"]
        costs = per_action(params["costs"])
        goal = next(tuple(g["cell"]) for g in params["goals"] if g["name"] == t["goal"])
        last = json.loads(rows[-1]["state_after"])
        reached = (last["x"], last["y"]) == goal
        assert t["status"] == ("succeeded" if reached else "failed")
        # The paper's trial reward: the goal reward plus the cost of every move by both agents.
        expected = (params["goal_reward"] if reached else 0) + sum(costs[r["action"]] for r in rows)
        assert float(t["reward"]) == pytest.approx(expected)
        assert int(t["human_moves"]) == sum(r["actor"] == "human" for r in rows)
