"""What a participant's page is shown: the task, the car, whose turn, the legal moves.

The condition and the robot's weights are never included (participants are blind to condition).
"""

from __future__ import annotations

from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from teamstudy.db.models import StudySession, Trial
from teamstudy.study.runtime import StudyRuntime
from teamstudy.study.schema import Robot
from teamstudy.study.teammates import preference_choices, teammates
from teamstudy.tasks.gridworld.rules import apply_move
from teamstudy.tasks.tower.rules import MOVE_AREAS, TowerState, parse_action

__all__ = ["session_view"]


def _cell(c: tuple[int, int]) -> dict[str, int]:
    return {"x": c[0], "y": c[1]}


def _outcome(trial: Trial) -> dict[str, Any]:
    return {
        "index": trial.trial_index,
        "status": trial.status,
        "reward": trial.reward,
        "moves": trial.path_length,
        "practice": trial.practice,
        "exhaustion": trial.exhaustion,
        "restarts": trial.restarts,
    }


def _robot(robot: Robot) -> dict[str, str]:
    return {"name": robot.name, "color": robot.color}


def _form(runtime: StudyRuntime, page: dict[str, Any], order: list[str]) -> dict[str, Any]:
    """What a form page asks, as its HTML shows it (for API clients such as simulated
    participants): ``required`` says which questions must be answered before the page is accepted."""
    config = runtime.config
    kind = page["kind"]
    robots = teammates(config, order)
    if kind == "questionnaire" and config.questionnaire is not None:
        q = config.questionnaire
        return {"kind": kind, "points": q.scale.points, "labels": q.scale.labels,
                "teammate": _robot(robots[page["condition"]]),
                "items": [{"id": i.id, "text": i.text, "required": q.is_required(i)} for i in q.items]}
    if kind == "post_study" and config.post_study is not None:
        return {"kind": kind, "question": config.post_study.question,
                "choices": preference_choices(config, order), "required": config.post_study.required}
    if kind == "demographics" and config.demographics is not None:
        d = config.demographics
        return {"kind": kind, "ask_age": d.ask_age, "genders": d.genders, "required": d.required}
    if kind == "consent" and config.consent is not None:
        return {"kind": kind, "paragraphs": config.consent.paragraphs}
    if kind in ("new_teammate", "practice_over"):
        return {"kind": kind, "teammate": _robot(robots[page["condition"]])}
    return {"kind": kind}


def _tower_task(runtime: StudyRuntime) -> dict[str, Any]:
    """The tower as the page draws it, and the pacing it needs to project the meter during a drag
    (``exhaustion_rate`` percent per second held, at most ``drag_cap_ms``); the server's value
    replaces the projection at the drop."""
    spec, pacing = runtime.task.spec, runtime.task.pacing  # type: ignore[union-attr]
    return {
        "type": runtime.config.task.type,
        "blocks": [
            {"id": b, "color": spec.colors[b], "size": spec.sizes[b], "units": spec.size_units(b)}
            for b in range(spec.n_blocks)
        ],
        "distances": {"storage_prep": spec.distance_storage_prep, "prep_table": spec.distance_prep_table},
        "speed_cap": pacing.speed_cap,
        "idle_timeout_ms": int(pacing.idle_timeout_s * 1000),
        "exhaustion_limit": pacing.exhaustion_limit,
        "exhaustion_rate": pacing.exhaustion_rate,
        "drag_cap_ms": pacing.cap_ms,
        "participant_knows_goal": runtime.config.task.participant_knows_goal,
    }


def _tower_trial(runtime: StudyRuntime, trial: Trial, knows_goal: bool) -> dict[str, Any]:
    data = trial.task_state or {}
    spec = runtime.task.spec  # type: ignore[union-attr]
    state = TowerState.from_json(data)
    drops: dict[str, list[str]] = {}
    for b in range(spec.n_blocks):
        targets = []
        for action in runtime.task.block_moves(state, b):  # type: ignore[union-attr]
            parsed = parse_action(action)
            assert parsed is not None
            targets.append(MOVE_AREAS[parsed[0]][1])
        drops[str(b)] = targets
    pending = data.get("pending")
    return {
        "state": state.to_json(spec.n_blocks),
        "target": list(spec.tower(trial.goal)) if knows_goal else None,
        "exhaustion": data.get("exhaustion", 0.0),
        "restarts": data.get("restarts", 0),
        "reward": data.get("reward", 0.0),
        "legal_drops": drops,
        "pending": None if pending is None else {"block": pending["block"],
                                                  "started_by": pending["started_by"]},
    }


def session_view(db: Session, session: StudySession, runtime: StudyRuntime) -> dict[str, Any]:
    trials = db.scalars(
        select(Trial).where(Trial.session_id == session.id).order_by(Trial.trial_index)
    ).all()
    knows_goal = runtime.config.task.participant_knows_goal
    view: dict[str, Any] = {
        "session_id": session.id,
        "study_id": session.study_id,
        "trial_count": len(trials),
        "task": _tower_task(runtime) if runtime.is_tower else _grid_task(runtime),
        "previous_trial": None,
        "trial": None,
    }
    current = session.current_trial
    page = session.pages[session.page_index]
    # The trial just finished, to say how it went; on a trials page only one of that page's own
    # trials (null when the page begins), so that a part never opens with another part's result.
    if current > 0 and (page["kind"] != "trials" or current - 1 in page["trials"]):
        view["previous_trial"] = _outcome(trials[current - 1])
    view["page"] = {"index": session.page_index, "kind": page["kind"], "count": len(session.pages)}
    order = list(session.condition_order)
    if session.status == "completed":
        view["status"] = "completed"
        view["completion_code"] = session.completion_code
        return view
    if page["kind"] != "trials":
        view["status"] = "page"  # a form page: the browser reloads to show it
        view["form"] = _form(runtime, page, order)
        return view
    trial = trials[current]
    # The robot of this part, and the trial's place among this page's trials.
    view["teammate"] = _robot(teammates(runtime.config, order)[page["condition"]])
    place, count = page["trials"].index(trial.trial_index) + 1, len(page["trials"])
    info: dict[str, Any] = {
        "index": trial.trial_index,
        "number": trial.trial_index + 1,
        "label": f"{'Practice' if page.get('practice') else 'Trial'} {place} of {count}",
        "practice": trial.practice,
        "status": trial.status,
        "goal": trial.goal if knows_goal else None,
        "step_index": trial.next_step,
    }
    if runtime.is_tower:
        if trial.status == "active":
            info.update(_tower_trial(runtime, trial, knows_goal))
        elif knows_goal:
            info["target"] = list(runtime.task.spec.tower(trial.goal))  # type: ignore[union-attr]
    elif trial.status == "active" and trial.task_state:
        state = trial.task_state
        position = (int(state["x"]), int(state["y"]))
        your_turn = state["next_actor"] == "human"
        info.update(
            awaiting_prediction=state.get("awaiting_prediction"),
            position=_cell(position),
            next_actor=state["next_actor"],
            moves=state["moves"],
            reward=state["reward"],
            legal_moves=[
                {"action": a, **_cell(apply_move(position, a))}
                for a in runtime.task.legal_actions(position)  # type: ignore[arg-type]
            ]
            if your_turn and state.get("awaiting_prediction") is None
            else [],
        )
    view["status"] = "playing" if trial.status == "active" else "ready"
    view["trial"] = info
    return view


def _grid_task(runtime: StudyRuntime) -> dict[str, Any]:
    spec = runtime.task.spec  # type: ignore[union-attr]
    return {
        "type": runtime.config.task.type,
        "width": spec.width,
        "height": spec.height,
        "start": _cell(spec.start),
        "goals": [{"name": n, **_cell(c)} for n, c in spec.goals],
        "obstacles": [_cell(c) for c in sorted(spec.obstacles)],
        "participant_knows_goal": runtime.config.task.participant_knows_goal,
        "step_cap": spec.step_cap,
    }
