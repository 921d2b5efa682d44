"""What a stored answer says in words: the decoded answers of the export beside the raw ones.

survey.csv keeps each answer as it was given (``raw``: a scale point, a 1-based position in a list
of answers); a researcher reading it should not need the configuration to know that gender 2 is
"Male" or that preference 1 was the robot of the Legibility condition. :func:`decode_answer`
gives both: the answer's label (the text the participant chose) and, for the preference question,
the condition the chosen robot played.
"""

from __future__ import annotations

from dataclasses import dataclass

from teamstudy.study.schema import Questionnaire, StudyConfig, robot_name_key
from teamstudy.study.teammates import preference_choices

__all__ = ["DecodedAnswer", "decode_answer", "preferred_condition"]


@dataclass(frozen=True)
class DecodedAnswer:
    """An answer in words: ``label`` the text of the answer chosen (a scale point's label, a
    gender, a preference choice; None for a number or free text), ``condition`` the condition a
    preference answer names (None for every other answer, and for "No preference")."""

    label: str | None = None
    condition: str | None = None


def preferred_condition(config: StudyConfig, order: list[str], choice: int) -> str | None:
    """The condition the post-study answer ``choice`` (1-based) names, or None.

    Without the study's own choices, the answers are the robots in the order the participant met
    them, then "No preference": answer k is the condition played k-th (``order[k - 1]``), and the
    last one names none. With the study's own choices, an answer names a condition when its text
    is the condition's name or label (letter case and spacing aside, e.g. "Manual" for the
    condition ``manual``); otherwise it names none (a study file's own answers may be anything).

    Parameters
    ----------
    config : the session's configuration (its level's, in a study with a between_factor).
    order : the conditions in the order the session played them.
    choice : the stored answer, 1-based.

    Returns
    -------
    The condition's name, or None.
    """
    choices = preference_choices(config, order)
    if not 1 <= choice <= len(choices):
        return None
    if config.post_study is None or config.post_study.choices is None:
        return order[choice - 1] if choice <= len(order) else None
    said = robot_name_key(choices[choice - 1])
    for c in config.conditions:
        if said in (robot_name_key(c.name), robot_name_key(c.label)) and c.name in order:
            return c.name
    return None


def decode_answer(config: StudyConfig, order: list[str], page: str, item_id: str, value: int | None,
                  form: Questionnaire | None = None) -> DecodedAnswer:
    """The answer ``value`` to ``item_id`` on a ``page`` of kind ``page``, in words.

    Parameters
    ----------
    config : the session's configuration (its level's, in a study with a between_factor).
    order : the conditions in the order the session played them.
    page : the page kind (questionnaire, post_test, post_study, demographics).
    item_id : the answer's id (a statement's, ``choice``, ``gender``, ...).
    value : the stored number (a scale point, a 1-based position), None for free text.
    form : the questionnaire or post-test section whose statement ``item_id`` is (None for an
        open question or another page).

    Returns
    -------
    The DecodedAnswer; empty when the answer is a plain number (age), free text, or out of range
    (a configuration changed after the answer was stored).
    """
    if value is None:
        return DecodedAnswer()
    if page in ("questionnaire", "post_test") and form is not None:
        labels = form.scale.labels
        return DecodedAnswer(labels[value - 1]) if 1 <= value <= len(labels) else DecodedAnswer()
    if page == "demographics" and item_id == "gender" and config.demographics is not None:
        genders = config.demographics.genders
        return DecodedAnswer(genders[value - 1]) if 1 <= value <= len(genders) else DecodedAnswer()
    if page == "post_study" and item_id == "choice":
        choices = preference_choices(config, order)
        if not 1 <= value <= len(choices):
            return DecodedAnswer()
        return DecodedAnswer(choices[value - 1], preferred_condition(config, order, value))
    return DecodedAnswer()
