"""Write a study's data to CSV, with the configuration each session ran with beside it.

Files: ``participants.csv`` (one row per session: condition order, pseudonymized recruitment ids,
timestamps, exclusion flags; a last ``level`` column, the session's level of the study's
between-subjects factor, only when a study in the export has one: see participant_columns), ``trials.csv`` (the paper's measures per trial), ``steps.csv`` (every
move; robot rows carry the decision's explanation), ``predictions.csv`` (nav 2's goal predictions),
``survey.csv`` (long format: raw and scored answers, then subscale scores per participant and
condition, and per post-test section; a ``section`` column, the post-test section of an
answer, only when a study in the export has post-test sections: see survey_columns; then the
decoded answers, DECODED_COLUMNS), ``wide.csv`` (one row per participant and condition: each
measure the mean over the condition's test trials, each subscale a column: services/wide_table.py),
``payments.csv`` (every approval, rejection and bonus sent to MTurk or Prolific, with its times),
``entries.csv`` (the entry log: entries with a known worker id, turned away or resumed),
``configs/<hash>.json`` (each configuration snapshot, named by the hash every row cites).
Timestamps are UTC with their offset, to the millisecond (``2026-12-17T01:02:03.456+00:00``).
Text that a spreadsheet would run as a formula is neutralized with a leading apostrophe.
"""

from __future__ import annotations

import csv
import hashlib
import hmac
import io
import json
import zipfile
from collections import defaultdict
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from teamstudy.core.loadtest_sessions import LOADTEST_PREFIX
from teamstudy.core.worker_identity import worker_key
from teamstudy.db.models import EntryLog, Payment, Prediction, Response, Step, StudySession
from teamstudy.services.quiz import write_quiz_csv
from teamstudy.services.records import load_records
from teamstudy.services.trial_play import measures_of
from teamstudy.services.wide_table import WideSession, wide_columns, wide_rows
from teamstudy.study.answer_labels import decode_answer
from teamstudy.study.assignment import level_of
from teamstudy.study.level_view import level_config
from teamstudy.tasks.registry import PLUGINS

__all__ = [
    "DECODED_COLUMNS", "ENTRY_COLUMNS", "ExportSummary", "LEVEL_COLUMN", "PAYMENT_COLUMNS", "PARTICIPANT_COLUMNS",
    "SECTION_COLUMN", "STEP_COLUMNS", "SURVEY_COLUMNS", "TRIAL_COLUMNS", "TRIAL_MEASURES", "export_all",
    "export_zip", "iso_utc", "neutralize", "participant_columns", "pseudonym", "survey_columns",
]

PARTICIPANT_COLUMNS = [
    "participant_id", "session_id", "study", "study_group", "platform", "condition_order", "cell",
    "status", "simulated", "excluded", "exclusion_reasons", "worker_id", "assignment_id", "hit_id",
    "prolific_study_id", "prolific_session_id", "seed", "created_at", "finished_at", "config_hash",
    "completion_code",
]
#: participants.csv's last column when a study in the export has a between_factor.
LEVEL_COLUMN = "level"


def participant_columns(has_levels: bool) -> list[str]:
    """participants.csv's columns: PARTICIPANT_COLUMNS, then ``level`` when a study in the export
    has a between-subjects factor (blank in the rows of a study that has none). An export without
    one keeps its columns, byte for byte, as the trial columns of a task are added only beside
    its trials (trial_columns)."""
    return [*PARTICIPANT_COLUMNS, LEVEL_COLUMN] if has_levels else list(PARTICIPANT_COLUMNS)


# The shared columns; each task's own (tasks/plugin.py) go between them, in registry order (see
# trial_columns).
TRIAL_COLUMNS_HEAD = [
    "participant_id", "session_id", "study", "condition", "trial_index", "practice", "goal",
    "status", "reward", "task_time_s", "path_length", "human_moves", "robot_moves",
]
TRIAL_COLUMNS_TAIL = ["started_at", "ended_at", "config_hash", "simulated", "excluded"]


def trial_columns(task_ids: set[str]) -> list[str]:
    """The task columns of a trials.csv that holds trials of ``task_ids``: those tasks' own, and
    always the TASC tasks' (every export has had them since the first, and scripts expect them).
    A column two tasks share (``idle_s``: the participant's idle time, in the assembly and the
    kitting task) is one column, where the first task lists it: a header names a column once."""
    columns = [c for task_id, p in PLUGINS.items() if p.always_exported or task_id in task_ids
               for c in p.trial_columns]
    return list(dict.fromkeys(columns))


#: trials.csv's columns when it holds only TASC trials.
TRIAL_COLUMNS = [*TRIAL_COLUMNS_HEAD, *trial_columns(set()), *TRIAL_COLUMNS_TAIL]
STEP_COLUMNS = [
    "participant_id", "session_id", "study", "condition", "trial_index", "goal", "step_index",
    "actor", "state_before", "action", "state_after", "reward", "t_ms", "decision", "details",
    "config_hash", "simulated",
]
PREDICTION_COLUMNS = [
    "participant_id", "session_id", "study", "condition", "trial_index", "practice", "goal",
    "step_index", "robot_move", "predicted_goal", "confidence", "correct", "t_ms", "simulated",
]
SURVEY_COLUMNS = [
    "participant_id", "session_id", "study", "condition", "page", "row_type", "item_id", "subscale",
    "reverse", "raw", "scored", "text", "simulated", "excluded",
]
#: survey.csv's last column when a study in the export has post-test sections.
SECTION_COLUMN = "section"
#: survey.csv's decoded answers, after every other column (study/answer_labels.py):
#: ``answer_label`` the text of the answer chosen (a scale point's label, the gender, the
#: preference as its choice reads), ``preferred_condition`` the condition a preference names.
DECODED_COLUMNS = ["answer_label", "preferred_condition"]
#: The trial measures every task has (trials.csv's shared ones); wide.csv averages them, and each
#: task's own columns, over a condition's test trials.
TRIAL_MEASURES = ["reward", "task_time_s", "path_length", "human_moves", "robot_moves"]


def survey_columns(has_sections: bool) -> list[str]:
    """survey.csv's columns: SURVEY_COLUMNS, then ``section`` (the post-test section of a
    ``post_test`` row, blank in every other row) when a study in the export has post-test
    sections (an export without one keeps the columns before it, as participant_columns), then
    the decoded answers (DECODED_COLUMNS)."""
    return [*SURVEY_COLUMNS, *([SECTION_COLUMN] if has_sections else []), *DECODED_COLUMNS]


def _asked(config: Any, s: StudySession, r: Response, q: Any, items: dict[str, Any]) -> tuple[Any, Any, str | None]:
    """(the form, the Likert item, the post-test section id) a stored answer belongs to: the
    questionnaire's item on a questionnaire page; on a post-test page the section the session's
    page plan names at the answer's page, and its item (None for an open question's answer)."""
    if r.page == "questionnaire":
        return q, items.get(r.item_id), None
    if r.page == "post_test":
        section_id = str(s.pages[r.page_index].get("section", ""))
        try:
            section = config.post_test_section(section_id)
        except KeyError:
            return None, None, section_id
        return section, next((i for i in section.items if i.id == r.item_id), None), section_id
    return None, None, None


# What a spreadsheet may take for the start of a formula (or of a DDE command): the ASCII signs,
# their full-width and small forms (some spreadsheets fold them to ASCII), and the minus sign.
FORMULA_SIGNS = frozenset("=+-@|;" "\uff1d\uff0b\uff0d\uff20\uff5c\uff1b"
                          "\ufe62\ufe63\ufe66\ufe6b\ufe54\u2212")
# What a spreadsheet may skip before such a sign: whitespace and line breaks, the byte-order mark,
# zero-width characters and the bidirectional controls.
INVISIBLE_LEAD = frozenset("\ufeff\u200b\u200c\u200d\u2060\u180e" "\u200e\u200f\u061c"
                           "\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069"
                           "\u115f\u1160\u3164\uffa0\u2800"  # the Hangul fillers, the blank braille cell
                           "\u00ad\u2061\u2062\u2063\u2064"  # the soft hyphen, invisible operators
                           + "".join(chr(c) for c in range(0xFE00, 0xFE10)))  # variation selectors


@dataclass(frozen=True)
class ExportSummary:
    sessions: int
    trials: int
    steps: int
    configs: int
    excluded: int


def neutralize(value: Any) -> Any:
    """A text cell a spreadsheet would run as a formula gets a leading apostrophe.

    A formula sign counts after any run of whitespace or invisible characters (``" =1"``,
    ``"\\n=1"``, ``"\\ufeff=1"``, ``"\\u202e=1"``, ``"＝1"``). A text that itself begins with an
    apostrophe gets one more, so that the rule reverses exactly: drop one leading apostrophe from
    any cell that has one (docs/data-dictionary.md). Numbers are left as they are.
    """
    if not isinstance(value, str) or not value:
        return value
    if value[0] in "'\t\r":  # OWASP's list has tab and carriage return as formula starts too
        return "'" + value
    lead = 0
    while lead < len(value) and (value[lead].isspace() or value[lead] in INVISIBLE_LEAD):
        lead += 1
    if lead < len(value) and value[lead] in FORMULA_SIGNS:
        return "'" + value
    return value


def pseudonym(key: bytes, value: str | None) -> str:
    """A keyed hash (HMAC-SHA256, first 16 hex digits) of a recruitment id; stable for one key."""
    if not value:
        return ""
    return hmac.new(key, value.encode(), hashlib.sha256).hexdigest()[:16]


def _json(value: Any) -> str:
    # Key order is kept: a decision lists its candidates in the fixed action order.
    return "" if value is None else json.dumps(value, separators=(",", ":"), ensure_ascii=False)


def _blank(value: Any) -> Any:
    return "" if value is None else value


def _iso(value: datetime | None) -> str:
    """A UTC timestamp with its offset, to the millisecond: ``2026-12-17T01:02:03.456+00:00``.
    SQLite gives back the UTC time it stored without its zone, PostgreSQL with it: both are UTC."""
    if value is None:
        return ""
    if value.tzinfo is None:
        value = value.replace(tzinfo=timezone.utc)
    return value.astimezone(timezone.utc).isoformat(timespec="milliseconds")


def iso_utc(value: datetime | None) -> str:
    """A stored time as the export writes it: UTC with its offset, to the millisecond; ``""``
    for None (the researcher's participant page shows times the same way)."""
    return _iso(value)


class _Writer:
    def __init__(self, fh: Any, columns: list[str]) -> None:
        self.writer = csv.writer(fh)
        self.writer.writerow(columns)
        self.rows = 0

    def row(self, values: list[Any]) -> None:
        self.writer.writerow([neutralize(v) for v in values])
        self.rows += 1


def export_all(
    db: Session, out: Path, *, study_id: str | None = None, key: bytes = b"", raw_ids: bool = False,
    include_simulated: bool = True, include_loadtest: bool = False,
) -> ExportSummary:
    """Export every session (or one study's) to ``out``; creates the folder.

    Recruitment ids are pseudonymized with ``key`` unless ``raw_ids``. A load test's sessions
    are left out unless ``include_loadtest``.
    """
    out.mkdir(parents=True, exist_ok=True)
    (out / "configs").mkdir(exist_ok=True)
    records = load_records(db, study_id=study_id, simulated=None if include_simulated else False,
                           loadtest=include_loadtest)
    sessions, snapshots = records.sessions, records.snapshots
    configs, reasons = records.configs, records.reasons
    trials, responses, predictions = records.trials, records.responses, records.predictions

    def ident(value: str | None) -> str:
        return (value or "") if raw_ids else pseudonym(key, value)

    def who(s: StudySession) -> str:
        # The platform's namespace is part of who a worker is (core/worker_identity.py).
        return ident(worker_key(s.platform, s.worker_id)) if s.worker_id else s.participant_id

    trial_of = {(t.session_id, t.trial_index): t for t in trials}
    preds_of: dict[tuple[str, int], list[Prediction]] = defaultdict(list)
    for p in predictions:
        preds_of[(p.session_id, p.trial_index)].append(p)

    with open(out / "participants.csv", "w", newline="", encoding="utf-8") as fh:
        has_levels = any(configs[s.config_hash].between_factor is not None for s in sessions.values())
        w = _Writer(fh, participant_columns(has_levels))
        for s in sessions.values():
            params = s.entry_params or {}
            level = [_blank(level_of(s.cell))] if has_levels else []
            w.row([
                who(s), s.id, s.study_id, s.study_group, s.platform, _json(s.condition_order), s.cell,
                s.status, int(s.simulated), int(bool(reasons[s.id])), ";".join(reasons[s.id]),
                ident(s.worker_id), ident(params.get("assignmentId")), ident(params.get("hitId")),
                ident(params.get("STUDY_ID")), ident(params.get("SESSION_ID")), s.seed,
                _iso(s.created_at), _iso(s.finished_at), s.config_hash, s.completion_code, *level,
            ])
    with open(out / "trials.csv", "w", newline="", encoding="utf-8") as fh:
        task_columns = trial_columns({configs[s.config_hash].task.type for s in sessions.values()})
        w = _Writer(fh, [*TRIAL_COLUMNS_HEAD, *task_columns, *TRIAL_COLUMNS_TAIL])
        wide = {sid: WideSession(
            {"participant_id": who(s), "session_id": s.id, "study": s.study_id, "cell": s.cell,
             "level": _blank(level_of(s.cell)), "simulated": int(s.simulated), "excluded": int(bool(reasons[sid]))},
            list(s.condition_order or [])) for sid, s in sessions.items()}
        for t in trials:
            s = sessions[t.session_id]
            task = PLUGINS.get(configs[s.config_hash].task.type)
            own = task.trial_values(measures_of(t), preds_of.get((t.session_id, t.trial_index), [])) if task else {}
            measured = [_blank(t.reward), "" if t.task_time_ms is None else t.task_time_ms / 1000.0,
                        _blank(t.path_length), _blank(t.human_moves), _blank(t.robot_moves),
                        *(_blank(own.get(c)) for c in task_columns)]
            if not t.practice:
                wide[s.id].trials.setdefault(t.condition, []).append(
                    dict(zip([*TRIAL_MEASURES, *task_columns], measured)))
            w.row([
                who(s), s.id, s.study_id, t.condition, t.trial_index, int(t.practice), t.goal, t.status,
                *measured,
                _iso(t.started_at), _iso(t.ended_at), s.config_hash, int(s.simulated),
                int(bool(reasons[s.id])),
            ])
    with open(out / "steps.csv", "w", newline="", encoding="utf-8") as fh:
        w = _Writer(fh, STEP_COLUMNS)
        steps = select(Step).join(StudySession, Step.session_id == StudySession.id)
        if study_id:
            steps = steps.where(StudySession.study_id == study_id)
        if not include_simulated:
            steps = steps.where(StudySession.simulated.is_(False))
        if not include_loadtest:
            steps = steps.where(~StudySession.participant_id.startswith(LOADTEST_PREFIX, autoescape=True))
        for st in db.scalars(steps.order_by(Step.session_id, Step.trial_index, Step.step_index, Step.id)):
            s = sessions.get(st.session_id)
            if s is None:  # a load test's (load_records leaves them out)
                continue
            t = trial_of[(st.session_id, st.trial_index)]
            w.row([
                who(s), st.session_id, s.study_id, t.condition, st.trial_index, t.goal, st.step_index,
                st.actor, _json(st.state_before), st.action, _json(st.state_after), st.reward, st.t_ms,
                _json(st.decision), _json(st.details), s.config_hash, int(s.simulated),
            ])
        n_steps = w.rows
    _task_files(db, out, records, who, trials, study_id, include_simulated)
    with open(out / "predictions.csv", "w", newline="", encoding="utf-8") as fh:
        w = _Writer(fh, PREDICTION_COLUMNS)
        for p in predictions:
            s, t = sessions[p.session_id], trial_of[(p.session_id, p.trial_index)]
            w.row([who(s), s.id, s.study_id, t.condition, p.trial_index, int(t.practice), t.goal,
                   p.step_index, p.robot_move, p.goal, p.confidence, int(p.correct), p.t_ms, int(s.simulated)])
    with open(out / "survey.csv", "w", newline="", encoding="utf-8") as fh:
        has_sections = any(configs[s.config_hash].post_test for s in sessions.values())
        w = _Writer(fh, survey_columns(has_sections))
        for session_id, rows in _group(responses).items():
            s = sessions[session_id]
            config = configs[s.config_hash]
            q = config.questionnaire
            items = {i.id: i for i in q.items} if q else {}
            # The texts the participant read: their level's, in a study with a between_factor.
            read = level_config(config, level_of(s.cell)) if config.between_factor is not None else config
            order = list(s.condition_order or [])
            sums: dict[tuple[str, str], list[int]] = defaultdict(list)
            section_sums: dict[tuple[str, str], list[int]] = defaultdict(list)
            for r in rows:
                form, item, section = _asked(config, s, r, q, items)
                scored = r.value
                if item is not None and item.reverse and r.value is not None:
                    scored = form.scale.points + 1 - r.value  # type: ignore[union-attr]
                if item is not None and item.subscale and scored is not None:
                    if section is None:
                        sums[(r.condition or "", item.subscale)].append(scored)
                    else:
                        section_sums[(section, item.subscale)].append(scored)
                tail = [_blank(section)] if has_sections else []
                shown_form = (read.questionnaire if section is None else read.post_test_section(section)) \
                    if item is not None else None
                decoded = decode_answer(read, order, r.page, r.item_id, r.value, shown_form)
                _own_answer(wide[s.id], r, decoded)
                w.row([who(s), s.id, s.study_id, _blank(r.condition), r.page, "item", r.item_id,
                       _blank(item.subscale if item else None), int(bool(item and item.reverse)),
                       _blank(r.value), _blank(scored), _blank(r.text), int(s.simulated),
                       int(bool(reasons[s.id])), *tail, _blank(decoded.label), _blank(decoded.condition)])
            for (condition, subscale), values in sorted(sums.items()):
                tail = [""] if has_sections else []
                wide[s.id].subscales[(condition, subscale)] = sum(values) / len(values)
                w.row([who(s), s.id, s.study_id, condition, "questionnaire", "subscale", subscale,
                       subscale, "", "", sum(values) / len(values), "", int(s.simulated),
                       int(bool(reasons[s.id])), *tail, "", ""])
            for (section, subscale), values in sorted(section_sums.items()):
                wide[s.id].post_test[(section, subscale)] = sum(values) / len(values)
                w.row([who(s), s.id, s.study_id, "", "post_test", "subscale", subscale,
                       subscale, "", "", sum(values) / len(values), "", int(s.simulated),
                       int(bool(reasons[s.id])), section, "", ""])
    _write_wide(out, wide, configs, [*TRIAL_MEASURES, *task_columns])
    _payment_files(db, out, sessions, ident, who, study_id, include_simulated)
    write_quiz_csv(db, out, sessions, configs, who, _Writer)  # only when someone took a quiz
    for digest, snapshot in sorted(snapshots.items()):
        (out / "configs" / f"{digest}.json").write_text(
            json.dumps({"hash": digest, "config": snapshot.config}, indent=2, sort_keys=True),
            encoding="utf-8",
        )
    return ExportSummary(len(sessions), len(trials), n_steps, len(snapshots),
                         sum(1 for r in reasons.values() if r))


def _own_answer(session: WideSession, r: Response, decoded: Any) -> None:
    """Keep a participant's answers about themselves and their preference for wide.csv."""
    if r.page == "demographics" and r.item_id in ("age", "gender"):
        session.answers[r.item_id] = _blank(r.value)
        if r.item_id == "gender":
            session.answers["gender_label"] = _blank(decoded.label)
    elif r.page == "post_study" and r.item_id == "choice":
        session.answers["preferred_condition"] = _blank(decoded.condition)


def _write_wide(out: Path, wide: dict[str, WideSession], configs: dict[str, Any], measures: list[str]) -> None:
    """wide.csv (services/wide_table.py): its subscale columns are those of the studies in the
    export (every configuration's questionnaire and post-test sections), in order of name."""
    subscales = sorted({i.subscale for c in configs.values() if c.questionnaire
                        for i in c.questionnaire.items if i.subscale})
    post_test = sorted({(sec.id, i.subscale) for c in configs.values() for sec in c.post_test
                        for i in sec.items if i.subscale})
    with open(out / "wide.csv", "w", newline="", encoding="utf-8") as fh:
        w = _Writer(fh, wide_columns(measures, subscales, post_test))
        for row in wide_rows(list(wide.values()), measures, subscales, post_test):
            w.row(row)


#: The leading columns of a task's own export file (tasks/plugin.py, ExportFile).
TASK_FILE_COLUMNS = ["participant_id", "session_id", "study", "condition", "trial_index", "practice"]


def _task_files(db: Session, out: Path, records: Any, who: Any, trials: list[Any], study_id: str | None,
                include_simulated: bool) -> None:
    """Each registered task's own files (e.g. activities.csv), from its trials' steps; a file is
    written only when the export holds a trial of that task."""
    sessions, configs = records.sessions, records.configs
    for task_id, task in PLUGINS.items():
        mine = [t for t in trials if configs[sessions[t.session_id].config_hash].task.type == task_id]
        if not task.extra_exports or not mine:
            continue
        steps: dict[tuple[str, int], list[dict[str, Any]]] = defaultdict(list)
        query = select(Step).where(Step.session_id.in_({t.session_id for t in mine}))
        for st in db.scalars(query.order_by(Step.session_id, Step.trial_index, Step.step_index, Step.id)):
            steps[(st.session_id, st.trial_index)].append(
                {"step_index": st.step_index, "actor": st.actor, "action": st.action, "t_ms": st.t_ms,
                 "details": st.details, "decision": st.decision})
        for spec in task.extra_exports:
            with open(out / spec.name, "w", newline="", encoding="utf-8") as fh:
                w = _Writer(fh, [*TASK_FILE_COLUMNS, *spec.columns])
                for t in mine:
                    s = sessions[t.session_id]
                    lead = [who(s), s.id, s.study_id, t.condition, t.trial_index, int(t.practice)]
                    trial = {"goal": t.goal, "started_ms": t.started_ms}
                    for row in spec.rows(trial, steps.get((t.session_id, t.trial_index), [])):
                        w.row([*lead, *(_blank(v) for v in row)])


#: payments.csv: every approval, rejection and bonus sent to a platform (the ``payments`` table).
PAYMENT_COLUMNS = [
    "payment_id", "study", "participant_id", "session_id", "platform", "sandbox", "action",
    "worker_id", "submission_id", "amount", "reason", "status", "external_id", "message",
    "created_at", "updated_at",
]
#: entries.csv: the entry log, each entry with a known worker id (turned away or resumed).
ENTRY_COLUMNS = [
    "entry_id", "study", "created_at", "outcome", "session_id", "platform", "worker_id",
    "assignment_id", "hit_id", "prolific_study_id", "prolific_session_id",
]


def _entry_platform(params: dict[str, Any]) -> str:
    if "PROLIFIC_PID" in params:
        return "prolific"
    return "mturk" if "workerId" in params or "assignmentId" in params else "link"


def _payment_files(db: Session, out: Path, sessions: dict[str, StudySession], ident: Any, who: Any,
                   study_id: str | None, include_simulated: bool) -> None:
    """payments.csv and entries.csv; a row naming a session left out of the export (a simulated
    one, with --no-simulated) is left out too."""
    simulated = set() if include_simulated else set(db.scalars(
        select(StudySession.id).where(StudySession.simulated.is_(True))))
    payments = select(Payment).order_by(Payment.created_at, Payment.id)
    entries = select(EntryLog).order_by(EntryLog.created_at, EntryLog.id)
    if study_id:
        payments = payments.where(Payment.study_id == study_id)
        entries = entries.where(EntryLog.study_id == study_id)
    with open(out / "payments.csv", "w", newline="", encoding="utf-8") as fh:
        w = _Writer(fh, PAYMENT_COLUMNS)
        for p in db.scalars(payments):
            if p.session_id in simulated:
                continue
            s = sessions.get(p.session_id or "")
            w.row([p.id, p.study_id, who(s) if s else "", _blank(p.session_id), p.platform, int(p.sandbox),
                   p.action, ident(p.worker_id), ident(p.assignment_id), _blank(p.amount), p.reason,
                   p.status, _blank(p.external_id), _blank(p.message), _iso(p.created_at),
                   _iso(p.updated_at)])
    with open(out / "entries.csv", "w", newline="", encoding="utf-8") as fh:
        w = _Writer(fh, ENTRY_COLUMNS)
        for e in db.scalars(entries):
            if e.session_id in simulated:
                continue
            params = e.params or {}
            w.row([e.id, e.study_id, _iso(e.created_at), e.outcome, _blank(e.session_id),
                   _entry_platform(params), ident(e.worker_id), ident(params.get("assignmentId")),
                   ident(params.get("hitId")), ident(params.get("STUDY_ID")),
                   ident(params.get("SESSION_ID"))])


def _group(responses: list[Response]) -> dict[str, list[Response]]:
    out: dict[str, list[Response]] = defaultdict(list)
    for r in responses:
        out[r.session_id].append(r)
    return out


def export_zip(db: Session, folder: Path, **kwargs: Any) -> bytes:
    """The same files, zipped in memory (the researcher dashboard's download)."""
    export_all(db, folder, **kwargs)
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as zf:
        for path in sorted(folder.rglob("*")):
            if path.is_file():
                zf.write(path, path.relative_to(folder).as_posix())
    return buffer.getvalue()
