"""The parameters of ``kitting-v1`` as a study's ``task.params`` gives them, checked strictly.

Every duration here is in *plan seconds* (the paper instance's seconds,
``planning/tercio/paper_instance.json``), multiplied by ``time_scale`` when a trial runs; the
participant's own durations are real seconds measured in the training trial and are not scaled.
The defaults are the paper's structure (8 kits, kits 1-4 at the first inspection station and 5-8
at the second, D = 600 s, eq. 11's "kit 3 built before kit 4 is fetched") and the paper
instance's durations (the co-leader's 120 s fetch is the paper's; the others are ours).
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, model_validator

from teamstudy.tasks.params import FiniteFloat, Location, Name, TaskParams, located_problems, repeats

__all__ = ["DurationParams", "KitParams", "KittingParams", "PartParams", "PieceParams", "PrecedenceParams",
           "StationParams", "ID_PATTERN", "default_kits"]

#: Kit, part, piece and station names (they make subtask and manipulation names).
ID_PATTERN = r"^[a-z][a-z0-9_]{0,19}$"
Ident = Annotated[str, Field(pattern=ID_PATTERN)]
Seconds = Annotated[FiniteFloat, Field(ge=0, le=3600)]
Unit = Annotated[FiniteFloat, Field(ge=0, le=1)]
Color = Annotated[str, Field(pattern=r"^#[0-9a-fA-F]{6}$")]
Shape = Annotated[str, Field(pattern=r"^(brick|plate|round|slope|square)$")]


class DurationParams(TaskParams):
    """An agent's duration of one kind of subtask: expected, lower and upper bounds (plan s)."""

    #: The expected duration (plan seconds).
    expected: Seconds
    #: The lower bound (plan seconds).
    lower: Seconds
    #: The upper bound (plan seconds).
    upper: Seconds

    @model_validator(mode="after")
    def _ordered(self) -> DurationParams:
        if not 0 < self.lower <= self.expected <= self.upper:
            raise ValueError(f"need 0 < lower <= expected <= upper, got {self.lower}, {self.expected}, {self.upper}")
        return self


class PartParams(TaskParams):
    """A part of a kit, checked against the kit's list at the inspection station."""

    #: The part's id.
    name: Ident
    #: Its name on the page.
    label: Name
    #: Its colour, ``#rrggbb``.
    color: Color
    #: Its shape on the page.
    shape: Shape


class PieceParams(PartParams):
    """A piece the builder places into the kit's outline (``x``, ``y``: its place, 0..1)."""

    #: Its place in the kit's outline, from the left (0..1).
    x: Unit
    #: Its place in the kit's outline, from the top (0..1).
    y: Unit


class KitParams(TaskParams):
    """A part kit: a task of Tercio's (its fetch and its build)."""

    #: The kit's id (subtask names: ``<kit>.fetch``, ``<kit>.build``).
    name: Ident
    #: Its name on the page.
    label: Name
    #: The inspection station it is fetched at (a station's ``name``).
    station: Ident
    #: The parts checked at the inspection station.
    parts: list[PartParams] = Field(min_length=1, max_length=6)
    #: The pieces the builder places.
    pieces: list[PieceParams] = Field(min_length=1, max_length=6)


class StationParams(TaskParams):
    """An inspection (fetch) station: its kits are fetched there, one agent at a time (eq. 10)."""

    #: The station's id.
    name: Ident
    #: Its name on the page.
    label: Name
    #: Its place on the floor, from the left (0..1).
    x: Unit
    #: Its place on the floor, from the top (0..1).
    y: Unit


class PrecedenceParams(TaskParams):
    """``start(after) >= finish(before)``, subtask names ``k3.build`` / ``k4.fetch`` (eq. 11)."""

    #: The subtask that must finish first (``k3.build``).
    before: str = Field(pattern=r"^[a-z][a-z0-9_]{0,19}\.(fetch|build)$")
    #: The fetch that may start only then (``k4.fetch``).
    after: str = Field(pattern=r"^[a-z][a-z0-9_]{0,19}\.fetch$")


_COLORS = ("#e03131", "#1c7ed6", "#2f9e44", "#e0a800", "#ae3ec9", "#f76707", "#0ca678", "#495057")
_COLOR_NAMES = ("red", "blue", "green", "yellow", "purple", "orange", "teal", "grey")
_SHAPES = ("brick", "plate", "round", "slope", "square")


def default_kits() -> list[KitParams]:
    """Eight kits of three parts to check and three pieces to place, kits 1-4 at ``inspect_1``."""
    kits = []
    for i in range(1, 9):
        parts = [PartParams(name=f"p{j}", label=f"{_COLOR_NAMES[(i + j) % 8]} {_SHAPES[(i + j) % 5]}", color=_COLORS[(i + j) % 8],
                            shape=_SHAPES[(i + j) % 5]) for j in range(1, 4)]
        pieces = [PieceParams(name=n, label=f"{_COLOR_NAMES[(i + j) % 8]} {_SHAPES[(i + 2 * j) % 5]}", color=_COLORS[(i + j) % 8], shape=_SHAPES[(i + 2 * j) % 5],
                              x=0.2 + 0.3 * j, y=0.5 if j != 1 else 0.3) for j, n in enumerate("abc")]
        kits.append(KitParams(name=f"k{i}", label=f"Kit {i}", station="inspect_1" if i <= 4 else "inspect_2",
                              parts=parts, pieces=pieces))
    return kits


class KittingParams(TaskParams):
    """``task.params`` of ``kitting-v1``.

    ``subject_default``: the participant's durations before any training trial (a session that
    has none, e.g. a test of one condition alone); ``subject_lower_factor``: the lower bounds are
    the training's durations x 0.75 ("25% faster", as the paper sets them); ``subject_upper_factor``
    (ours, the paper gives none): the upper bounds are x 1.5, as the paper instance's.
    ``co_leader_label``: the co-leader's name on the page; it may name the study's between_factor
    placeholders (``{Co_leader}``), which the session view fills with the level's wording.
    """

    #: Every plan duration is multiplied by this when a trial runs (0.15: the co-leader's 120 s
    #: fetch takes 18 s).
    time_scale: FiniteFloat = Field(0.15, gt=0, le=1)
    #: D, every kit's deadline from the schedule's start (plan seconds; eq. 12).
    deadline_s: Seconds = 600.0
    #: Tercio's allocation iterations per schedule.
    iterations: int = Field(25, ge=1, le=100)
    #: The co-leader's fetch durations.
    co_leader_fetch: DurationParams = DurationParams(expected=120, lower=110, upper=135)
    #: The assistant's fetch durations.
    assistant_fetch: DurationParams = DurationParams(expected=60, lower=54, upper=66)
    #: The assistant's build durations.
    assistant_build: DurationParams = DurationParams(expected=85, lower=76.5, upper=93.5)
    #: The participant's fetch durations before a training trial has measured them.
    subject_fetch: DurationParams = DurationParams(expected=70, lower=52.5, upper=105)
    #: The participant's build durations before a training trial has measured them.
    subject_build: DurationParams = DurationParams(expected=95, lower=71.25, upper=142.5)
    #: The participant's lower bounds: the training's durations times this (the paper: 25% faster).
    subject_lower_factor: FiniteFloat = Field(0.75, gt=0, le=1)
    #: The participant's upper bounds: the training's durations times this (ours).
    subject_upper_factor: FiniteFloat = Field(1.5, ge=1, le=5)
    #: The co-leader's name on the page (may use the between_factor's placeholders).
    co_leader_label: Name = "Co-leader"
    #: The assistant's name on the page.
    assistant_label: Name = "Assistant"
    #: The inspection stations.
    stations: list[StationParams] = Field(default_factory=lambda: [
        StationParams(name="inspect_1", label="Inspection station 1", x=0.15, y=0.2),
        StationParams(name="inspect_2", label="Inspection station 2", x=0.85, y=0.2)], min_length=1, max_length=4)
    #: The kits (Tercio's tasks).
    kits: list[KitParams] = Field(default_factory=default_kits, min_length=1, max_length=12)
    #: Ordering constraints between subtasks (eq. 11).
    precedences: list[PrecedenceParams] = Field(
        default_factory=lambda: [PrecedenceParams(before="k3.build", after="k4.fetch")], max_length=20)

    @model_validator(mode="after")
    def _names(self) -> KittingParams:
        problems: list[tuple[Location, str]] = []
        for what, names in (("kits", [k.name for k in self.kits]), ("stations", [s.name for s in self.stations])):
            problems += [((what, i, "name"), f"repeats {names[j]!r} (at {j})") for i, j in repeats(names)]
        stations = {s.name for s in self.stations}
        for i, k in enumerate(self.kits):
            if k.station not in stations:
                problems.append((("kits", i, "station"), f"unknown station {k.station!r}"))
            for what, items in (("parts", k.parts), ("pieces", k.pieces)):
                names = [p.name for p in items]
                problems += [(("kits", i, what, a, "name"), f"repeats {names[b]!r}") for a, b in repeats(names)]
        kits = {k.name for k in self.kits}
        for i, p in enumerate(self.precedences):
            for end in ("before", "after"):
                if getattr(p, end).partition(".")[0] not in kits:
                    problems.append((("precedences", i, end), f"names no kit: {getattr(p, end)!r}"))
        if problems:
            raise located_problems(problems)
        return self
