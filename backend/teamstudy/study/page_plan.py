"""A session's page sequence and trials, resolved when it starts.

The study's ``pages`` list, in order (by default consent, instructions, conditions, post-study,
demographics; sections the study does not configure are left out), then the completion page.
``conditions`` expands, per condition in the session's order, to practice trials (before the first
condition, or before each), the test trials, and the questionnaire about that condition's robot.
The post-study preference question is for within-subjects designs only. The post-test sections
(``post_test``), one page each, come where ``pages`` lists ``post_test``, or right after the
conditions when it does not: after the last condition's questionnaire, before the post-study
question, demographics and the completion page (Tercio, section 4: "the experiment concluded
with a final post-test questionnaire").

A study with a ``quiz`` has its comprehension quiz page (``quiz``) right after the instructions.

Two short pages say what changes: ``practice_over`` after every practice block ("the practice is
over, the real trials begin"), and ``new_teammate`` before every condition after the first ("from
now on you work with a new robot"), so that a part never opens with another part's result.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from teamstudy.study.schema import Questionnaire, StudyConfig

__all__ = ["SessionPlan", "likert_form", "plan_session"]


@dataclass(frozen=True)
class SessionPlan:
    pages: list[dict[str, Any]]
    trials: list[tuple[str, str, bool]]  # (condition, goal, practice) by trial index


def plan_session(config: StudyConfig, order: list[str], goals: list[str], seed: int,
                 practice_goals: list[str] | None = None,
                 goals_by_condition: dict[str, list[str]] | None = None) -> SessionPlan:
    """The pages and trials of a session that plays the conditions in ``order``: each condition's
    test trials play ``goals`` (each once, in random or YAML order; a condition's ``test_trials``
    may ask for more or fewer), its practice trials goals
    drawn from ``practice_goals`` (by default ``goals``). A condition with its own task
    parameters (``task_params``: another grid) plays its own goals, ``goals_by_condition``."""
    rng = np.random.default_rng(seed)
    practice_goals = goals if practice_goals is None else practice_goals
    pages: list[dict[str, Any]] = []
    trials: list[tuple[str, str, bool]] = []

    def block(condition: str, sequence: list[str], practice: bool) -> None:
        first = len(trials)
        trials.extend((condition, g, practice) for g in sequence)
        pages.append({"kind": "trials", "condition": condition, "practice": practice,
                      "trials": list(range(first, len(trials)))})

    sections = list(config.pages)
    if config.post_test and "post_test" not in sections:
        sections.insert(sections.index("conditions") + 1, "post_test")
    for section in sections:
        if section == "consent" and config.consent is not None:
            pages.append({"kind": "consent"})
        elif section == "instructions":
            pages.append({"kind": "instructions"})
            if config.quiz is not None:  # the comprehension quiz, right after what it checks
                pages.append({"kind": "quiz"})
        elif section == "conditions":
            for k, condition in enumerate(order):
                if k > 0:
                    pages.append({"kind": "new_teammate", "condition": condition, "position": k + 1})
                if config.trials.practice_trials and (k == 0 or config.trials.practice_before == "each"):
                    own = (goals_by_condition or {}).get(condition, goals)
                    pool = practice_goals if own == goals else own  # another task: its own goals
                    practice = [pool[int(rng.integers(len(pool)))] for _ in range(config.trials.practice_trials)]
                    block(condition, practice, True)
                    pages.append({"kind": "practice_over", "condition": condition})
                mine = (goals_by_condition or {}).get(condition, goals)
                block(condition, _test_goals(config, condition, mine, rng), False)
                if config.questionnaire is not None:
                    pages.append({"kind": "questionnaire", "condition": condition, "position": k + 1})
        elif section == "post_test":
            pages += [{"kind": "post_test", "section": s.id} for s in config.post_test]
        elif section == "post_study" and config.post_study is not None and config.design == "within":
            pages.append({"kind": "post_study"})
        elif section == "demographics" and config.demographics is not None:
            pages.append({"kind": "demographics"})
    pages.append({"kind": "complete"})
    return SessionPlan(pages, trials)


def _test_goals(config: StudyConfig, condition: str, goals: list[str], rng: np.random.Generator) -> list[str]:
    """The goals of a condition's test trials: every goal once per round (in random or YAML
    order), as many rounds as its ``test_trials`` need, cut to that number (unset: one round, the
    draws of a study written before the key existed)."""
    wanted = config.condition(condition).test_trials or len(goals)
    sequence: list[str] = []
    while len(sequence) < wanted:
        if config.trials.goal_order == "random":
            sequence += [goals[i] for i in rng.permutation(len(goals))]
        else:
            sequence += list(goals)
    return sequence[:wanted]


def likert_form(config: StudyConfig, page: dict[str, Any]) -> Questionnaire | None:
    """The statements and open questions a page asks: the questionnaire of a questionnaire page,
    the section of a post-test page (as ``config``, the session's level, has it); None for any
    other page, or a section ``config`` does not have (a stored plan read with another level)."""
    if page["kind"] == "questionnaire":
        return config.questionnaire
    if page["kind"] == "post_test":
        try:
            return config.post_test_section(page["section"])
        except KeyError:
            return None
    return None
