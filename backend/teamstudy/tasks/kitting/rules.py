"""The kitting task's rules (pure): who may do what, and the manipulations of a subtask.

A subtask is Tercio's (``"k3.fetch"``, ``"k3.build"``, planning/tercio/problem.py). The
participant really does each one as manipulations on the page:

- fetch of kit k: ``walk`` (to k's inspection station), ``check:<part>`` for each of k's parts (in
  any order), ``carry`` (to the builder's build station): walk first, carry last;
- build of kit k: ``place:<piece>`` for each of k's pieces, in any order.

The server keeps the manipulations done; ``end`` is refused until all are done.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["AGENTS", "ASSISTANT", "CO_LEADER", "KINDS", "SUBJECT", "ManipulationRefused", "can_do",
           "kind_of", "kit_of", "manipulation_refusal", "manipulations", "manipulations_done", "subtask_name"]

SUBJECT, CO_LEADER, ASSISTANT = "subject", "co-leader", "assistant"
#: The three agents, in Tercio's order (the paper: the subject, the co-leader who only fetches,
#: the assistant who does both).
AGENTS = (SUBJECT, CO_LEADER, ASSISTANT)
KINDS = ("fetch", "build")


class ManipulationRefused(Exception):
    """A manipulation that does not fit: ``invalid`` (unknown for the subtask) or a conflict."""

    def __init__(self, message: str, *, invalid: bool) -> None:
        super().__init__(message)
        self.invalid = invalid


def subtask_name(kit: str, kind: str) -> str:
    """``"k3.fetch"``: as planning/tercio names subtasks."""
    return f"{kit}.{kind}"


def kit_of(subtask: str) -> str:
    """The kit of a subtask name."""
    return subtask.partition(".")[0]


def kind_of(subtask: str) -> str:
    """``fetch`` or ``build``."""
    return subtask.partition(".")[2]


def can_do(agent: str, subtask: str) -> bool:
    """The capabilities: the co-leader only fetches; the subject and the assistant do both."""
    return agent in AGENTS and (agent != CO_LEADER or kind_of(subtask) == "fetch")


def manipulations(kind: str, parts: Sequence[str], pieces: Sequence[str]) -> tuple[str, ...]:
    """The manipulations of a subtask of ``kind`` on a kit with these parts and pieces."""
    if kind == "fetch":
        return ("walk", *(f"check:{p}" for p in parts), "carry")
    return tuple(f"place:{p}" for p in pieces)


def manipulation_refusal(all_of: Sequence[str], done: Sequence[str], what: str) -> ManipulationRefused | None:
    """Why ``what`` may not be done now, or None.

    Parameters
    ----------
    all_of
        The subtask's manipulations (``manipulations``).
    done
        Those done so far, in order.
    what
        The one the participant sent.

    Returns
    -------
    ManipulationRefused or None
        ``invalid`` for a manipulation the subtask does not have; a conflict for a repeat (the
        event is idempotent by content), a check or a carry before the walk, a carry before every
        check.
    """
    if what not in all_of:
        return ManipulationRefused(f"{what!r} is not a manipulation of this subtask ({', '.join(all_of)})",
                                   invalid=True)
    if what in done:
        return ManipulationRefused(f"{what!r} is already done", invalid=False)
    if all_of[0] == "walk":
        if what != "walk" and "walk" not in done:
            return ManipulationRefused("walk to the station first", invalid=False)
        if what == "carry" and len(done) < len(all_of) - 1:
            return ManipulationRefused("check every part before carrying the kit", invalid=False)
    return None


def manipulations_done(all_of: Sequence[str], done: Sequence[str]) -> bool:
    """Whether every manipulation of the subtask is done."""
    return set(all_of) <= set(done)
