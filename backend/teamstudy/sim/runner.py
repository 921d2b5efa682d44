"""Drive simulated participants through the participant API of a server (started here if needed)."""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import httpx
import numpy as np

from teamstudy.sim.human_model import GridHuman
from teamstudy.sim.tower_human import TowerHuman
from teamstudy.study.loader import load_study

__all__ = ["SimulationSummary", "in_process_server", "play_session", "simulate"]


@dataclass
class SimulationSummary:
    study: str
    url: str
    sessions: list[str] = field(default_factory=list)
    outcomes: list[dict[str, Any]] = field(default_factory=list)

    def __str__(self) -> str:
        rewards = [o["reward"] for o in self.outcomes]
        failed = sum(o["status"] == "failed" for o in self.outcomes)
        return (
            f"simulated {len(self.sessions)} participants of {self.study} on {self.url}: "
            f"{len(rewards)} trials, mean reward {np.mean(rewards) if rewards else float('nan'):.2f}, "
            f"{failed} stopped at the step cap (per-condition figures: teamstudy export)"
        )


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@contextmanager
def in_process_server(study_files: list[Path], database_url: str | None = None) -> Iterator[str]:
    """Serve the given studies from a thread; yields the base URL.

    The database is ``database_url``, by default the one DATABASE_URL names.
    """
    import uvicorn

    from teamstudy.core.settings import get_settings
    from teamstudy.db.migrate import upgrade
    from teamstudy.main import create_app
    from teamstudy.services.catalog import StudyCatalog

    settings = get_settings()
    if database_url:
        settings = settings.model_copy(update={"database_url": database_url})
    upgrade(settings.database_url)
    studies = {s.id: s for s in (load_study(p) for p in study_files)}
    app = create_app(settings, StudyCatalog(studies, settings.cache_dir))
    port = _free_port()
    server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 30
    while not server.started:
        if time.monotonic() > deadline or not thread.is_alive():
            raise RuntimeError("the in-process server did not start")
        time.sleep(0.02)
    try:
        yield f"http://127.0.0.1:{port}"
    finally:
        server.should_exit = True
        thread.join(timeout=10)


def _post(client: httpx.Client, url: str, body: dict[str, Any] | None = None) -> dict[str, Any]:
    response = client.post(url, json=body)
    if response.status_code == 409:
        return response.json()["state"]
    response.raise_for_status()
    return response.json()


def play_session(
    client: httpx.Client, study_id: str, rng: np.random.Generator, noise: float,
    *, condition: str | None = None, outcomes: list[dict[str, Any]] | None = None,
) -> dict[str, Any]:
    """Play one simulated participant to the end; returns the final view.

    Each finished trial's outcome, as the participant's page shows it, is appended to ``outcomes``.
    """
    body: dict[str, Any] = {"simulated": True, "seed": int(rng.integers(2**48))}
    if condition:
        body["condition"] = condition
    view = _post(client, f"/api/studies/{study_id}/sessions", body)
    sid = view["session_id"]
    if view["task"]["type"] == "tower-v1":
        return _play_tower(client, sid, view, TowerHuman(rng, noise), outcomes)
    human = GridHuman(rng, noise)
    for _ in range(10_000):
        if view["status"] == "completed":
            return view
        if view["status"] == "ready":
            human.new_trial()
            view = _post(client, f"/api/sessions/{sid}/trials/{view['trial']['index']}/start")
        else:
            action = human.choose(view)
            view = _post(
                client, f"/api/sessions/{sid}/actions",
                {"step_index": view["trial"]["step_index"], "action": action},
            )
        for event in view.get("events", []):
            human.observe(view, event)
        previous = view.get("previous_trial")
        if outcomes is not None and previous and view["status"] != "playing":
            if not outcomes or outcomes[-1].get("_key") != (sid, previous["index"]):
                outcomes.append({**previous, "_key": (sid, previous["index"])})
    raise RuntimeError(f"session {sid} did not finish")


def _note_outcome(view: dict[str, Any], sid: str, outcomes: list[dict[str, Any]] | None) -> None:
    previous = view.get("previous_trial")
    if outcomes is not None and previous and view["status"] != "playing":
        if not outcomes or outcomes[-1].get("_key") != (sid, previous["index"]):
            outcomes.append({**previous, "_key": (sid, previous["index"])})


def _play_tower(
    client: httpx.Client, sid: str, view: dict[str, Any], human: TowerHuman,
    outcomes: list[dict[str, Any]] | None,
) -> dict[str, Any]:
    for _ in range(20_000):
        if view["status"] == "completed":
            return view
        if view["status"] == "ready":
            view = _post(client, f"/api/sessions/{sid}/trials/{view['trial']['index']}/start")
            continue
        trial = view["trial"]
        pending = trial["pending"]
        if pending is not None:  # a step left under way (e.g. a retry): end it without a move
            block, to = pending["block"], None
        else:
            block, to = human.choose(view)
            _post(client, f"/api/sessions/{sid}/press", {"step_index": trial["step_index"], "block": block})
        view = _post(client, f"/api/sessions/{sid}/drop", {
            "step_index": trial["step_index"], "block": block, "to": to,
            "drag_ms": human.drag_ms(view, block, to),
        })
        _note_outcome(view, sid, outcomes)
    raise RuntimeError(f"session {sid} did not finish")


def simulate(
    study_file: Path, *, participants: int, seed: int = 0, url: str | None = None, noise: float = 0.1,
    database_url: str | None = None,
) -> SimulationSummary:
    """Play ``participants`` simulated participants; with no ``url`` a server is started here
    (on ``database_url``, by default DATABASE_URL's database)."""
    study = load_study(study_file)
    if url is None:
        with in_process_server([study_file], database_url) as local:
            return simulate(study_file, participants=participants, seed=seed, url=local, noise=noise)
    summary = SimulationSummary(study.id, url)
    with httpx.Client(base_url=url, timeout=30) as client:
        for i in range(participants):
            rng = np.random.default_rng([seed, i])
            final = play_session(client, study.id, rng, noise, outcomes=summary.outcomes)
            summary.sessions.append(final["session_id"])
    return summary
