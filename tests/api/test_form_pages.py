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


# Chaski 4.2: three open-ended questions after the 17 statements. Here on nav 1's questionnaire.
OPEN_QUESTIONS = [
    {"id": "performance", "text": "How would you describe the robot's performance?"},
    {"id": "contribution", "text": "What did the robot contribute to the team's effort?", "required": True},
    {"id": "fluency", "text": "How fluent was the teamwork?"},
]


def with_open_questions(catalog: StudyCatalog) -> StudyConfig:
    return variant(catalog, "tasc-nav1", lambda d: d["questionnaire"].update(open_questions=OPEN_QUESTIONS))


def every_statement(catalog: StudyCatalog) -> dict[str, str]:
    return {i.id: "4" for i in catalog.studies["tasc-nav1"].questionnaire.items} | {"check": "2"}


def test_open_questions_are_labelled_text_boxes_after_the_statements(settings, catalog, db_url) -> None:
    with app_with(settings, catalog, with_open_questions(catalog)) as c:
        sid, _ = session_on(c, db_url, "tasc-nav1", "questionnaire")
        page = c.get(f"/play/{sid}").text
    after = page.split('id="item-cms4"')[1]  # the last statement
    boxes = re.findall(r'<label for="answer-(\w+)"><span class="statement">([^<]+)</span>( <span class="muted">'
                       r'\(optional\)</span>)?</label>\s*<textarea id="answer-(\w+)" name="(\w+)" rows="4" '
                       r'cols="60" maxlength="5000">\n</textarea>', after)
    assert boxes == [
        ("performance", "How would you describe the robot&#39;s performance?", ' <span class="muted">(optional)</span>',
         "performance", "performance"),
        ("contribution", "What did the robot contribute to the team&#39;s effort?", "", "contribution", "contribution"),
        ("fluency", "How fluent was the teamwork?", ' <span class="muted">(optional)</span>', "fluency", "fluency"),
    ]
    assert after.index("</textarea>") < after.index('id="continue"')


def test_a_required_open_question_left_blank_is_named_and_the_answers_are_kept(settings, catalog, db_url) -> None:
    with app_with(settings, catalog, with_open_questions(catalog)) as c:
        sid, index = session_on(c, db_url, "tasc-nav1", "questionnaire")
        answers = every_statement(catalog) | {"performance": "\nIt was quick.\r\nReally.", "contribution": " \r\n "}
        page = c.post(f"/play/{sid}/pages/{index}", data=answers)
        assert page.status_code == 422
        assert ("Please answer this question before you continue: “What did the robot contribute to the "
                "team&#39;s effort?”") in page.text
        assert re.findall(r'class="(?:item|open-question) missing" id="(\S+)"', page.text) == ["question-contribution"]
        assert ('id="missing-contribution">Please answer this question.</p>\n    <textarea id="answer-contribution" '
                'name="contribution" rows="4" cols="60" maxlength="5000" aria-describedby="missing-contribution">'
                in page.text)
        # What was typed comes back, a leading line break included (the parser drops the first one).
        assert '<textarea id="answer-performance" name="performance" rows="4" cols="60" maxlength="5000">\n' \
               '\nIt was quick.\r\nReally.</textarea>' in page.text
        assert responses_of(db_url, sid) == []
        # Blank statements and a blank question together.
        api = c.post(f"/api/sessions/{sid}/pages/{index}", json={"answers": {"check": "2", "mr1": "3"}})
        assert api.status_code == 422 and api.json()["detail"] == (
            "Please answer every statement and question before you continue. Not answered yet (9): "
            "“The robot did not understand what I was trying to accomplish.”, “I knew which goal the robot was "
            "going towards.”, “The robot was lazy.”, “The robot put forth its best effort.”, “The robot tried "
            "to help me.”, “The robot did not cooperate with me.”, “The robot wanted to make the task easier "
            "for me.”, “The robot did not care about supporting me.”, “What did the robot contribute to the "
            "team's effort?”")


def test_an_answer_to_an_open_question_has_the_limits_of_free_text(settings, catalog, db_url) -> None:
    with app_with(settings, catalog, with_open_questions(catalog)) as c:
        sid, index = session_on(c, db_url, "tasc-nav1", "questionnaire")
        base = every_statement(catalog) | {"contribution": "Bags."}
        # The form names the question; the API's body check names the field (as for "why").
        too_long = c.post(f"/play/{sid}/pages/{index}", data=base | {"fluency": "a" * 5001})
        assert too_long.status_code == 422 and (
            "Your answer to “How fluent was the teamwork?” is 5,001 characters long; the most allowed is 5,000"
            in too_long.text)
        api = c.post(f"/api/sessions/{sid}/pages/{index}", json={"answers": base | {"fluency": "a" * 5001}})
        assert api.status_code == 422 and api.json()["detail"] == (
            "answers.fluency: the value is 5,001 characters long; the most allowed is 5,000")
        control = c.post(f"/play/{sid}/pages/{index}", data=base | {"fluency": "ok\x00"})
        assert control.status_code == 422 and (
            "Your answer to “How fluent was the teamwork?” holds the control character U+0000" in control.text)
        unknown = c.post(f"/api/sessions/{sid}/pages/{index}", json={"answers": base | {"fluenzy": "x"}})
        assert unknown.status_code == 422 and unknown.json()["detail"] == (
            "This page has no statements or questions called fluenzy.")
        assert responses_of(db_url, sid) == []
        # 5,001 characters as sent, 5,000 once CR LF is one line break (as the textarea counted them).
        fits = "a" * 2499 + "\r\n" + "b" * 2500
        ok = c.post(f"/play/{sid}/pages/{index}", data=base | {"fluency": fits}, follow_redirects=False)
        assert ok.status_code == 303
    stored = {r.item_id: r for r in responses_of(db_url, sid)}
    assert stored["fluency"].text == "a" * 2499 + "\n" + "b" * 2500 and len(stored["fluency"].text) == 5000
    assert "performance" not in stored  # an optional question left blank has no row
