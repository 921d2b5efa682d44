"""A study as the participants of one level of its between-subjects factor meet it.

``level_config`` returns the configuration with that level's wording filled into every
participant-facing text (study/wording.py) and without the questionnaire, post-test sections,
items, open questions and post-study question given only to other levels. Everything a session shows, checks and
scores then reads this configuration (the page plan, the forms, the answers a page accepts,
the exclusions), so that a participant cannot see, or be required to answer, what their level is
not given. The snapshot (and its hash) is the whole study, as written.

``neutral_config`` is the study as it is shown before a participant has a level (the landing
page, the MTurk listing and preview, the study list, the "full" and "paused" pages, the
researcher's pages, the links ``teamstudy serve`` prints): every text with the factor's
``neutral`` wording, which names no level (schema.BetweenFactor says why).
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel

from teamstudy.study.schema import StudyConfig
from teamstudy.study.wording import fill_texts, substitute
from teamstudy.tasks.params import Location

__all__ = ["level_config", "neutral_config"]


def _given(levels: list[str] | None, level: str) -> bool:
    return levels is None or level in levels


def _replaced(node: Any, where: Location, value: Any) -> Any:
    """``node`` (a frozen model or a list) with the value at ``where`` replaced: copies along the
    path only."""
    if not where:
        return value
    head, rest = where[0], where[1:]
    if isinstance(node, list):
        copy = list(node)
        copy[head] = _replaced(node[head], rest, value)  # type: ignore[index]
        return copy
    assert isinstance(node, BaseModel)
    return node.model_copy(update={str(head): _replaced(getattr(node, str(head)), rest, value)})


def level_config(config: StudyConfig, level: str | None) -> StudyConfig:
    """``config`` as the participants of ``level`` read it.

    Parameters
    ----------
    config
        A validated study (its placeholders all have values in every level).
    level
        A level of ``config.between_factor``; None for a study without one (or a session stored
        before the study had one), which gets ``config`` itself.

    Returns
    -------
    StudyConfig
        The level's configuration; item ids and order are kept, so that stored answers and the
        export's item ids mean the same in every level.

    Raises
    ------
    KeyError
        ``level`` is not a level of the study.

    Notes
    -----
    O(size of the study's texts). Not validated again (the study was, as a whole); callers keep
    the result (StudyRuntime.config_for).
    """
    factor = config.between_factor
    if factor is None or level is None:
        return config
    wording = factor.level(level).wording
    update: dict[str, Any] = {}
    q = config.questionnaire
    if q is not None:
        if not _given(q.levels, level):
            update["questionnaire"] = None
        else:
            update["questionnaire"] = q.model_copy(update={
                "items": [i for i in q.items if _given(i.levels, level)],
                "open_questions": [o for o in q.open_questions if _given(o.levels, level)],
                "questions": [x for x in q.questions if _given(x.levels, level)]})
    # A post-test section given to other levels only is left out (validation ensures a section
    # given to a level keeps a statement or a question for it).
    update["post_test"] = [
        section.model_copy(update={
            "items": [i for i in section.items if _given(i.levels, level)],
            "open_questions": [o for o in section.open_questions if _given(o.levels, level)],
            "questions": [x for x in section.questions if _given(x.levels, level)]})
        for section in config.post_test if _given(section.levels, level)]
    if config.post_study is not None and not _given(config.post_study.levels, level):
        update["post_study"] = None
    mine = config.model_copy(update=update)
    for where, text in mine.participant_texts():
        worded = substitute(text, wording)
        if worded != text:
            mine = _replaced(mine, where, worded)
    return mine


def neutral_config(config: StudyConfig) -> StudyConfig:
    """``config`` as it is shown before a participant has a level: the between_factor's
    ``neutral`` wording filled into every text whose placeholders it all gives values (every
    text shown before assignment, schema.StudyConfig.pre_assignment_texts, is one: validation
    ensures it); a text naming a placeholder it has no value for is kept as written (such a text
    is shown only to a participant with a level).

    Parameters
    ----------
    config
        A validated study.

    Returns
    -------
    StudyConfig
        ``config`` itself without a between_factor (its texts are shown as written) or without
        neutral wording; else a copy along the texts that change. Not for a session: a session
        with a level reads level_config's.

    Notes
    -----
    O(size of the study's texts), a few microseconds a text with a placeholder; nothing is
    validated again.
    """
    factor = config.between_factor
    if factor is None or not factor.neutral:
        return config
    mine = config
    seen: set[tuple[object, ...]] = set()
    for where, text in [*config.participant_texts(), *config.pre_assignment_texts()]:
        if where in seen:
            continue
        seen.add(where)
        worded = fill_texts(text, factor.neutral)
        if worded != text:
            mine = _replaced(mine, where, worded)
    return mine
