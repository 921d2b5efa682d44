"""The declared maximum of every text a participant can send, and the one check that enforces it.

The API's pydantic bodies, the HTML forms and the stored columns all take their limits from here,
so a value is refused the same way (422, never a silent cut) on every route and on both databases
(the columns are at least as wide as these limits: see ``db/models.py``).

Control characters are refused everywhere (NUL in particular: PostgreSQL cannot store it, and
other C0/C1 controls have no business in an id or an answer); free text may hold tab, line feed
and carriage return, which a textarea sends. Lone UTF-16 surrogates (a JSON body can carry
``"\\ud800"``) cannot be encoded as UTF-8 and are refused too.
"""

from __future__ import annotations

import unicodedata
from typing import Annotated, Any

from pydantic import AfterValidator, Field

__all__ = [
    "ANSWERS_MAX", "FREE_TEXT_MAX", "ITEM_ID_MAX", "NAME_MAX", "RECRUITMENT_ID_MAX",
    "TOKEN_MAX", "FreeText", "forbidden_character", "ItemId", "Name", "RecruitmentId", "Token", "TextRefused",
    "check_text",
]

# An MTurk worker, assignment or HIT id is 12-30 characters and a Prolific id 24; 64 leaves room.
RECRUITMENT_ID_MAX = 64
# The turkSubmitTo origin MTurk appends (checked against an allow-list as well).
SUBMIT_URL_MAX = 200
# A participant id a simulation client chooses, a condition or goal name, an action.
NAME_MAX = 100
# A questionnaire item id (the study schema's slugs) used as a form field name.
ITEM_ID_MAX = 100
# One answer: free text ("why", "gender_text"); the responses.text column holds 5,000.
FREE_TEXT_MAX = 5000
# Answers on one page (a questionnaire has tens of items).
ANSWERS_MAX = 200
# A resume token (secrets.token_urlsafe(24) is 32 characters).
TOKEN_MAX = 64

_FREE_TEXT_CONTROLS = {"\t", "\n", "\r"}


class TextRefused(ValueError):
    """A text is too long or holds a character that is not allowed; the message says which."""


def forbidden_character(value: str, multiline: bool = False) -> str | None:
    """The first control character (or lone surrogate) ``value`` may not hold, as ``U+XXXX``;
    None when there is none. Free text (``multiline``) may hold tab, LF and CR."""
    for ch in value:
        category = unicodedata.category(ch)
        if category == "Cc" and not (multiline and ch in _FREE_TEXT_CONTROLS):
            return f"U+{ord(ch):04X}"
        if category == "Cs":
            return f"U+{ord(ch):04X} (a lone surrogate)"
    return None


def check_text(value: str, *, max_length: int, multiline: bool = False, what: str = "text") -> str:
    """Return ``value`` unchanged if it fits; raise TextRefused naming the problem otherwise."""
    if len(value) > max_length:
        raise TextRefused(f"{what} is {len(value):,} characters long; the most allowed is {max_length:,}")
    bad = forbidden_character(value, multiline)
    if bad is not None:
        raise TextRefused(f"{what} holds the control character {bad}, which is not allowed")
    return value


def _limited(max_length: int, *, min_length: int = 0, multiline: bool = False) -> Any:
    """A str type checked by check_text (so the API words its refusals as the forms do), with
    the limits in its JSON schema."""

    def check(value: str) -> str:
        if multiline:  # CR LF counts (and is kept) as one line break, as the forms count it
            value = value.replace("\r\n", "\n")
        if len(value) < min_length:
            raise TextRefused("the value is empty")
        return check_text(value, max_length=max_length, multiline=multiline, what="the value")

    return Annotated[str, AfterValidator(check),
                     Field(json_schema_extra={"minLength": min_length, "maxLength": max_length})]


RecruitmentId = _limited(RECRUITMENT_ID_MAX, min_length=1)
Name = _limited(NAME_MAX, min_length=1)
ItemId = _limited(ITEM_ID_MAX)
FreeText = _limited(FREE_TEXT_MAX, multiline=True)
Token = _limited(TOKEN_MAX, min_length=1)
