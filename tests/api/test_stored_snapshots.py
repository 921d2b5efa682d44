"""A session stored before the study rules were tightened still runs and exports: its snapshot is
read back as the rules then did (unknown task parameters ignored), never refused."""

from __future__ import annotations

import json

from teamstudy.db.engine import session_factory
from teamstudy.db.models import ConfigSnapshot, StudySession
from teamstudy.services.catalog import snapshot_of
from teamstudy.services.export import export_all
from teamstudy.study.schema import StudyConfig
from tests.utils import to_trials

OLD = "0ld5napsh0t00001"


def test_an_old_snapshot_with_a_typo_still_runs_and_exports(client, db_url, catalog, tmp_path) -> None:
    snapshot = snapshot_of(catalog.studies["tasc-nav1"])
    snapshot["task"]["params"] = {**snapshot["task"]["params"], "goal_rewrad": 5}  # passed silently then
    config = StudyConfig.from_snapshot(snapshot)
    assert "goal_rewrad" not in config.task.params
    assert config.task.params["goal_reward"] == snapshot["task"]["params"]["goal_reward"]
    created = client.post("/api/studies/tasc-nav1/sessions", json={}).json()
    sid = created["session_id"]
    with session_factory(db_url)() as db:
        db.add(ConfigSnapshot(hash=OLD, study_id="tasc-nav1", config=snapshot))
        db.flush()
        db.get(StudySession, sid).config_hash = OLD
        db.commit()
    view = to_trials(client, client.get(f"/api/sessions/{sid}").json())
    view = client.post(f"/api/sessions/{sid}/trials/{view['trial']['index']}/start").json()
    moved = client.post(f"/api/sessions/{sid}/events",
                        json={"type": "move", "step_index": view["trial"]["step_index"], "action": "idle"})
    assert moved.status_code == 200 and moved.json()["trial"]["step_index"] > view["trial"]["step_index"]
    with session_factory(db_url)() as db:
        export_all(db, tmp_path, key=b"k")
    stored = json.loads((tmp_path / "configs" / f"{OLD}.json").read_text())
    assert stored["config"]["task"]["params"]["goal_rewrad"] == 5  # the export keeps it as stored


def test_an_old_snapshot_read_as_the_rules_then_did() -> None:
    """A float grid size (cut to an int then) and a completion link on a host now refused."""
    from teamstudy.study.loader import load_study
    from teamstudy.core.settings import REPO_ROOT

    snapshot = snapshot_of(load_study(REPO_ROOT / "studies" / "tasc-nav2.yaml"))
    snapshot["task"]["params"] = {**snapshot["task"]["params"], "width": 10.0}
    snapshot["recruitment"]["prolific_completion_url"] = "https://prolific.example/done"
    config = StudyConfig.from_snapshot(snapshot)
    assert config.task.params["width"] == 10 and isinstance(config.task.params["width"], int)
    assert config.recruitment.prolific_completion_url == "https://prolific.example/done"
    from teamstudy.study.runtime import StudyRuntime

    assert StudyRuntime(config).task.spec.width == 10
