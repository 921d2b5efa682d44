"""Wording that changes by level of a between-subjects factor: explicit ``{placeholders}``.

A text given to the participant may name a placeholder, ``{coleader}``, that each level of the
study's ``between_factor`` fills with its own wording (``robot`` in one level, ``human co-leader``
in the other). Only a placeholder is ever replaced, and only by the value its level gives.

Why placeholders rather than replacing words: a rule such as "replace *robot* by *human
co-leader*" must decide what to do with *robots*, *robotic*, *Robot* at the start of a sentence,
*PR2's*, or a *robot* inside a quoted name, and every such decision can surprise a researcher
who reads the text after the rule ran. A placeholder says in the text itself where the wording
changes; nothing else changes; and a placeholder a level has no value for is found when the
study is validated, at the text that names it (see ``schema.StudyConfig``), never shown to a
participant as ``{coleader}``. The paper's substitution ("with the word 'robot' and the phrase
'human worker' each replaced by 'human co-leader'", Tercio section 4) is written as two
placeholders, one for each phrase, or one when they coincide. A capitalized form is its own
placeholder (``{Coleader}``): nothing is capitalized behind the researcher's back.

Syntax: ``{name}`` with ``name`` a letter or underscore then letters, digits or underscores;
``{{`` and ``}}`` write a literal brace; any other brace is an error (``{co leader}`` is a typo,
not a literal). A study without ``between_factor`` shows its texts exactly as written.

Before a participant has a level (it is given at Start), the texts shown then (the landing page,
the MTurk listing, the study list: ``StudyConfig.pre_assignment_texts``) read the factor's
``neutral`` wording, which names no level (schema.BetweenFactor, level_view.neutral_config).
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

__all__ = ["PLACEHOLDER_NAME", "WordingError", "fill_texts", "placeholders", "substitute"]

#: What a placeholder's name (and a level's ``wording`` key) may be.
PLACEHOLDER_NAME = r"^[A-Za-z_][A-Za-z0-9_]*$"
_TOKEN = re.compile(r"\{\{|\}\}|\{([A-Za-z_][A-Za-z0-9_]*)\}|\{[^{}]*\}|[{}]")


class WordingError(ValueError):
    """A text whose braces are not placeholders (``{co leader}``, a lone ``{``)."""


def _pieces(text: str) -> list[tuple[str, bool]]:
    """``text`` as (literal, False) and (placeholder name, True) pieces, in order."""
    pieces: list[tuple[str, bool]] = []
    end = 0
    for match in _TOKEN.finditer(text):
        pieces.append((text[end:match.start()], False))
        token = match.group(0)
        if match.group(1) is not None:
            pieces.append((match.group(1), True))
        elif token in ("{{", "}}"):
            pieces.append((token[0], False))
        elif len(token) > 1:
            raise WordingError(
                f"{token} is not a placeholder: a placeholder's name is letters, digits and "
                "underscores, beginning with a letter or an underscore; write {{ or }} for a brace itself")
        else:
            raise WordingError(
                f"a lone {token!r} at character {match.start() + 1}: a placeholder is {{name}} "
                "(letters, digits, underscores); write {{ or }} for a brace itself")
        end = match.end()
    pieces.append((text[end:], False))
    return pieces


def placeholders(text: str) -> list[str]:
    """The placeholder names ``text`` uses, in order of first use.

    Raises
    ------
    WordingError
        A brace that is neither a placeholder nor doubled.

    Notes
    -----
    O(len(text)).
    """
    names: list[str] = []
    for piece, is_name in _pieces(text):
        if is_name and piece not in names:
            names.append(piece)
    return names


def substitute(text: str, wording: Mapping[str, str]) -> str:
    """``text`` with every placeholder replaced by its value in ``wording`` and ``{{``/``}}``
    made single braces. A value is inserted as it is (it is not itself read for placeholders).

    Parameters
    ----------
    text
        A participant-facing text of the study file.
    wording
        A level's placeholder values.

    Returns
    -------
    str
        The text as that level's participants read it.

    Raises
    ------
    WordingError
        A malformed brace (see ``placeholders``).
    KeyError
        A placeholder with no value in ``wording`` (validation rules this out for a loaded study).

    Notes
    -----
    O(len(text) + len(result)).
    """
    return "".join(wording[piece] if is_name else piece for piece, is_name in _pieces(text))


def fill_texts(node: Any, wording: Mapping[str, str]) -> Any:
    """``node`` (plain JSON data: a task's view) with ``wording`` filled into every string that
    names one of its placeholders; a string with no brace, or whose braces are not all placeholders
    of ``wording``, is kept as it is (a task's own text is not a study text: it is not validated
    against the levels, so it is never refused here).

    Parameters
    ----------
    node
        Dicts, lists, strings and scalars.
    wording
        A level's placeholder values (empty: ``node`` is returned unchanged).

    Returns
    -------
    Any
        A copy along the changed paths.

    Notes
    -----
    O(size of ``node``).
    """
    if not wording:
        return node
    if isinstance(node, str):
        if "{" not in node:
            return node
        try:
            return substitute(node, wording)
        except (WordingError, KeyError):
            return node
    if isinstance(node, dict):
        return {k: fill_texts(v, wording) for k, v in node.items()}
    if isinstance(node, list):
        return [fill_texts(v, wording) for v in node]
    return node
