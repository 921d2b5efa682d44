"""The parameters of ``assembly-v1`` as a study's ``task.params`` gives them, checked strictly.

Table 1 of the paper gives the human's duration bounds of every build and of every bag retrieval
(15-30 s) and the robot's (65-120 s). Which bag a part needs is not in the paper: the study file
states it (``parts[].bags``). Every duration is multiplied by ``time_scale`` when the trial runs.

Every time in these parameters is in *plan seconds* (the paper's seconds, before ``time_scale``),
the best time shown after a trial included (``best_time_plan_s``): a researcher who changes
``time_scale`` changes every duration and the best time together.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, model_validator

from teamstudy.tasks.params import FiniteFloat, Location, Name, TaskParams, located_problems, repeats

__all__ = ["AssemblyParams", "BagParams", "BoundsParams", "PartParams", "StructureParams", "ID_PATTERN"]

#: Structure, part and bag names: they make up activity names (``build:S1:middle``, ``fetch:red_squares``).
ID_PATTERN = r"^[A-Za-z0-9_]{1,40}$"
Ident = Annotated[str, Field(pattern=ID_PATTERN)]
Seconds = Annotated[FiniteFloat, Field(ge=0, le=3600)]


class BoundsParams(TaskParams):
    """A duration's bounds [lo, hi] in seconds, before ``time_scale``."""

    #: The shortest duration (plan seconds).
    lo: Seconds
    #: The longest duration (plan seconds).
    hi: Seconds

    @model_validator(mode="after")
    def _ordered(self) -> BoundsParams:
        if self.lo > self.hi:
            raise ValueError(f"lo ({self.lo} s) is above hi ({self.hi} s)")
        return self


class BagParams(TaskParams):
    """One bag of building material on the floor; either teammate may retrieve it."""

    #: The bag's id (activity names: ``fetch:<name>``).
    name: Ident
    label: Name                       # as the page and the commands say it: "Blue Squares"
    #: Its colour on the page, ``#rrggbb``.
    color: str = Field(pattern=r"^#[0-9a-fA-F]{6}$")
    #: The shape of its pieces on the page.
    shape: str = Field(pattern=r"^(square|rectangle|triangle|open_square)$")
    #: The participant's retrieval bounds.
    human: BoundsParams = BoundsParams(lo=15, hi=30)
    #: The robot's retrieval bounds.
    robot: BoundsParams = BoundsParams(lo=65, hi=120)


class PartParams(TaskParams):
    """One part of a structure (built by the human, bottom up), its bounds and the bags it needs."""

    #: The part's id (activity names: ``build:<structure>:<part>``).
    name: Ident
    #: The participant's build bounds (Table 1).
    human: BoundsParams
    #: The bags whose material the part needs (they must be retrieved before it begins).
    bags: list[Ident] = []
    pieces: int = Field(3, ge=1, le=8)  # how many pieces the page asks the participant to place


class StructureParams(TaskParams):
    """One structure: its parts bottom up, and the structures that must be finished before it begins."""

    #: The structure's id.
    name: Ident
    #: Its name on the page.
    label: Name
    #: Its parts, bottom up.
    parts: list[PartParams] = Field(min_length=1, max_length=6)
    #: Structures that must be finished before this one begins.
    after: list[Ident] = []


class AssemblyParams(TaskParams):
    """``task.params`` of an assembly study."""

    #: The structures to build (the test trial's goal ``all``).
    structures: list[StructureParams] = Field(min_length=1, max_length=6)
    #: The bags of material on the floor.
    bags: list[BagParams] = Field(min_length=0, max_length=12)
    #: Every duration is multiplied by this when a trial runs (0.4: the paper's 15-30 s retrieval
    #: takes 6-12 s).
    time_scale: Annotated[FiniteFloat, Field(gt=0, le=10)] = 0.4
    #: The structure built alone in the practice trial.
    practice_structure: Ident
    #: "Best time so far" in plan seconds (Table 1's seconds, i.e. at ``time_scale`` 1): the page
    #: shows ``best_time_plan_s * time_scale``, so it follows a change of ``time_scale``.
    best_time_plan_s: Annotated[FiniteFloat, Field(gt=0)] | None = None
    #: Deprecated: the best time in seconds *at this study's time_scale*, shown as given. Kept so
    #: that sessions stored before ``best_time_plan_s`` existed still load; a study file states
    #: ``best_time_plan_s``. Exactly one of the two is given.
    best_time_s: Annotated[FiniteFloat, Field(gt=0)] | None = None
    #: The human retrieves at most this many bags between structures (the paper's rule 2: one).
    human_bags_between_structures: int = Field(1, ge=0, le=12)

    @model_validator(mode="after")
    def _one_best_time(self) -> AssemblyParams:
        if (self.best_time_plan_s is None) == (self.best_time_s is None):
            raise ValueError("give best_time_plan_s (the best time in plan seconds, at time_scale 1; the page "
                             "shows it times time_scale)" if self.best_time_s is None else
                             "give best_time_plan_s or best_time_s, not both")
        return self

    @property
    def shown_best_time_s(self) -> float:
        """The best time the page shows, in the trial's (scaled) seconds."""
        if self.best_time_plan_s is not None:
            return round(self.best_time_plan_s * self.time_scale, 3)
        assert self.best_time_s is not None
        return self.best_time_s

    @model_validator(mode="after")
    def _names_fit(self) -> AssemblyParams:
        problems: list[tuple[Location, str]] = []
        bag_names = [b.name for b in self.bags]
        for i, first in repeats(bag_names):
            problems.append((("bags", i, "name"), f"bag {bag_names[i]!r} is already bags[{first}]"))
        names = [s.name for s in self.structures]
        for i, first in repeats(names):
            problems.append((("structures", i, "name"), f"structure {names[i]!r} is already structures[{first}]"))
        needed_by: dict[str, tuple[int, int]] = {}
        for i, s in enumerate(self.structures):
            parts = [p.name for p in s.parts]
            for j, first in repeats(parts):
                problems.append((("structures", i, "parts", j, "name"),
                                 f"part {parts[j]!r} is already parts[{first}] of {s.name}"))
            for j, part in enumerate(s.parts):
                for k, first in repeats(part.bags):
                    problems.append((("structures", i, "parts", j, "bags", k),
                                     f"{s.name} {part.name} needs bag {part.bags[k]!r} twice"))
                for k, bag in enumerate(part.bags):
                    where = ("structures", i, "parts", j, "bags", k)
                    if bag not in bag_names:
                        problems.append((where, f"unknown bag {bag!r}; bags are {', '.join(bag_names) or 'none'}"))
                    elif bag in needed_by and needed_by[bag] != (i, j):
                        a, b = needed_by[bag]
                        problems.append((where, f"bag {bag!r} is already needed by "
                                                f"{self.structures[a].name} {self.structures[a].parts[b].name}"))
                    needed_by.setdefault(bag, (i, j))
            for k, other in enumerate(s.after):
                if other not in names:
                    problems.append((("structures", i, "after", k), f"unknown structure {other!r}"))
                elif other == s.name:
                    problems.append((("structures", i, "after", k), f"{s.name} cannot come after itself"))
        for k, bag in enumerate(bag_names):
            if bag not in needed_by:
                problems.append((("bags", k, "name"), f"no part needs bag {bag!r}"))
        if self.practice_structure not in names:
            problems.append((("practice_structure",),
                             f"unknown structure {self.practice_structure!r}; structures are {', '.join(names)}"))
        elif any(self.structures[names.index(self.practice_structure)].after):
            problems.append((("practice_structure",), "a practice structure must not wait for another"))
        if not problems and _cycle(self.structures):
            problems.append((("structures",), "the structures' 'after' lists form a cycle"))
        if problems:
            raise located_problems(problems)
        return self


def _cycle(structures: list[StructureParams]) -> bool:
    after = {s.name: set(s.after) for s in structures}
    done: set[str] = set()
    while True:
        ready = [n for n, deps in after.items() if n not in done and deps <= done]
        if not ready:
            return len(done) < len(after)
        done.update(ready)
