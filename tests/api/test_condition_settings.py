"""Per-condition settings (issue 11 §3) through the HTTP API, on the example study
tests/unit/study/examples/per-condition.yaml: a condition plays its own grid (``task_params``),
its own robot, and five test trials from its two goals; the other plays the study's grid, one
trial per goal. The view shows each part's own grid; the trials are played and stored."""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
import yaml
from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import Trial
from teamstudy.services.catalog import StudyCatalog
from teamstudy.study.runtime import StudyRuntime
from teamstudy.study.schema import StudyConfig
from tests.api.test_mixed_design import _play_to_page
from tests.utils import EXAMPLES, example_catalog, pilot_client, to_trials

STUDY = "per-condition"


@pytest.fixture(scope="module")
def pc_catalog(cache_dir: Path) -> StudyCatalog:
    return example_catalog(cache_dir, STUDY)


@pytest.fixture
def client(db_url: str, cache_dir: Path, pc_catalog: StudyCatalog) -> Iterator[httpx.Client]:
    with pilot_client(db_url, cache_dir, pc_catalog) as c:
        yield c


def test_a_condition_plays_its_own_grid_robot_and_number_of_trials(client, db_url) -> None:
    view = to_trials(client, client.post(f"/api/studies/{STUDY}/sessions", json={}).json())
    sid = view["session_id"]
    with session_factory(db_url)() as db:
        trials = list(db.scalars(select(Trial).where(Trial.session_id == sid).order_by(Trial.trial_index)))
    goals = {c: [t.goal for t in trials if t.condition == c] for c in ("value", "legibility")}
    assert goals["value"] == ["A"]
    assert len(goals["legibility"]) == 5 and Counter(goals["legibility"][:4]) == {"B": 2, "C": 2}
    grids = {}
    while view["status"] != "completed":
        if view["status"] in ("ready", "playing"):
            condition = trials[view["trial"]["index"]].condition
            grids.setdefault(condition, (view["task"]["width"], [g["name"] for g in view["task"]["goals"]],
                                         view["teammate"]["name"]))
            view = _play_to_page(client, view)
        else:
            r = client.post(f"/api/sessions/{sid}/pages/{view['page']['index']}", json={"answers": {}})
            assert r.status_code == 200, r.text
            view = r.json()
    assert grids == {"value": (3, ["A"], "Robot Ada"), "legibility": (4, ["B", "C"], "Robot Max")}
    with session_factory(db_url)() as db:
        played = list(db.scalars(select(Trial).where(Trial.session_id == sid)))
    # All six played to their end (the participant idles: the robot reaches the goal, or the
    # step cap ends the trial); the value trial's goal is reached on the study's grid.
    assert len(played) == 6 and all(t.status in ("succeeded", "failed") for t in played)
    assert [t.status for t in played if t.condition == "value"] == ["succeeded"]


def test_each_condition_gets_its_own_task_and_teammates() -> None:
    config = StudyConfig.model_validate(yaml.safe_load((EXAMPLES / f"{STUDY}.yaml").read_text()))
    runtime = StudyRuntime(config)
    assert runtime.task_for("value").goal_names == ("A",) and runtime.task_for("legibility").goal_names == ("B", "C")
    assert runtime.task_for("value") is runtime.task  # the study's own parameters
    assert runtime.adapter_for("legibility") is not runtime.adapter_for("value")
    assert config.task_params_for("legibility")["height"] == 3  # the study's, where not replaced
    assert config.task_params_for("legibility")["width"] == 4


def test_condition_task_params_are_checked_by_the_task_model() -> None:
    data = yaml.safe_load((EXAMPLES / f"{STUDY}.yaml").read_text())
    data["conditions"][1]["task_params"] = {"width": "wide"}
    with pytest.raises(ValueError, match=r"conditions\[1\]\.task_params\.width: Input should be a valid integer"):
        StudyConfig.model_validate(data)
    data["conditions"][1]["task_params"] = {"widht": 4}
    with pytest.raises(ValueError, match=r"conditions\[1\]\.task_params\.widht: unknown key 'widht'; did you mean 'width'"):
        StudyConfig.model_validate(data)


def test_each_mturk_session_has_its_own_completion_code(client, db_url) -> None:
    """One code per session elsewhere than on Prolific (whose study has one fixed code: see
    tests/api/test_form_pages.py): a code shown to one worker cannot be reused by another."""
    from teamstudy.db.models import StudySession

    made = [client.post(f"/api/studies/{STUDY}/sessions", json={
        "platform": "mturk", "worker_id": f"A{k}TESTWORKER", "assignment_id": f"ASG{k}", "hit_id": "HIT1"}).json()
        for k in range(3)]
    with session_factory(db_url)() as db:
        codes = [db.get(StudySession, m["session_id"]).completion_code for m in made]
    assert len(set(codes)) == 3
    assert all(len(c) == 8 and c == c.upper() and int(c, 16) >= 0 for c in codes)
