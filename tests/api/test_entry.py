"""Who may enter or resume a session (issue 7, point 1), and where a finished participant is sent
(point 2). A worker id alone is no credential: resuming needs the resume cookie (or token), or the
platform ids of the entry that created the session."""

from __future__ import annotations

from fastapi.testclient import TestClient
from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import EntryLog, StudySession
from teamstudy.main import create_app

MTURK = {"workerId": "A1B2C3", "assignmentId": "ASSIGN1", "hitId": "HIT1",
         "turkSubmitTo": "https://workersandbox.mturk.com"}
PROLIFIC = {"PROLIFIC_PID": "A1B2C3", "STUDY_ID": "S1", "SESSION_ID": "PS1"}


def fresh_browser(client: TestClient) -> TestClient:
    """Another browser on the same server: no cookies."""
    return TestClient(client.app)


def start(browser: TestClient, params: dict[str, str], study: str = "tasc-nav1"):
    return browser.post(f"/s/{study}/start", data=params, follow_redirects=False)


def snapshot(db_url: str, sid: str) -> tuple:
    with session_factory(db_url)() as db:
        s = db.get(StudySession, sid)
        return (s.page_index, s.status, s.last_seen_at, s.resume_token, s.entry_params, s.current_trial)


def outcomes(db_url: str) -> list[str]:
    with session_factory(db_url)() as db:
        return [e.outcome for e in db.scalars(select(EntryLog).order_by(EntryLog.id))]


def test_a_known_worker_id_alone_takes_over_nothing(client, db_url) -> None:
    first = client.post("/api/studies/tasc-nav1/sessions", json={
        "worker_id": "A1B2C3", "platform": "mturk", "assignment_id": "ASSIGN1", "hit_id": "HIT1"})
    assert first.status_code == 201
    sid, token = first.json()["session_id"], first.json()["resume_token"]
    before = snapshot(db_url, sid)
    # The attack of the issue: the worker id alone, by the API and by the start form.
    stolen = client.post("/api/studies/tasc-nav1/sessions", json={"worker_id": "A1B2C3", "platform": "mturk"})
    assert stolen.status_code == 403
    assert sid not in stolen.text and token not in stolen.text and "resume_token" not in stolen.json()
    assert "already started this study" in stolen.json()["detail"]
    page = start(fresh_browser(client), {"workerId": "A1B2C3"})
    assert page.status_code == 403 and "already started this study" in page.text
    assert sid not in page.text and token not in page.text and "set-cookie" not in page.headers
    # Another assignment of the same worker is not the same entry either.
    other = start(fresh_browser(client), {**MTURK, "assignmentId": "ASSIGN2"})
    assert other.status_code == 403
    assert snapshot(db_url, sid) == before  # nothing changed in the real worker's session
    assert outcomes(db_url) == ["refused_without_resume_key"] * 3


def test_the_same_hit_link_resumes_without_the_cookie(client, db_url) -> None:
    created = start(client, MTURK)
    assert created.status_code == 303
    sid = created.headers["location"].removeprefix("/play/")
    # Lost the cookie (another browser): the same (workerId, assignmentId, hitId) resumes.
    again = start(fresh_browser(client), MTURK)
    assert again.status_code == 303 and again.headers["location"] == f"/play/{sid}"
    # The cookie alone resumes too, from the landing page and from the form.
    assert client.get("/s/tasc-nav1", follow_redirects=False).headers["location"] == f"/play/{sid}"
    assert start(client, {"workerId": "A1B2C3"}).headers["location"] == f"/play/{sid}"
    assert outcomes(db_url) == ["resumed_by_platform_ids", "resumed_by_token"]


def test_a_cookie_resumes_only_its_own_worker(client) -> None:
    sid = start(client, MTURK).headers["location"].removeprefix("/play/")
    # Someone else in the same browser, from their own HIT link: a landing page, not the session.
    other = client.get("/s/tasc-nav1?workerId=ZZZ9&assignmentId=AS9&hitId=HIT1", follow_redirects=False)
    assert other.status_code == 200 and sid not in other.text
    theirs = start(client, {**MTURK, "workerId": "ZZZ9", "assignmentId": "AS9"})
    assert theirs.status_code == 303 and theirs.headers["location"] != f"/play/{sid}"


def test_prolific_resumes_with_its_three_ids_and_is_its_own_namespace(client, db_url) -> None:
    mturk_sid = start(client, MTURK).headers["location"].removeprefix("/play/")
    # The same string as a Prolific id is another person: a new session, not a refusal.
    created = start(fresh_browser(client), PROLIFIC)
    assert created.status_code == 303
    prolific_sid = created.headers["location"].removeprefix("/play/")
    assert prolific_sid != mturk_sid
    assert start(fresh_browser(client), PROLIFIC).headers["location"] == f"/play/{prolific_sid}"
    assert start(fresh_browser(client), {"PROLIFIC_PID": "A1B2C3"}).status_code == 403
    assert start(fresh_browser(client), {**PROLIFIC, "SESSION_ID": "PS2"}).status_code == 403
    with session_factory(db_url)() as db:
        platforms = {s.id: s.platform for s in db.scalars(select(StudySession))}
    assert platforms == {mturk_sid: "mturk", prolific_sid: "prolific"}
    assert outcomes(db_url) == ["resumed_by_platform_ids", "refused_without_resume_key",
                                "refused_without_resume_key"]


def test_a_finished_worker_is_turned_away_even_with_another_hit(client, db_url) -> None:
    sid = start(client, MTURK).headers["location"].removeprefix("/play/")
    with session_factory(db_url)() as db:
        db.get(StudySession, sid).status = "completed"
        db.commit()
    r = start(fresh_browser(client), {**MTURK, "assignmentId": "ASSIGN7", "hitId": "HIT7"})
    assert r.status_code == 403 and "already started this study" in r.text and sid not in r.text
    assert outcomes(db_url) == ["turned_away"]


def test_turk_submit_to_must_be_an_mturk_origin(client, db_url, settings, catalog) -> None:
    for hostile in ("javascript:alert(document.domain)//x", "https://evil.invalid/collect",
                    "http://www.mturk.com", "https://www.mturk.com.evil.invalid",
                    "https://www.mturk.com/path", "https://user@www.mturk.com", "data:text/html,x"):
        r = client.get("/s/tasc-nav1", params={**MTURK, "turkSubmitTo": hostile})
        assert r.status_code == 422 and "Mechanical Turk" in r.text and "alert" not in r.text, hostile
        r = start(fresh_browser(client), {**MTURK, "turkSubmitTo": hostile})
        assert r.status_code == 422 and "Mechanical Turk" in r.text, hostile
    with session_factory(db_url)() as db:
        assert db.scalars(select(StudySession)).all() == []
    # A session stored before the allow-list (or with a changed list) shows no form to that URL.
    ok = start(client, {**MTURK, "turkSubmitTo": "https://www.mturk.com/"})
    sid = ok.headers["location"].removeprefix("/play/")
    with session_factory(db_url)() as db:
        s = db.get(StudySession, sid)
        assert s.entry_params["turkSubmitTo"] == "https://www.mturk.com"
        s.entry_params = {**s.entry_params, "turkSubmitTo": "javascript:alert(1)//"}
        s.page_index = len(s.pages) - 1
        s.status = "completed"
        db.commit()
    page = client.get(f"/play/{sid}")
    assert "javascript:" not in page.text and 'id="mturk-form"' not in page.text
    assert "completion-code" in page.text
    # The list comes from settings.
    strict = create_app(settings.model_copy(update={"mturk_submit_origins": ["https://www.mturk.com"]}), catalog)
    with TestClient(strict) as c:
        assert c.get("/s/tasc-nav1", params=MTURK).status_code == 422
        assert c.get("/s/tasc-nav1", params={**MTURK, "turkSubmitTo": "https://www.mturk.com"}).status_code == 200


def test_the_completion_form_posts_to_mturk_only(client, db_url) -> None:
    sid = start(client, MTURK).headers["location"].removeprefix("/play/")
    with session_factory(db_url)() as db:
        s = db.get(StudySession, sid)
        s.page_index, s.status = len(s.pages) - 1, "completed"
        db.commit()
    page = client.get(f"/play/{sid}").text
    assert 'action="https://workersandbox.mturk.com/mturk/externalSubmit"' in page
    assert 'name="assignmentId" value="ASSIGN1"' in page


def test_a_prolific_completion_url_off_the_allowed_hosts_is_never_followed(settings, catalog, db_url) -> None:
    app = create_app(settings.model_copy(update={"prolific_completion_hosts": ["prolific.example"]}), catalog)
    with TestClient(app) as c:
        sid = c.post("/s/tasc-nav2/start", data=PROLIFIC, follow_redirects=False).headers["location"][6:]
        with session_factory(db_url)() as db:
            s = db.get(StudySession, sid)
            s.page_index = len(s.pages) - 2  # demographics, the last form
            db.commit()
        final = c.post(f"/play/{sid}/pages/{len(s.pages) - 2}", data={"age": "30"}, follow_redirects=False)
        assert final.status_code == 303 and final.headers["location"] == f"/play/{sid}"
        page = c.get(f"/play/{sid}").text
        assert "app.prolific.com" not in page and "completion-code" in page


def test_a_worker_id_has_one_spelling(client, db_url) -> None:
    sid = start(client, MTURK).headers["location"].removeprefix("/play/")
    # Lower case is the same MTurk worker (and resumes with the same ids); a space is no id at all.
    again = start(fresh_browser(client), {**MTURK, "workerId": "a1b2c3", "assignmentId": "assign1"})
    assert again.status_code == 303 and again.headers["location"] == f"/play/{sid}"
    for odd in ("A1B2C3 ", " A1B2C3", "A1B2\u00a0C3", "A1B2C3\ufffd", "A1B2.C3"):
        r = start(fresh_browser(client), {**MTURK, "workerId": odd, "assignmentId": "OTHER"})
        assert r.status_code == 422 and "damaged" in r.text, odd
    api = client.post("/api/studies/tasc-nav1/sessions", json={"worker_id": "a1b2c3", "platform": "mturk"})
    assert api.status_code == 403  # the same worker, without their ids
    with session_factory(db_url)() as db:
        assert [s.worker_id for s in db.scalars(select(StudySession))] == ["A1B2C3"]


def test_an_assignment_belongs_to_one_worker(client, db_url) -> None:
    start(client, MTURK)
    r = start(fresh_browser(client), {**MTURK, "workerId": "SOMEONEELSE"})
    assert r.status_code == 403 and "already used by another worker" in r.text
    with session_factory(db_url)() as db:
        assert len(db.scalars(select(StudySession)).all()) == 1
    assert outcomes(db_url) == ["ids_of_another_worker"]


def test_exclusions_and_participant_ids_keep_the_platforms_apart(client, db_url, tmp_path) -> None:
    """The same string on a lab link, on Prolific and on MTurk: three people, none a repeat."""
    import csv

    from teamstudy.services.export import export_all

    client.post("/api/studies/tasc-nav2/sessions", json={"worker_id": "afuture9", "platform": "link"})
    start(fresh_browser(client), {"PROLIFIC_PID": "afuture9", "STUDY_ID": "s", "SESSION_ID": "t"}, "tasc-nav2")
    start(fresh_browser(client), {"workerId": "AFUTURE9", "assignmentId": "AS9", "hitId": "H9"}, "tasc-nav2")
    with session_factory(db_url)() as db:
        export_all(db, tmp_path, key=b"k")
    with open(tmp_path / "participants.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert sorted(r["platform"] for r in rows) == ["link", "mturk", "prolific"]
    assert len({r["participant_id"] for r in rows}) == 3
    assert not any("repeat_session" in r["exclusion_reasons"] for r in rows)


def test_another_site_cannot_post_our_forms(client, db_url) -> None:
    """CSRF: a page elsewhere that posts the start form would plant its session's resume cookie."""
    for headers in ({"Origin": "https://evil.example"}, {"Origin": "null"},
                    {"Sec-Fetch-Site": "cross-site"}, {"Origin": "http://testserver.evil.example"}):
        r = client.post("/s/tasc-nav1/start", data=MTURK, headers=headers, follow_redirects=False)
        assert r.status_code == 403 and "another website" in r.text and "set-cookie" not in r.headers
        assert client.post("/researcher/logout", headers=headers).status_code == 403
    with session_factory(db_url)() as db:
        assert db.scalars(select(StudySession)).all() == []
    # A privacy mode's "null" origin is trusted only with the browser's own same-origin label.
    null_ok = client.post("/s/tasc-nav1/start", data={"workerId": "NULLOK", "assignmentId": "N1", "hitId": "H"},
                          headers={"Origin": "null", "Sec-Fetch-Site": "same-origin"}, follow_redirects=False)
    assert null_ok.status_code == 303
    # The participant's own page (same origin) and clients that are not browsers are served.
    own = client.post("/s/tasc-nav1/start", data=MTURK, follow_redirects=False,
                      headers={"Origin": "http://testserver", "Sec-Fetch-Site": "same-origin"})
    assert own.status_code == 303


def test_many_prolific_participants_share_one_study_id(client, db_url) -> None:
    """A Prolific STUDY_ID is every participant's; only the SESSION_ID is one worker's."""
    sids = set()
    for i in range(3):
        r = start(fresh_browser(client), {"PROLIFIC_PID": f"5f00000000000000000000{i:02d}",
                                          "STUDY_ID": "6a1b", "SESSION_ID": f"se{i}"}, "tasc-nav2")
        assert r.status_code == 303, r.text
        sids.add(r.headers["location"])
    assert len(sids) == 3
    taken = start(fresh_browser(client), {"PROLIFIC_PID": "5fother", "STUDY_ID": "6a1b", "SESSION_ID": "se1"},
                  "tasc-nav2")
    assert taken.status_code == 403  # that Prolific session is another participant's
