"""The participant flow: MTurk preview, repeat workers, questionnaires and their scoring, nav 2
predictions and their measures, robot names, practice and part pages, the Prolific completion page."""

from __future__ import annotations

import csv

from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import EntryLog, Prediction, Trial
from teamstudy.services.export import export_all, neutralize
from tests.utils import to_trials

MTURK = "workerId=WK1&assignmentId=AS1&hitId=HT1&turkSubmitTo=https://workersandbox.mturk.com"


def test_mturk_preview_starts_nothing(client) -> None:
    page = client.get("/s/tasc-nav1?assignmentId=ASSIGNMENT_ID_NOT_AVAILABLE&hitId=HT1")
    assert page.status_code == 200 and "This is a preview" in page.text
    assert 'id="start"' not in page.text


def test_a_finished_worker_is_turned_away_and_logged(client, db_url) -> None:
    first = client.post("/api/studies/tasc-nav1/sessions", json={"worker_id": "WK9", "platform": "mturk"}).json()
    again = client.post("/api/studies/tasc-nav1/sessions", json={
        "worker_id": "WK9", "platform": "mturk", "resume_token": first["resume_token"]}).json()
    assert again["session_id"] == first["session_id"] and again["resumed"] is True
    with session_factory(db_url)() as db:
        from teamstudy.db.models import StudySession

        s = db.get(StudySession, first["session_id"])
        s.status = "completed"
        db.commit()
    r = client.post("/s/tasc-nav1/start", data={"workerId": "WK9", "assignmentId": "A2"})
    assert r.status_code == 403 and "already started this study" in r.text
    with session_factory(db_url)() as db:
        outcomes = [e.outcome for e in db.scalars(select(EntryLog).order_by(EntryLog.id))]
    assert outcomes == ["resumed_by_token", "turned_away"]


def play_grid_trial(client, view):
    sid = view["session_id"]
    view = client.post(f"/api/sessions/{sid}/trials/{view['trial']['index']}/start").json()
    while view["status"] == "playing":
        t = view["trial"]
        if t.get("awaiting_prediction") is not None:
            view = client.post(f"/api/sessions/{sid}/events", json={"type": "predict", 
                "step_index": t["awaiting_prediction"], "goal": "B", "confidence": 3 + (t["step_index"] % 2)}).json()
            continue
        view = client.post(f"/api/sessions/{sid}/events",
                           json={"type": "move", "step_index": t["step_index"], "action": "idle"}).json()
    return view


def test_nav2_predictions_questionnaire_scoring_and_prolific_return(client, db_url, tmp_path) -> None:
    created = client.post("/api/studies/tasc-nav2/sessions", json={
        "worker_id": "PRO1", "platform": "prolific", "condition": "value"}).json()
    assert created["status"] == "page", created
    sid = created["session_id"]
    view = to_trials(client, created)
    # Before predicting, the participant may not move.
    view = client.post(f"/api/sessions/{sid}/trials/0/start").json()
    assert view["trial"]["awaiting_prediction"] == 0 and view["trial"]["legal_moves"] == []
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "move", "step_index": 1, "action": "idle"})
    assert r.status_code == 409 and "which goal" in r.json()["detail"]
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "predict", "step_index": 0, "goal": "Z", "confidence": 3})
    assert r.status_code == 422
    assert view["teammate"] == {"name": "Robot Blue", "color": "#1f5fbf"}  # value: met first
    assert view["trial"]["label"] == "Practice 1 of 1" and view["previous_trial"] is None
    view = play_grid_trial(client, {"session_id": sid, "trial": view["trial"]})
    # The practice is over: a page says so, and the real trials begin with no practice result.
    assert view["page"]["kind"] == "practice_over" and view["previous_trial"]["practice"] is True
    assert view["form"] == {"kind": "practice_over", "teammate": {"name": "Robot Blue", "color": "#1f5fbf"}}
    view = client.post(f"/api/sessions/{sid}/pages/{view['page']['index']}", json={"answers": {}}).json()
    assert view["status"] == "ready" and view["previous_trial"] is None
    labels = []
    while view["status"] != "page":
        labels.append(view["trial"]["label"])
        view = play_grid_trial(client, view)
    assert labels == ["Trial 1 of 3", "Trial 2 of 3", "Trial 3 of 3"]
    assert view["page"]["kind"] == "questionnaire" and view["form"]["items"][0]["id"] == "mr1"
    assert view["form"]["teammate"]["name"] == "Robot Blue"
    assert all(i["required"] for i in view["form"]["items"])
    answers = {i["id"]: "4" for i in view["form"]["items"]}
    answers.update(check="2", mr2="1")
    bad = client.post(f"/api/sessions/{sid}/pages/{view['page']['index']}", json={"answers": {**answers, "mr1": "9"}})
    assert bad.status_code == 422
    assert bad.json()["detail"] == ("Please choose one of the 5 points of the scale for “The robot's moves "
                                    "showed me clearly which goal it was going to.”.")
    view = client.post(f"/api/sessions/{sid}/pages/{view['page']['index']}", json={"answers": answers}).json()
    # The second condition: a page introduces its robot, and its trials open without the first's result.
    assert view["page"]["kind"] == "new_teammate"
    assert view["form"]["teammate"] == {"name": "Robot Orange", "color": "#b04a00"}
    view = client.post(f"/api/sessions/{sid}/pages/{view['page']['index']}", json={"answers": {}}).json()
    assert view["status"] == "ready" and view["previous_trial"] is None
    assert view["teammate"]["name"] == "Robot Orange" and view["trial"]["label"] == "Trial 1 of 3"
    while view["status"] in ("ready", "playing"):
        view = play_grid_trial(client, view)
    assert view["page"]["kind"] == "questionnaire" and view["form"]["teammate"]["name"] == "Robot Orange"
    view = client.post(f"/api/sessions/{sid}/pages/{view['page']['index']}", json={"answers": answers}).json()
    assert view["page"]["kind"] == "post_study"
    assert view["form"]["choices"] == ["Robot Blue", "Robot Orange", "No preference"]
    page = client.get(f"/play/{sid}").text
    assert all(f"> {name}</label>" in page for name in ("Robot Blue", "Robot Orange", "No preference"))
    blank = client.post(f"/api/sessions/{sid}/pages/{view['page']['index']}", json={"answers": {"why": "no idea"}})
    assert blank.status_code == 422
    assert blank.json()["detail"] == ("Please choose one answer (Robot Blue, Robot Orange or No preference) "
                                      "before you continue.")
    view = client.post(f"/api/sessions/{sid}/pages/{view['page']['index']}",
                       json={"answers": {"choice": "1", "why": "=SUM(A1:A9) it was clearer"}}).json()
    assert view["page"]["kind"] == "demographics"
    final = client.post(f"/play/{sid}/pages/{view['page']['index']}", data={"age": "33", "gender": "5"},
                        follow_redirects=False)
    # Prolific: the completion page first (debrief, the study's one code, a link back to Prolific).
    assert final.status_code == 303 and final.headers["location"] == f"/play/{sid}"
    done = client.get(f"/api/sessions/{sid}").json()
    assert done["status"] == "completed" and done["completion_code"] == "TEAMSTUDY"
    page = client.get(f"/play/{sid}").text
    assert 'id="completion-code">TEAMSTUDY<' in page and "between the two parts of this study" in page
    assert 'href="https://app.prolific.com/submissions/complete?cc=TEAMSTUDY"' in page

    with session_factory(db_url)() as db:
        preds = db.scalars(select(Prediction).where(Prediction.session_id == sid)
                           .order_by(Prediction.trial_index, Prediction.step_index)).all()
        goals = {t.trial_index: t.goal for t in db.scalars(select(Trial).where(Trial.session_id == sid))}
        export_all(db, tmp_path, key=b"k")
    assert preds and all(p.goal == "B" and p.correct == (goals[p.trial_index] == "B") for p in preds)
    with open(tmp_path / "survey.csv", newline="") as fh:
        survey = list(csv.DictReader(fh))
    mr2 = next(r for r in survey if r["item_id"] == "mr2")
    assert (mr2["raw"], mr2["scored"], mr2["reverse"]) == ("1", "5", "1")  # reversed: 6 - 1
    mr = [r for r in survey if r["row_type"] == "subscale" and r["item_id"] == "MR"]
    assert len(mr) == 2 and all(float(r["scored"]) == (4 + 5 + 4) / 3 for r in mr)
    cja = next(r for r in survey if r["row_type"] == "subscale" and r["item_id"] == "CJA")
    assert float(cja["scored"]) == (2 + 4) / 2  # cja1 reversed: 6 - 4
    why = next(r for r in survey if r["item_id"] == "why")
    assert why["text"] == "'=SUM(A1:A9) it was clearer"  # neutralized against formula injection
    with open(tmp_path / "trials.csv", newline="") as fh:
        trials = [t for t in csv.DictReader(fh) if t["session_id"] == sid and t["practice"] == "0"]
    with open(tmp_path / "predictions.csv", newline="") as fh:
        rows = [p for p in csv.DictReader(fh) if p["session_id"] == sid]
    for t in trials:
        mine = [p for p in rows if p["trial_index"] == t["trial_index"]]
        correct = [int(p["robot_move"]) for p in mine if p["correct"] == "1"]
        assert t["first_correct_prediction"] == (str(correct[0]) if correct else "")
        confidences = [int(p["confidence"]) for p in mine]
        assert int(t["confidence_changes"]) == sum(a != b for a, b in zip(confidences, confidences[1:]))


def test_neutralize() -> None:
    assert [neutralize(v) for v in ("=1+1", "+A", "-2", "@x", "ok", -2.5)] == ["'=1+1", "'+A", "'-2", "'@x", "ok", -2.5]
