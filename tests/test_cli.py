"""The teamstudy command, as a researcher types it."""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

from teamstudy.core.settings import REPO_ROOT
from tests.utils import SIM_KEY


def run(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "teamstudy.cli", *args], cwd=REPO_ROOT, capture_output=True, text=True,
        env={**os.environ, **(env or {})}, timeout=300,
    )


def test_validate_reports_ok_and_errors(tmp_path: Path) -> None:
    ok = run("validate", "studies/tasc-nav1.yaml", "studies/tasc-nav2.yaml")
    assert ok.returncode == 0
    assert "studies/tasc-nav1.yaml: ok (tasc-nav1, 3 conditions, between-subjects)" in ok.stdout
    bad = tmp_path / "bad.yaml"
    bad.write_text((REPO_ROOT / "studies/tasc-nav2.yaml").read_text().replace(
        "weights: {value: 0.7, effort: 0.0, legibility: 0.3}", "weights: {value: 0.7, effort: 0.2, legibility: 0.3}"))
    out = run("validate", str(bad))
    assert out.returncode == 1
    assert out.stderr.strip().endswith("conditions[1].weights: weights must sum to 1 (got 1.2)")
    assert f"{bad}:" in out.stderr


def test_simulate_then_export(tmp_path: Path) -> None:
    env = {"DATABASE_URL": f"sqlite:///{tmp_path / 'cli.db'}"}
    sim = run("simulate", "studies/tasc-nav1.yaml", "--participants", "3", "--seed", "4", "--quiet", env=env)
    assert sim.returncode == 0, sim.stderr
    assert "simulated 3 participants of tasc-nav1" in sim.stdout and "15 trials" in sim.stdout
    out = run("export", "--out", str(tmp_path / "out"), env=env)
    assert out.returncode == 0, out.stderr
    with open(tmp_path / "out" / "participants.csv") as fh:
        sessions = list(csv.DictReader(fh))
    assert len(sessions) == 3 and all(s["simulated"] == "1" for s in sessions)
    assert sorted(s["condition_order"] for s in sessions) == ['["equal"]', '["legibility"]', '["value"]']
    with open(tmp_path / "out" / "trials.csv") as fh:
        assert len(list(csv.DictReader(fh))) == 15  # a practice trial and four goals each
    assert len(list((tmp_path / "out" / "configs").glob("*.json"))) == 1


def test_serve_refuses_an_invalid_study(tmp_path: Path) -> None:
    (tmp_path / "broken.yaml").write_text("id: broken\ntitle: x\ndesign: between\n")
    out = run("serve", env={"STUDIES_DIR": str(tmp_path), "DATABASE_URL": f"sqlite:///{tmp_path / 'x.db'}"})
    assert out.returncode == 2
    assert "refusing to start" in out.stderr and "broken.yaml:1 task: Field required" in out.stderr


def test_simulate_drives_a_running_server(live_server) -> None:
    import httpx

    base, db_url = live_server
    out = run("simulate", "studies/tasc-tower.yaml", "--participants", "1", "--url", base, "--quiet",
              env={"SIMULATION_KEY": SIM_KEY})
    assert out.returncode == 0, out.stderr
    assert f"simulated 1 participants of tasc-tower on {base}: 7 trials" in out.stdout
    from sqlalchemy import select

    from teamstudy.db.engine import session_factory
    from teamstudy.db.models import StudySession

    with session_factory(db_url)() as db:
        towers = db.scalars(select(StudySession).where(StudySession.study_id == "tasc-tower",
                                                       StudySession.simulated.is_(True))).all()
    assert len(towers) == 1 and towers[0].status == "completed"
    assert httpx.get(f"{base}/api/sessions/{towers[0].id}").json()["status"] == "completed"
