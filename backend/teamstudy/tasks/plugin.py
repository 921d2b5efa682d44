"""What a task package registers: everything the layers above need of a task, so that none of them
names one (``tasks/registry.py`` lists the plug-ins; ``tests/unit/test_plugins.py`` checks that
``services``, ``api`` and ``study`` import no task package by name).

A plug-in holds:
- ``task_class``: builds the task from the study's ``task.params`` (``from_params``), checks them
  (``params_model``) and estimates their size (``estimate_size``) before anything is built;
- ``adapter``: the play adapter (tasks/play.py) of one study configuration, given its task, its
  teammates by condition and its PlaySetup;
- ``events``: the participant events the page may send (pydantic models with a unique ``type``);
- ``page``: the participant page's template, which loads ``frontend/static/js/<page>/main.js``;
- ``participant``: the simulated participant that decides moves from the view (the HTTP driver
  that sends them stays in ``sim/``);
- ``agents``: the teammate types (``agent.type``) the task can play with;
- ``trial_columns``: its columns of ``trials.csv``, filled from the trial's measures
  (``trial_values``);
- ``dictionary``: its section of the data dictionary (markdown);
- ``agent_problems``: rules that tie a teammate's section to the task (e.g. TASC on the navigation
  task needs ``effort``), given one ``agent:`` section as a plain mapping (the study's, and each
  condition's own), with locations inside that section;
- ``snapshot_extras``: what the configuration snapshot keeps beside the study (under
  ``compiled``), computed from the task's parameters (e.g. a compiled plan), so that the export
  alone is enough to check the data against it;
- ``extra_exports``: files of its own in the export, each filled from every trial's steps;
- ``replay_frame``: (optional) one step's board as SVG, for the researcher's replay.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from teamstudy.tasks.analysis_spec import TaskAnalysis
from teamstudy.tasks.params import Location
from teamstudy.tasks.play import PlayAdapter, PlaySetup, TaskEvent
from teamstudy.tasks.replay import ReplayFrame

__all__ = ["ExportFile", "PlayableTask", "SimulatedParticipant", "TaskPlugin"]


class PlayableTask(Protocol):
    """What the session service asks of a built task (``task_class.from_params(...)``): its goals.

    A session's test trials play ``goal_names`` (each once, in random or YAML order; a name may
    repeat: the assembly task plays "all" twice); its practice trials draw from
    ``practice_goal_names`` when the task has it (else from ``goal_names``).
    """

    @property
    def goal_names(self) -> tuple[str, ...]: ...


@dataclass(frozen=True)
class ExportFile:
    """A file of a task's own in the export: ``rows(trial, steps)`` gives a trial's rows after the
    shared leading columns (participant_id, session_id, study, condition, trial_index, practice);
    ``trial`` holds ``goal`` and ``started_ms``, each step ``step_index``, ``actor``, ``action``,
    ``t_ms``, ``details`` and ``decision`` (as steps.csv)."""

    name: str
    columns: tuple[str, ...]
    rows: Callable[[Mapping[str, Any], Sequence[Mapping[str, Any]]], Sequence[Sequence[Any]]]


class SimulatedParticipant(Protocol):
    """A simulated participant's decisions, made from the participant's view alone.

    ``play_step`` makes one move of a running trial through ``send(event) -> view`` (the HTTP
    driver posts the event and returns the server's answer, or the current view on a 409),
    ``reload() -> view`` (the page reloaded) and ``wait(ms) -> view`` (time passes, as the
    participant builds or watches; the driver moves the server's virtual clock, or sleeps when it
    plays a real server, and returns the view then); with ``refresh`` it reloads once in the middle
    of the move, as a participant who presses F5 would. Returns the view after the move, and
    whether it reloaded (a participant who refreshes does so once). A turn-based task never waits.
    """

    def new_trial(self) -> None: ...

    def observe(self, view: dict[str, Any], event: dict[str, Any]) -> None: ...

    def play_step(self, view: dict[str, Any], send: Callable[[dict[str, Any]], dict[str, Any]],
                  reload: Callable[[], dict[str, Any]], refresh: bool,
                  wait: Callable[[int], dict[str, Any]]) -> tuple[dict[str, Any], bool]: ...


@dataclass(frozen=True)
class TaskPlugin:
    """One task, as the registry knows it."""

    task_id: str
    task_class: Any
    adapter: Callable[[Any, Mapping[str, Any], PlaySetup], PlayAdapter]
    events: tuple[type[TaskEvent], ...]
    page: str
    participant: Callable[[np.random.Generator, float], SimulatedParticipant]
    agents: tuple[str, ...]
    dictionary: Path
    trial_columns: tuple[str, ...] = ()
    trial_values: Callable[[Mapping[str, Any], Sequence[Any]], Mapping[str, Any]] = field(
        default=lambda measures, predictions: {})
    agent_problems: Callable[[Mapping[str, Any]], list[tuple[Location, str]]] = field(
        default=lambda section: [])
    asks_predictions: bool = False
    #: Its trials.csv columns appear in every export, even one without its trials (the TASC tasks':
    #: exports have had them from the first); a new task's appear only beside its own trials.
    always_exported: bool = False
    snapshot_extras: Callable[[Mapping[str, Any]], dict[str, Any]] = field(default=lambda params: {})
    extra_exports: tuple[ExportFile, ...] = ()
    #: What ``teamstudy analyze`` analyses and plots of its trials (tasks/analysis_spec.py).
    analysis: TaskAnalysis = field(default_factory=TaskAnalysis)
    #: Draws one step's board as a small SVG document (tasks/replay.py), for the researcher's
    #: replay; None: the replay shows the step as text only.
    replay_frame: Callable[[ReplayFrame], str] | None = None

    @property
    def event_types(self) -> tuple[str, ...]:
        return tuple(e.event_type() for e in self.events)
