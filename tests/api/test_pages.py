"""Participant pages: landing, start, resume after a refresh, clear error pages."""

from __future__ import annotations


def test_landing_consent_instructions_then_the_task(client) -> None:
    page = client.get("/s/tasc-nav1?condition=equal&workerId=W1")
    assert page.status_code == 200
    assert "Drive the car together" in page.text and "dark green" in page.text
    assert 'name="condition" value="equal"' in page.text
    started = client.post("/s/tasc-nav1/start", data={"condition": "equal", "workerId": "W1"},
                          follow_redirects=False)
    assert started.status_code == 303
    sid = started.headers["location"].removeprefix("/play/")
    consent = client.get(f"/play/{sid}")
    assert "Consent to take part" in consent.text and f"/play/{sid}/pages/0" in consent.text
    r = client.post(f"/play/{sid}/pages/0", data={"agree": "yes"}, follow_redirects=False)
    assert r.status_code == 303 and r.headers["location"] == f"/play/{sid}"
    assert "I have read the instructions" in client.get(f"/play/{sid}").text
    # A repeated consent form (a double click, the back button) changes nothing.
    client.post(f"/play/{sid}/pages/0", data={"agree": "yes"})
    client.post(f"/play/{sid}/pages/1", data={})
    play = client.get(f"/play/{sid}")
    assert play.status_code == 200 and 'data-session="' + sid in play.text
    assert "/static/js/gridworld/main.js" in play.text
    # Opening the study link again resumes the same session instead of starting another.
    again = client.get("/s/tasc-nav1", follow_redirects=False)
    assert again.status_code == 303 and again.headers["location"] == f"/play/{sid}"
    assert client.get(f"/api/sessions/{sid}").json()["status"] == "ready"


def test_unknown_study_and_session_pages_say_what_is_wrong(client) -> None:
    r = client.get("/s/nope")
    assert r.status_code == 404 and "There is no study called" in r.text
    r = client.get("/play/nope")
    assert r.status_code == 404 and "open the study link again" in r.text


def test_index_lists_the_shipped_studies(client) -> None:
    r = client.get("/")
    assert all(f"/s/{s}" in r.text for s in ("chaski-teaming", "tasc-nav1", "tasc-nav2", "tasc-tower"))
    assert client.get("/healthz").json() == {"ok": True, "studies": ["chaski-teaming", "tasc-nav1", "tasc-nav2", "tasc-tower",
                                                                  "tercio-authority"]}


def test_static_modules_are_served(client) -> None:
    for path in ("/static/js/api.js", "/static/js/gridworld/main.js", "/static/js/gridworld/render.js",
                 "/static/css/site.css"):
        r = client.get(path)
        assert r.status_code == 200 and len(r.content) < 20_000


def test_condition_override_can_be_turned_off(settings, catalog) -> None:
    from fastapi.testclient import TestClient

    from teamstudy.main import create_app

    app = create_app(settings.model_copy(update={"allow_condition_override": False}), catalog)
    with TestClient(app) as c:
        r = c.post("/api/studies/tasc-nav1/sessions", json={"condition": "value"})
        assert r.status_code == 422 and "assigns conditions itself" in r.json()["detail"]
        page = c.post("/s/tasc-nav1/start", data={"condition": "value"}, follow_redirects=False)
        assert page.status_code == 303  # started, with the condition the server assigned
        index = c.get("/").text
        assert "condition=" not in index and "legibility" not in index  # no condition names shown


def test_an_unknown_address_gets_a_page_that_says_what_to_do(client) -> None:
    r = client.get("/no/such/page")
    assert r.status_code == 404 and "There is no page at this address" in r.text and "<h1>" in r.text
    r = client.delete("/s/tasc-nav1")
    assert r.status_code == 405 and "cannot be opened that way" in r.text
    api = client.get("/api/no/such")
    assert api.status_code == 404 and api.json() == {"detail": "Not Found"}
