"""Security headers on every kind of response: the CSP, framing, referrers, sniffing, caching."""

from __future__ import annotations

import re

import pytest
from fastapi.testclient import TestClient

from teamstudy.api.security_headers import SecurityHeadersMiddleware
from teamstudy.core.settings import REPO_ROOT
from teamstudy.main import create_app
from tests.utils import to_trials

FRAMES = "https://worker.mturk.com https://workersandbox.mturk.com https://www.mturk.com"
FORMS = ("https://www.mturk.com https://workersandbox.mturk.com https://worker.mturk.com "
         "https://app.prolific.com https://app.prolific.co")
# Written out by hand, not built from the code under test.
PARTICIPANT_CSP = (
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; connect-src 'self'; "
    f"object-src 'none'; base-uri 'none'; frame-ancestors 'self' {FRAMES}; form-action 'self' {FORMS}"
)
RESEARCHER_CSP = (
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; connect-src 'self'; "
    "object-src 'none'; base-uri 'none'; frame-ancestors 'none'; form-action 'self'"
)
TEMPLATES = REPO_ROOT / "frontend" / "templates"
SCRIPTS = REPO_ROOT / "frontend" / "static" / "js"


def assert_participant_headers(r, what: str) -> None:
    h = r.headers
    assert h.get("content-security-policy") == PARTICIPANT_CSP, what
    assert h.get("x-content-type-options") == "nosniff", what
    assert h.get("referrer-policy") == "same-origin", what
    # The HIT shows these pages in an iframe on MTurk: X-Frame-Options cannot allow that.
    assert "x-frame-options" not in h, what


def assert_researcher_headers(r, what: str) -> None:
    h = r.headers
    assert h.get("content-security-policy") == RESEARCHER_CSP, what
    assert h.get("x-frame-options") == "DENY", what
    assert h.get("cache-control") == "no-store", what
    assert h.get("x-content-type-options") == "nosniff", what
    assert h.get("referrer-policy") == "same-origin", what


@pytest.fixture
def researcher_client(settings, catalog):
    app = create_app(settings.model_copy(update={"researcher_token": "s3cret", "pseudonym_key": "k"}), catalog)
    with TestClient(app) as c:
        yield c


def test_every_participant_response_has_the_headers(researcher_client) -> None:
    c = researcher_client
    link = "/s/tasc-nav1?workerId=W1&assignmentId=A1&hitId=H1&turkSubmitTo=https://workersandbox.mturk.com"
    responses = {
        "index": c.get("/"),
        "landing": c.get(link),
        "MTurk preview": c.get("/s/tasc-nav1?assignmentId=ASSIGNMENT_ID_NOT_AVAILABLE"),
        "unknown study (404 page)": c.get("/s/nope"),
        "health": c.get("/healthz"),
        "stylesheet": c.get("/static/css/site.css"),
        "page module": c.get("/static/js/gridworld/main.js"),
        "missing static file": c.get("/static/nope.js"),
        "OpenAPI schema": c.get("/openapi.json"),
    }
    started = c.post("/s/tasc-nav1/start", data={"workerId": "W1", "assignmentId": "A1"}, follow_redirects=False)
    responses["start (redirect)"] = started
    sid = started.headers["location"].removeprefix("/play/")
    responses["consent page"] = c.get(f"/play/{sid}")
    responses["consent form post"] = c.post(f"/play/{sid}/pages/0", data={"agree": "yes"}, follow_redirects=False)
    c.post(f"/play/{sid}/pages/1", data={})
    responses["nav 1 task page"] = c.get(f"/play/{sid}")
    assert "/static/js/gridworld/main.js" in responses["nav 1 task page"].text
    created = c.post("/api/studies/tasc-tower/sessions", json={})
    responses["JSON API create"] = created
    tower = to_trials(c, created.json())["session_id"]
    responses["tower task page"] = c.get(f"/play/{tower}")
    assert "/static/js/tower/main.js" in responses["tower task page"].text
    responses["JSON API view"] = c.get(f"/api/sessions/{tower}")
    responses["JSON API 404"] = c.get("/api/sessions/nope")
    responses["JSON API 422"] = c.post(f"/api/sessions/{tower}/events", json={"type": "move", "nonsense": 1})
    for what, r in responses.items():
        assert r.status_code < 500, what
        assert_participant_headers(r, what)


def test_every_researcher_response_and_export_has_the_headers_and_no_store(researcher_client) -> None:
    c = researcher_client
    bearer = {"Authorization": "Bearer s3cret"}
    responses = {
        "login page": c.get("/researcher/login"),
        "dashboard before login (redirect)": c.get("/researcher/", follow_redirects=False),
        "wrong token": c.post("/researcher/login", data={"token": "wrong"}),
        "API without a token": c.get("/api/researcher/studies"),
        "API progress": c.get("/api/researcher/studies", headers=bearer),
        "API export": c.get("/api/researcher/export.zip", headers=bearer),
        "API export of one study": c.get("/api/researcher/export.zip?study=tasc-nav1", headers=bearer),
        "login": c.post("/researcher/login", data={"token": "s3cret"}, follow_redirects=False),
    }
    responses["dashboard"] = c.get("/researcher/")
    responses["export"] = c.get("/researcher/export.zip")
    responses["export of one study"] = c.get("/researcher/export.zip?study=tasc-tower")
    responses["logout"] = c.post("/researcher/logout", follow_redirects=False)
    assert responses["export"].headers["content-type"] == "application/zip"
    assert responses["API export"].headers["content-type"] == "application/zip"
    for what, r in responses.items():
        assert r.status_code < 500, what
        assert_researcher_headers(r, what)


def test_a_closed_researcher_side_still_sends_the_headers(client) -> None:
    for path in ("/researcher/", "/researcher/login", "/api/researcher/studies", "/api/researcher/export.zip"):
        r = client.get(path)
        assert r.status_code == 403
        assert_researcher_headers(r, path)


def test_frame_ancestors_and_form_action_follow_the_settings(settings, catalog) -> None:
    app = create_app(settings.model_copy(update={
        "mturk_submit_origins": ["https://mturk.example:8443"], "mturk_frame_origins": ["https://w.example"],
        "prolific_completion_hosts": ["p.example"]}), catalog)
    with TestClient(app) as c:
        csp = c.get("/").headers["content-security-policy"]
    assert "frame-ancestors 'self' https://w.example;" in csp
    assert csp.endswith("form-action 'self' https://mturk.example:8443 https://w.example https://p.example")


@pytest.mark.parametrize("origin", ["https://x.example; script-src *", "https://x.example/path", "*", "x.example"])
def test_an_mturk_origin_that_is_not_an_origin_is_refused(origin: str) -> None:
    with pytest.raises(ValueError, match="must be origins"):
        SecurityHeadersMiddleware(lambda *a: None, frame_origins=[origin], form_origins=[])  # type: ignore[arg-type]


#: Templates the app never serves: ``teamstudy replay`` writes this page to a file that is opened
#: from disk, where no Content-Security-Policy applies, and it must be self-contained, so its style
#: is inline. It holds no script at all (tests/test_replay_cli.py checks the page it writes).
OFFLINE_TEMPLATES = {"replay_file.html"}


@pytest.mark.parametrize("path", sorted(TEMPLATES.glob("*.html")), ids=lambda p: p.name)
def test_templates_need_no_inline_script_or_style(path) -> None:
    """What a policy without 'unsafe-inline' would block: the e2e test shows none of it happens."""
    html = path.read_text()
    for tag, body in re.findall(r"(<script\b[^>]*>)(.*?)</script>", html, flags=re.IGNORECASE | re.DOTALL):
        assert re.search(r'\bsrc="/static/', tag) and not body.strip(), f"inline script: {tag}{body[:40]}"
    assert len(re.findall(r"<script\b", html, flags=re.IGNORECASE)) == len(re.findall(r"</script>", html))
    if path.name in OFFLINE_TEMPLATES:
        assert not re.search(r"<script\b", html, flags=re.IGNORECASE), "a script in an offline page"
    else:
        assert not re.search(r"<style\b", html, flags=re.IGNORECASE), "style element"
        assert not re.search(r"\sstyle\s*=", html, flags=re.IGNORECASE), "style attribute"
    assert not re.search(r"\son[a-z]+\s*=", html, flags=re.IGNORECASE), "event handler attribute"
    assert "javascript:" not in html.lower()
    for url in re.findall(r'(?:src|href)="([^"]*)"', html):
        assert url.startswith(("/", "data:", "{{", "#")) or url == "", f"another origin: {url}"


@pytest.mark.parametrize("path", sorted(SCRIPTS.rglob("*.js")), ids=lambda p: str(p.relative_to(SCRIPTS)))
def test_page_modules_need_no_eval_or_inline_style(path) -> None:
    js = path.read_text()
    assert not re.search(r"\beval\s*\(|new\s+Function\s*\(|setTimeout\s*\(\s*['\"`]", js)
    assert not re.search(r"setAttribute\(\s*['\"]style['\"]", js), "a style attribute (CSSOM is fine)"
    # Markup with a style attribute (``el.style = ...`` and ``el.style.x = ...`` are the CSSOM: fine).
    assert not re.search(r"(?<![.\w])style\s*=\s*\\?['\"]", js), "style= in markup"


def test_a_sessions_pages_and_state_are_never_cached(client) -> None:
    created = client.post("/api/studies/tasc-nav1/sessions", json={})
    sid = created.json()["session_id"]
    for r in (created, client.get(f"/api/sessions/{sid}"), client.get(f"/play/{sid}")):
        assert r.headers["cache-control"] == "no-store", r.url
    assert "cache-control" not in client.get("/static/css/site.css").headers
