"""Issue 8 on the form pages: required answers named and kept, friendly messages, robots by name,
the Prolific completion page, friendly error pages with a way back, and desktop-only studies."""

from __future__ import annotations

import copy
import re
from typing import Any

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import Response, StudySession
from teamstudy.main import create_app
from teamstudy.services import flow
from teamstudy.services.catalog import StudyCatalog, snapshot_of
from teamstudy.study.schema import Recruitment, StudyConfig
from tests.api.test_input_limits import session_on

PHONE_UA = ("Mozilla/5.0 (Linux; Android 14; Pixel 8) AppleWebKit/537.36 (KHTML, like Gecko) "
            "Chrome/126.0 Mobile Safari/537.36")
DESKTOP_UA = "Mozilla/5.0 (X11; Linux x86_64) AppleWebKit/537.36 (KHTML, like Gecko) Chrome/126.0 Safari/537.36"
PROLIFIC = {"PROLIFIC_PID": "5f0c1a2b3c4d5e6f7a8b9c0d", "STUDY_ID": "S1", "SESSION_ID": "PS1"}


def variant(catalog: StudyCatalog, study_id: str, change: Any) -> StudyConfig:
    """A shipped study with ``change(data)`` applied to its dumped configuration, validated."""
    data = copy.deepcopy(snapshot_of(catalog.studies[study_id]))
    change(data)
    return StudyConfig.model_validate(data)


def app_with(settings, catalog: StudyCatalog, *studies: StudyConfig) -> TestClient:
    return TestClient(create_app(settings, StudyCatalog({s.id: s for s in studies}, catalog.cache_dir)))


def responses_of(db_url: str, sid: str) -> list[Response]:
    with session_factory(db_url)() as db:
        return list(db.scalars(select(Response).where(Response.session_id == sid)))


def test_a_questionnaire_with_blanks_is_refused_naming_them_and_keeps_the_answers(client, db_url) -> None:
    sid, index = session_on(client, db_url, "tasc-nav1", "questionnaire")
    answers = {i: "4" for i in ("mr1", "mr3", "cja2", "cms1", "cms2", "cms3", "cms4")} | {"check": "2"}
    page = client.post(f"/play/{sid}/pages/{index}", data=answers)
    assert page.status_code == 422
    assert ("Please answer every statement before you continue. Not answered yet (2): “The robot did "
            "not understand what I was trying to accomplish.”, “The robot was lazy.”") in page.text
    marked = re.findall(r'<fieldset class="item missing" id="item-(\w+)"', page.text)
    assert marked == ["mr2", "cja1"]
    assert 'id="missing-cja1">Please answer this statement.' in page.text
    assert 'name="mr1" value="4" checked' in page.text and 'name="check" value="2" checked' in page.text
    assert page.text.count(" checked") == 8
    assert responses_of(db_url, sid) == []  # nothing stored
    api = client.post(f"/api/sessions/{sid}/pages/{index}", json={"answers": {**answers, "mr2": "1"}})
    assert api.status_code == 422 and api.json()["detail"] == (
        "Please answer this statement before you continue: “The robot was lazy.”")
    ok = client.post(f"/play/{sid}/pages/{index}", data={**answers, "mr2": "1", "cja1": "5"}, follow_redirects=False)
    assert ok.status_code == 303
    assert {r.item_id: r.value for r in responses_of(db_url, sid)}["cja1"] == 5


def test_every_radio_is_a_labelled_point_of_its_statement(client, db_url) -> None:
    sid, _ = session_on(client, db_url, "tasc-nav1", "questionnaire")
    page = client.get(f"/play/{sid}").text
    lazy = re.search(r'<fieldset class="item" id="item-cja1">(.*?)</fieldset>', page, re.S).group(1)
    assert "<legend><span class=\"statement\">The robot was lazy.</span></legend>" in lazy
    labels = re.findall(r'<label><input type="radio" name="cja1" value="(\d)"> <span>([^<]+)</span></label>', lazy)
    assert labels == [("1", "Strongly disagree"), ("2", "Disagree"), ("3", "Neither agree nor disagree"),
                      ("4", "Agree"), ("5", "Strongly agree")]
    assert "<table" not in page and "Robot Blue" in page  # about the robot just met


def test_required_false_per_page_and_per_item(catalog) -> None:
    nav1 = catalog.studies["tasc-nav1"]
    page = {"kind": "questionnaire", "condition": "equal"}
    q = nav1.questionnaire
    everything = [i.id for i in q.items]
    assert flow.unanswered(nav1, page, {}) == everything
    one_optional = nav1.model_copy(update={"questionnaire": q.model_copy(update={"items": [
        q.items[0].model_copy(update={"required": False}), *q.items[1:]]})})
    assert flow.unanswered(one_optional, page, {}) == everything[1:]
    page_optional = nav1.model_copy(update={"questionnaire": q.model_copy(update={"required": False, "items": [
        *q.items[:-1], q.items[-1].model_copy(update={"required": True})]})})
    assert flow.unanswered(page_optional, page, {"mr1": "3"}) == ["cms4"]
    assert flow.unanswered(page_optional, page, {"cms4": "3"}) == []
    nav2 = catalog.studies["tasc-nav2"]
    optional_choice = nav2.model_copy(update={"post_study": nav2.post_study.model_copy(update={"required": False})})
    assert flow.unanswered(nav2, {"kind": "post_study"}, {"why": "x"}) == ["choice"]
    assert flow.unanswered(optional_choice, {"kind": "post_study"}, {}) == []


def test_an_optional_item_is_marked_and_may_be_skipped(settings, catalog, db_url) -> None:
    def change(data: dict) -> None:
        data["questionnaire"]["items"][0]["required"] = False
    with app_with(settings, catalog, variant(catalog, "tasc-nav1", change)) as c:
        sid, index = session_on(c, db_url, "tasc-nav1", "questionnaire")
        assert "(optional)" in c.get(f"/play/{sid}").text.split('id="item-mr2"')[0]
        answers = {i.id: "3" for i in catalog.studies["tasc-nav1"].questionnaire.items[1:]} | {"check": "2"}
        assert c.post(f"/play/{sid}/pages/{index}", data=answers, follow_redirects=False).status_code == 303
    assert "mr1" not in {r.item_id for r in responses_of(db_url, sid)}


@pytest.mark.parametrize("typed", ["17", "seventeen", "30 years", "121"])
def test_a_wrong_age_keeps_what_was_typed_and_says_what_to_enter(client, db_url, typed) -> None:
    sid, index = session_on(client, db_url, "tasc-nav1", "demographics")
    page = client.post(f"/play/{sid}/pages/{index}", data={"age": typed, "gender": "3", "gender_text": "über"})
    assert page.status_code == 422
    assert '<p class="error" role="alert">Please enter your age as a number from 18 to 120.</p>' in page.text
    assert f'name="age" type="text" inputmode="numeric"' in page.text and f'value="{typed}"' in page.text
    assert 'name="gender" value="3" checked' in page.text and 'value="über"' in page.text
    assert responses_of(db_url, sid) == []
    ok = client.post(f"/play/{sid}/pages/{index}", data={"age": "18", "gender": "3"}, follow_redirects=False)
    assert ok.status_code == 303 and {r.item_id: r.value for r in responses_of(db_url, sid)}["age"] == 18


@pytest.mark.parametrize(("study", "kind", "answers"), [
    ("tasc-nav1", "demographics", {"age": "--30", "gender": "1"}),     # two minus signs
    ("tasc-nav1", "demographics", {"age": "1" * 4301, "gender": "1"}),  # int() refuses > 4,300 digits
    ("tasc-nav1", "demographics", {"age": "30", "gender": "-" * 2 + "1"}),
    ("tasc-nav2", "post_study", {"choice": "--1"}),
    ("tasc-nav1", "questionnaire", {"mr1": "9" * 5000}),
])
def test_a_number_no_one_could_mean_is_a_friendly_refusal_not_a_crash(client, db_url, study, kind, answers) -> None:
    sid, index = session_on(client, db_url, study, kind)
    page = client.post(f"/play/{sid}/pages/{index}", data=answers)
    assert page.status_code == 422 and page.headers["content-type"].startswith("text/html")
    api = client.post(f"/api/sessions/{sid}/pages/{index}", json={"answers": answers})
    assert api.status_code == 422 and "Please" in api.json()["detail"]
    assert responses_of(db_url, sid) == []


@pytest.mark.parametrize(("study", "kind", "answers"), [
    ("tasc-nav2", "post_study", {"choice": "1", "agree": "yes"}),
    ("tasc-nav1", "demographics", {"age": "30", "gender": "1", "zzz": "x"}),
    ("tasc-nav1", "consent", {"agree": "yes", "age": "30"}),
])
def test_a_field_the_page_does_not_ask_is_refused_on_every_page(client, db_url, study, kind, answers) -> None:
    sid, index = session_on(client, db_url, study, kind)
    refused = client.post(f"/api/sessions/{sid}/pages/{index}", json={"answers": answers})
    assert refused.status_code == 422 and "This page asks no question called" in refused.json()["detail"]
    assert responses_of(db_url, sid) == []


def test_demographics_may_be_skipped_unless_required(settings, client, catalog, db_url) -> None:
    sid, index = session_on(client, db_url, "tasc-nav1", "demographics")
    assert client.post(f"/play/{sid}/pages/{index}", data={}, follow_redirects=False).status_code == 303

    def change(data: dict) -> None:
        data["demographics"]["required"] = True
    with app_with(settings, catalog, variant(catalog, "tasc-nav1", change)) as c:
        sid, index = session_on(c, db_url, "tasc-nav1", "demographics")
        page = c.post(f"/play/{sid}/pages/{index}", data={"gender_text": "x"})
        assert page.status_code == 422 and ("Please enter your age as a number from 18 to 120. Please choose "
                                            "an answer for gender (“Prefer not to answer” is one of them).") in page.text


def test_consent_refused_in_words_a_participant_understands(client, db_url) -> None:
    sid, _ = session_on(client, db_url, "tasc-nav1", "consent")
    page = client.post(f"/play/{sid}/pages/0", data={"agree": "no"})
    assert page.status_code == 422 and "please press the button that says you agree" in page.text


def test_robots_named_in_the_yaml_follow_their_condition(settings, catalog, db_url) -> None:
    def change(data: dict) -> None:
        data["conditions"][0]["robot"] = {"name": "Ada", "color": "#123456"}   # value
        data["conditions"][1]["robot"] = {"name": "Bo", "color": "#654321"}    # legibility
    nav2 = variant(catalog, "tasc-nav2", change)
    with app_with(settings, catalog, nav2) as c:
        for first, names in (("legibility", ["Bo", "Ada"]), ("value", ["Ada", "Bo"])):
            sid = c.post("/api/studies/tasc-nav2/sessions", json={"condition": first}).json()["session_id"]
            with session_factory(db_url)() as db:
                s = db.get(StudySession, sid)
                s.page_index = next(i for i, p in enumerate(s.pages) if p["kind"] == "post_study")
                db.commit()
            view = c.get(f"/api/sessions/{sid}").json()
            assert view["form"]["choices"] == [*names, "No preference"]
    # The study's own choices win.
    fixed = variant(catalog, "tasc-nav2", lambda d: d["post_study"].update(choices=["First", "Second"]))
    from teamstudy.study.teammates import preference_choices, teammates
    assert preference_choices(fixed, ["legibility", "value"]) == ["First", "Second"]
    assert [r.name for r in teammates(catalog.studies["tasc-nav2"], ["legibility", "value"]).values()] == [
        "Robot Blue", "Robot Orange"]


def test_the_new_teammate_and_practice_over_pages(client, db_url) -> None:
    sid, _ = session_on(client, db_url, "tasc-tower", "new_teammate")
    page = client.get(f"/play/{sid}").text
    assert "<h1>From now on you work with a new robot</h1>" in page
    assert re.search(r"Your new teammate is .*<strong>Robot Orange</strong>", page)
    assert "Until now you worked with" in page and "<strong>Robot Blue</strong>" in page
    assert 'fill="#b04a00"' in page and "style=" not in page  # the colour without a style attribute
    sid, _ = session_on(client, db_url, "tasc-tower", "practice_over")
    page = client.get(f"/play/{sid}").text
    assert "<h1>The practice is over</h1>" in page and "the real trials begin" in page


def test_prolific_sees_the_debrief_and_one_code_also_when_coming_back(client, db_url) -> None:
    started = client.post("/s/tasc-tower/start", data=PROLIFIC, follow_redirects=False)
    sid = started.headers["location"].removeprefix("/play/")
    with session_factory(db_url)() as db:
        s = db.get(StudySession, sid)
        assert s.completion_code == "TEAMSTUDY"
        s.page_index = len(s.pages) - 2  # demographics, the last form
        db.commit()
    final = client.post(f"/play/{sid}/pages/{len(s.pages) - 2}", data={"age": "30"}, follow_redirects=False)
    assert final.status_code == 303 and final.headers["location"] == f"/play/{sid}"
    page = client.get(f"/play/{sid}").text
    assert "between the two parts of this study" in page  # the debrief, before going back
    assert re.findall(r'id="completion-code">(\w+)<', page) == ["TEAMSTUDY"]
    assert '<a class="primary" id="prolific-return" href="https://app.prolific.com/submissions/complete?cc=TEAMSTUDY">' in page
    # The link again, in another browser (no cookie): the same session, the same code.
    other = TestClient(client.app)
    again = other.post("/s/tasc-tower/start", data=PROLIFIC, follow_redirects=False)
    assert again.headers["location"] == f"/play/{sid}"
    assert re.findall(r'id="completion-code">(\w+)<', other.get(f"/play/{sid}").text) == ["TEAMSTUDY"]
    assert other.get(f"/api/sessions/{sid}").json()["completion_code"] == "TEAMSTUDY"


def test_a_prolific_code_alone_makes_the_completion_link() -> None:
    r = Recruitment.model_validate({"platform": "prolific", "prolific_completion_code": "C1ABC2"})
    assert r.prolific_url == "https://app.prolific.com/submissions/complete?cc=C1ABC2"
    old = Recruitment.model_validate({"prolific_completion_url": "https://app.prolific.com/submissions/complete?cc=OLD9"})
    assert old.prolific_code == "OLD9"  # a stored snapshot from before the code existed


def test_error_pages_link_back_to_where_the_participant_belongs(client, db_url) -> None:
    started = client.post("/s/tasc-nav1/start", data={}, follow_redirects=False)
    sid = started.headers["location"].removeprefix("/play/")
    # GET on a form's address (a reload after a refused page) and on the start address.
    opened = client.get(f"/play/{sid}/pages/3", follow_redirects=False)
    assert opened.status_code == 303 and opened.headers["location"] == f"/play/{sid}"
    opened = client.get("/s/tasc-nav1/start?workerId=W1", follow_redirects=False)
    assert opened.status_code == 303 and opened.headers["location"] == "/s/tasc-nav1?workerId=W1"
    wrong = client.delete(f"/play/{sid}")
    assert wrong.status_code == 405 and "<h1>This page cannot be opened that way</h1>" in wrong.text
    assert f'href="/play/{sid}">Go back to your study<' in wrong.text
    lost = client.get("/no/such/page")  # the browser holds nav 1's resume cookie
    assert lost.status_code == 404 and 'href="/s/tasc-nav1">Go back to “Drive the car together”<' in lost.text
    gone = TestClient(client.app).get("/play/no-such-session")
    assert gone.status_code == 404 and "/play/no-such-session" not in gone.text.split("<h1>")[1]
    assert 'href="/">The studies on this server<' in gone.text
    damaged = client.post(f"/play/{sid}/pages/x", data={})
    assert damaged.status_code == 422 and "<h1>This link is damaged</h1>" in damaged.text
    assert f'href="/play/{sid}"' in damaged.text
    logout = client.get("/researcher/logout")  # a POST-only address, opened
    assert logout.status_code == 405 and 'href="/s/tasc-nav1"' in logout.text and "{" not in logout.text
    closed = client.get("/researcher/", follow_redirects=True)
    assert closed.status_code == 403 and "<h1>The researcher pages are closed</h1>" in closed.text
    assert 'href="/s/tasc-nav1"' in closed.text
    # A browser that opens an API address gets a page; the API's own clients get JSON.
    browser = client.get("/api/sessions/nope", headers={"Accept": "text/html,application/xhtml+xml,*/*;q=0.8"})
    assert browser.status_code == 404 and browser.headers["content-type"].startswith("text/html")
    assert "nothing to read here" in browser.text and "no session" not in browser.text
    assert client.get("/api/sessions/nope").json() == {"detail": "no session 'nope'"}


def test_a_desktop_only_study_sends_phones_a_polite_page_before_consent(settings, catalog, db_url) -> None:
    desktop = variant(catalog, "tasc-nav1", lambda d: d.update(devices=["desktop"]))
    with app_with(settings, catalog, desktop) as c:
        phone = c.get("/s/tasc-nav1?workerId=W1", headers={"User-Agent": PHONE_UA})
        assert phone.status_code == 200 and "<h1>Please use a computer for this study</h1>" in phone.text
        assert 'id="start"' not in phone.text and "/s/tasc-nav1?workerId=W1" in phone.text
        hinted = c.get("/s/tasc-nav1", headers={"User-Agent": DESKTOP_UA, "Sec-CH-UA-Mobile": "?1"})
        assert "Please use a computer" in hinted.text
        posted = c.post("/s/tasc-nav1/start", data={"workerId": "W1"}, headers={"User-Agent": PHONE_UA},
                        follow_redirects=False)
        assert posted.status_code == 403 and "Please use a computer" in posted.text
        with session_factory(db_url)() as db:
            assert db.scalars(select(StudySession)).all() == []
        preview = c.get("/s/tasc-nav1?assignmentId=ASSIGNMENT_ID_NOT_AVAILABLE", headers={"User-Agent": PHONE_UA})
        assert 'id="needs-computer"' in preview.text
        for ua, hint in ((DESKTOP_UA, None), (PHONE_UA, "?0")):  # the hint wins over the UA
            headers = {"User-Agent": ua} | ({"Sec-CH-UA-Mobile": hint} if hint else {})
            assert 'id="start"' in c.get("/s/tasc-nav1", headers=headers).text
    # The shipped studies take phones.
    with app_with(settings, catalog, catalog.studies["tasc-nav1"]) as c:
        assert 'id="start"' in c.get("/s/tasc-nav1", headers={"User-Agent": PHONE_UA}).text
