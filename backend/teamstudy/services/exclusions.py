"""The paper's exclusion rules, applied at export; nothing is ever deleted.

Each participant (session) gets a list of reasons; ``excluded`` is true when the list is not empty.
Rules (each can be switched off in the study's ``exclusions``):

- ``repeat_session``: not the worker's first session across the study's group;
- ``not_completed``: the session did not reach the completion page;
- ``incomplete_questionnaire``: an item of a questionnaire page left unanswered;
- ``straight_lining``: the same answer to every item of a questionnaire page, though some are reversed;
- ``failed_attention_check``: an attention item answered other than asked (or not at all);
- ``final_prediction_wrong`` (nav 2): the last goal prediction of a test trial was wrong;
- ``too_many_moves`` (tower): more than the limit of participant moves on a test trial.

The verdict is also computed, and stored on the session (``exclusion_reasons``, ``included``),
the moment a session completes (``record_exclusions``): assignment fills ``per_cell`` with
included completions only. The export recomputes it from the same records, so both agree.

A post-test section's page counts as a questionnaire page for the three questionnaire rules (the
same kind of statements on a scale, asked once after the conditions).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable

from sqlalchemy import select
from sqlalchemy.orm import Session

from teamstudy.core.worker_identity import worker_key
from teamstudy.db.models import ConfigSnapshot, Prediction, Response, StudySession, Trial
from teamstudy.study.assignment import level_of
from teamstudy.study.level_view import level_config
from teamstudy.study.page_plan import likert_form
from teamstudy.study.schema import StudyConfig

__all__ = ["exclusion_reasons", "record_exclusions"]


def exclusion_reasons(
    sessions: list[StudySession],
    configs: dict[str, StudyConfig],
    responses: Iterable[Response],
    trials: Iterable[Trial],
    predictions: Iterable[Prediction],
) -> dict[str, list[str]]:
    """Reasons per session id; ``configs`` maps each session's config hash to its configuration."""
    by_page: dict[tuple[str, int], dict[str, Response]] = defaultdict(dict)
    for r in responses:
        by_page[(r.session_id, r.page_index)][r.item_id] = r
    trials_of: dict[str, list[Trial]] = defaultdict(list)
    for t in trials:
        trials_of[t.session_id].append(t)
    last_prediction: dict[tuple[str, int], Prediction] = {}
    for p in sorted(predictions, key=lambda p: (p.session_id, p.trial_index, p.step_index)):
        last_prediction[(p.session_id, p.trial_index)] = p
    # Keyed by platform too: an MTurk and a Prolific id with the same letters are two people.
    first_of_worker: dict[tuple[str, str], str] = {}
    for s in sorted(sessions, key=lambda s: (s.created_at, s.id)):
        if s.worker_id:
            first_of_worker.setdefault((s.study_group, worker_key(s.platform, s.worker_id)), s.id)

    # A session is checked against its own level's questionnaire (the items it was asked).
    by_level: dict[tuple[str, str | None], StudyConfig] = {}
    out: dict[str, list[str]] = {}
    for s in sessions:
        mine = (s.config_hash, level_of(s.cell))
        if mine not in by_level:
            by_level[mine] = level_config(configs[s.config_hash], mine[1])
        config = by_level[mine]
        rules = config.exclusions
        reasons: list[str] = []
        if (rules.first_session_only and s.worker_id
                and first_of_worker[(s.study_group, worker_key(s.platform, s.worker_id))] != s.id):
            reasons.append("repeat_session")
        if s.status != "completed":
            reasons.append("not_completed")
        incomplete = straight = attention = False
        for index, page in enumerate(s.pages):
            q = likert_form(config, page)  # a questionnaire's, or a post-test section's
            if q is None or index >= s.page_index and s.status != "completed":
                continue
            answers = by_page.get((s.id, index), {})
            scored = [i for i in q.items if i.attention_answer is None]
            if any(i.id not in answers for i in scored):
                incomplete = True
            values = [answers[i.id].value for i in scored if i.id in answers]
            if len(values) > 1 and len(set(values)) == 1 and any(i.reverse for i in scored):
                straight = True
            for item in q.items:
                if item.attention_answer is not None:
                    given = answers.get(item.id)
                    if given is None or given.value != item.attention_answer:
                        attention = True
        if rules.incomplete_questionnaire and incomplete:
            reasons.append("incomplete_questionnaire")
        if rules.straight_lining and straight:
            reasons.append("straight_lining")
        if rules.attention_check and attention:
            reasons.append("failed_attention_check")
        tests = [t for t in trials_of.get(s.id, []) if not t.practice and t.status in ("succeeded", "failed")]
        if rules.final_prediction_wrong and any(
            (s.id, t.trial_index) in last_prediction and not last_prediction[(s.id, t.trial_index)].correct
            for t in tests
        ):
            reasons.append("final_prediction_wrong")
        limit = rules.max_human_moves_per_trial
        if limit is not None and any((t.human_moves or 0) > limit for t in tests):
            reasons.append("too_many_moves")
        out[s.id] = reasons
    return out


def record_exclusions(db: Session, session: StudySession) -> list[str]:
    """Compute a just-completed session's exclusion reasons and store them on it (not committed:
    the caller commits with the move or page that completed it).

    The worker's other sessions in the study's group are read too, for ``repeat_session``; nothing
    else of theirs is needed.

    Parameters
    ----------
    db
        The caller's transaction, holding the session's row lock.
    session
        A session whose status is ``completed``.

    Returns
    -------
    list[str]
        The reasons (empty: the session is included).
    """
    db.flush()  # the completing page's answers and the last trial's measures are part of it
    others: list[StudySession] = []
    if session.worker_id:
        others = [s for s in db.scalars(select(StudySession).where(
            StudySession.study_group == session.study_group, StudySession.platform == session.platform,
            StudySession.worker_id == session.worker_id, StudySession.id != session.id))]
    sessions = [session, *others]
    hashes = {s.config_hash for s in sessions}
    configs = {c.hash: StudyConfig.from_snapshot(c.config)
               for c in db.scalars(select(ConfigSnapshot).where(ConfigSnapshot.hash.in_(hashes)))}
    mine = [Response.session_id == session.id]
    reasons = exclusion_reasons(
        sessions, configs,
        db.scalars(select(Response).where(*mine).order_by(Response.page_index, Response.id)),
        db.scalars(select(Trial).where(Trial.session_id == session.id).order_by(Trial.trial_index)),
        db.scalars(select(Prediction).where(Prediction.session_id == session.id)),
    )[session.id]
    session.exclusion_reasons = reasons
    session.included = not reasons
    return reasons
