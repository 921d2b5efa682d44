"""A session's trials, step by step, as the researcher replays them: the board each step began
from, the move, who made it, and the robot's explanation.

Per task, the board is drawn by the task plug-in's ``replay_frame`` hook (tasks/replay.py), and a
decision is explained by the teammate plug-in's ``explain`` hook (agents/explanation.py): this
module names neither a task nor a teammate. A step's ``details`` (the participant's drag time, the
tower's exhaustion after the step, a robot's spoken line) are shown as a table of their own.
Steps come in the order they were stored: by step index, and within one (the tower's time step)
the participant's row first, then the robot's.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from teamstudy.agents.explanation import ExplanationTable, key_values
from teamstudy.agents.registry import AGENTS
from teamstudy.db.models import Step, StudySession, Trial
from teamstudy.study.schema import StudyConfig
from teamstudy.tasks.registry import PLUGINS
from teamstudy.tasks.replay import ReplayFrame

__all__ = ["ReplayStep", "TrialReplay", "explanation_of", "trial_replays"]


@dataclass(frozen=True)
class ReplayStep:
    """One stored step: its position in the trial's replay (``number``, from 1), the stored
    ``step_index``, who made it, the action, the time into the trial (ms), the board before it as
    SVG (None when the task draws none), the explanation of the decision (robot steps) and the
    step's details."""

    number: int
    step_index: int
    actor: str
    action: str
    t_ms: int
    reward: float
    svg: str | None
    explanation: list[ExplanationTable]
    details: list[ExplanationTable]
    state_before: dict[str, Any]


@dataclass(frozen=True)
class TrialReplay:
    """One trial: its index, condition (name and label), goal, whether it was practice, its
    status and scalar measures as stored, and its steps in order."""

    trial_index: int
    condition: str
    condition_label: str
    goal: str
    practice: bool
    status: str
    measures: dict[str, Any]
    steps: list[ReplayStep] = field(default_factory=list)


def explanation_of(agent_type: str, decision: Mapping[str, Any] | None,
                   details: Mapping[str, Any] | None) -> list[ExplanationTable]:
    """A decision as tables, by the teammate plug-in's ``explain`` hook; a teammate without one,
    or a decision its hook cannot read (an older shape), as one key-value table."""
    if decision is None:
        return []
    plugin = AGENTS.get(agent_type)
    if plugin is not None and plugin.explain is not None:
        try:
            return plugin.explain(decision, details)
        except (KeyError, TypeError, ValueError, AttributeError):
            pass
    return key_values(decision, "Decision")


def _measures(t: Trial) -> dict[str, Any]:
    shared = {"reward": t.reward, "path_length": t.path_length, "human_moves": t.human_moves,
              "robot_moves": t.robot_moves, "task_time_s": None if t.task_time_ms is None else t.task_time_ms / 1000}
    # The scalar measures only: a list (the idle intervals) is in the export, not in a summary.
    return {k: v for k, v in {**shared, **(t.measures or {})}.items()
            if v is not None and isinstance(v, (bool, int, float, str))}


def trial_replays(db: Session, session: StudySession, config: StudyConfig, trials: list[Trial]) -> list[TrialReplay]:
    """Every trial of ``session`` (``trials``, in index order) with its stored steps.

    Parameters
    ----------
    db : the database session (one query: the session's steps).
    session : the study session.
    config : its configuration (its snapshot's).
    trials : its trials.

    Returns
    -------
    list[TrialReplay]
        One per trial, in trial order; a trial not yet begun has no steps.
    """
    query = select(Step).where(Step.session_id == session.id).order_by(Step.trial_index, Step.step_index, Step.id)
    steps_of: dict[int, list[Step]] = defaultdict(list)
    for st in db.scalars(query):
        steps_of[st.trial_index].append(st)
    draw = PLUGINS[config.task.type].replay_frame if config.task.type in PLUGINS else None
    out = []
    for t in trials:
        condition = config.condition(t.condition)
        agent_type = str(getattr(config.agent_for(condition), "type", ""))
        params = config.task_params_for(t.condition)
        replay = TrialReplay(t.trial_index, t.condition, condition.label or t.condition, t.goal, t.practice,
                             t.status, _measures(t))
        for number, st in enumerate(steps_of.get(t.trial_index, []), start=1):
            svg = draw(ReplayFrame(st.state_before, params, t.goal, st.actor, st.action, st.state_after)) if draw else None
            replay.steps.append(ReplayStep(
                number, st.step_index, st.actor, st.action, st.t_ms, st.reward, svg,
                explanation_of(agent_type, st.decision, st.details), key_values(st.details, "Details"),
                st.state_before))
        out.append(replay)
    return out
