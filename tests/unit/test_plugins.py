"""Every registered task and teammate plugs in the same way (Gymnasium's check_env idea), and the
layers above name none of them.

The conformance check plays a whole trial of every shipped study through its task's play adapter
alone (no database, no web): the plug-in's own simulated participant chooses each event from a view
built by the adapter, every event it sends validates as one of the plug-in's event models, every
stored row is JSON, and the measures fill the plug-in's export columns.
"""

from __future__ import annotations

import ast
import json
from pathlib import Path

import numpy as np
import pytest

from teamstudy.agents.registry import AGENTS
from teamstudy.core.settings import REPO_ROOT
from teamstudy.study.loader import load_studies
from teamstudy.study.runtime import StudyRuntime
from teamstudy.tasks.play import EventConflict, PlayedStep, TrialPlay
from teamstudy.tasks.registry import PLUGINS, event_models

STUDIES = load_studies(REPO_ROOT / "studies")
PACKAGE = REPO_ROOT / "backend" / "teamstudy"


def test_registry_ids_are_versioned_and_event_types_unique() -> None:
    assert all("-v" in task_id for task_id in PLUGINS)
    names = [t for p in PLUGINS.values() for t in p.event_types]
    assert len(names) == len(set(names)) == len(event_models())


def test_every_task_has_its_page_its_template_and_its_dictionary_section() -> None:
    for p in PLUGINS.values():
        assert (REPO_ROOT / "frontend" / "static" / "js" / p.page / "main.js").is_file(), p.task_id
        assert (REPO_ROOT / "frontend" / "templates" / f"play_{p.page}.html").is_file(), p.task_id
        section = p.dictionary.read_text(encoding="utf-8")
        assert section.startswith("### ") and section in (REPO_ROOT / "docs" / "data-dictionary.md").read_text()
        for column in p.trial_columns:
            assert f" {column}" in section, f"{p.task_id}: the dictionary does not explain {column}"
        assert set(p.agents) <= set(AGENTS), p.task_id


def _named_imports(path: Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return names


PLUGIN_PACKAGES = {f"teamstudy.tasks.{d.name}" for d in (PACKAGE / "tasks").iterdir() if (d / "__init__.py").exists()} | \
                  {f"teamstudy.agents.{d.name}" for d in (PACKAGE / "agents").iterdir() if (d / "__init__.py").exists()}
ABOVE = sorted(p for layer in ("services", "api", "study", "sim", "analysis") for p in (PACKAGE / layer).rglob("*.py"))


def test_the_plugin_packages_are_found() -> None:
    assert {"teamstudy.tasks.gridworld", "teamstudy.tasks.tower", "teamstudy.agents.tasc"} <= PLUGIN_PACKAGES


@pytest.mark.parametrize("path", ABOVE, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_layer_above_names_a_task_or_a_teammate(path: Path) -> None:
    """services, api, study and sim reach tasks and teammates through the registries only."""
    for name in _named_imports(path):
        named = [p for p in PLUGIN_PACKAGES if name == p or name.startswith(p + ".")]
        assert not named, f"{path.relative_to(PACKAGE)} imports {name}: use tasks.registry / agents.registry"


def _view(runtime: StudyRuntime, play: TrialPlay, goal_known: bool) -> dict:
    trial = {"step_index": play.next_step, "goal": play.goal if goal_known else None,
             **runtime.adapter.trial_view(play, active=True)}
    return {"status": "playing", "task": runtime.adapter.task_view(), "trial": trial}


@pytest.mark.parametrize("study_id", sorted(STUDIES))
def test_a_trial_plays_through_its_adapter_alone(study_id: str, cache_dir) -> None:
    study = STUDIES[study_id]
    runtime = StudyRuntime(study, cache_dir)
    plugin = runtime.plugin
    clock = [0]  # the server's clock: each event takes 700 ms, and a participant's wait its own time
    stored: list[PlayedStep] = []
    play = TrialPlay(goal=runtime.task.goal_names[0], condition=study.conditions[0].name, practice=False,
                     simulated=True, state=None, next_step=0, belief=None, started_ms=0,
                     now_ms=lambda: clock[0], history=lambda: list(stored))
    advance = getattr(runtime.adapter, "advance", None)
    models = {m.model_fields["type"].annotation.__args__[0]: m for m in plugin.events}

    def keep_rows() -> None:
        for s in play.steps:
            json.dumps([s.before, s.after, s.decision, s.details])
            stored.append(PlayedStep(s.step_index, s.actor, s.action))
        play.steps.clear()
        play.predictions.clear()

    done, events = runtime.adapter.begin(play)
    keep_rows()
    participant = plugin.participant(np.random.default_rng(1), 0.0)
    for _ in range(2000):
        if done:
            break

        def send(body: dict) -> dict:
            nonlocal done
            clock[0] += 700
            event = models[body["type"]].model_validate(body)  # what the participant sends is an event
            if advance is not None:
                done = advance(play) or done
                keep_rows()
            try:
                done, reply = runtime.adapter.apply(play, event)
            except EventConflict:
                reply = {}
            keep_rows()
            return {**_view(runtime, play, study.task.participant_knows_goal), **reply,
                    "status": "done" if done else "playing"}

        def look() -> dict:
            nonlocal done
            if advance is not None:
                done = advance(play) or done
                keep_rows()
            return {**_view(runtime, play, study.task.participant_knows_goal), "status": "done" if done else "playing"}

        def wait(ms: int) -> dict:
            clock[0] += ms
            return look()

        participant.play_step(look(), send, look, False, wait)
    assert done, f"{study_id}: the trial did not end"
    measures = runtime.adapter.measures(play)
    assert measures["status"] in ("succeeded", "failed")
    assert 0 <= measures["human_moves"] <= sum(1 for s in stored if s.actor == "human")
    values = plugin.trial_values(measures, [])
    assert set(values) == set(plugin.trial_columns)
    json.dumps(runtime.adapter.task_view())


@pytest.mark.parametrize("study_id", sorted(STUDIES))
def test_tasc_tasks_expose_their_mdps(study_id: str, cache_dir) -> None:
    """A task TASC plays exports its goal MDPs, its legal moves and its state as JSON."""
    runtime = StudyRuntime(STUDIES[study_id], cache_dir)
    if "tasc" not in runtime.plugin.agents:
        pytest.skip("not a TASC task")
    task = runtime.task
    assert set(task.goal_mdps) == set(task.goal_names)
    start = task.initial_state()
    for mdp in task.goal_mdps.values():
        assert mdp.n_actions == len(task.actions)
        assert 0 <= task.state_index(start) < mdp.n_states - 1  # the last state is the terminal
        assert "idle" in task.legal_actions(start)
        for action in task.legal_actions(start):
            nxt = task.successor(start, action)
            assert 0 <= task.state_index(nxt) < mdp.n_states
            assert task.state_from_json(task.state_json(nxt)) == nxt
    for agent in runtime.agents.values():
        belief = agent.initial_belief(None)
        assert np.allclose(belief, 1 / len(task.goal_names))
        simultaneous = hasattr(task, "block_moves")
        decision = agent.decide_simultaneous(start, belief, None) if simultaneous else agent.decide(start, belief)
        assert decision.chosen in task.legal_actions(start)
        assert list(decision.candidates) == list(task.legal_actions(start))
        for c in decision.candidates.values():
            assert 0 <= c.legibility <= 1 and 0 <= c.effort <= 1 and 0 <= c.value <= 1


PLUGIN_MODULES = sorted(p for kind in ("tasks", "agents") for d in (PACKAGE / kind).iterdir()
                        if (d / "__init__.py").exists() for p in d.rglob("*.py"))


@pytest.mark.parametrize("path", PLUGIN_MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_a_plugin_names_no_other_plugin(path: Path) -> None:
    """A task package knows no other task and no teammate; a teammate reaches its task through the
    protocol the task publishes (its ``teammate`` module, the only one of a task a teammate may
    import), never through the task's own code (the registries join them)."""
    own = "teamstudy." + ".".join(path.relative_to(PACKAGE).parts[:2])
    is_teammate = path.relative_to(PACKAGE).parts[0] == "agents"
    for name in _named_imports(path):
        named = [p for p in PLUGIN_PACKAGES if (name == p or name.startswith(p + ".")) and p != own]
        published = is_teammate and name.startswith("teamstudy.tasks.") and name.endswith(".teammate")
        assert not named or published, f"{path.relative_to(PACKAGE)} imports {name}"
