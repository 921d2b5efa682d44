"""The researcher side is closed without the token, and shows progress and data with it; the
login locks an address out after repeated failures, its cookie expires, and one can log out."""

from __future__ import annotations

import hashlib
import hmac
import io
import json
import re
import time
import zipfile

import pytest
from fastapi.testclient import TestClient
from uvicorn.middleware.proxy_headers import ProxyHeadersMiddleware

from teamstudy.api.login_throttle import LoginThrottle
from teamstudy.api.routes import researcher
from teamstudy.main import create_app
from tests.utils import to_trials

TOKEN = "s3cret"
HOURS = 12  # Settings.login_cookie_hours


class FakeClock:
    """A monotonic clock the test moves by hand."""

    def __init__(self) -> None:
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now


def _open_app(settings, catalog, token: str = TOKEN):  # type: ignore[no-untyped-def]
    return create_app(settings.model_copy(update={"researcher_token": token, "pseudonym_key": "k"}), catalog)


@pytest.fixture
def open_app(settings, catalog):  # type: ignore[no-untyped-def]
    return _open_app(settings, catalog)


@pytest.fixture
def open_client(open_app):
    with TestClient(open_app) as c:
        yield c


@pytest.fixture
def clock(open_app, settings) -> FakeClock:
    """The app's login throttle, on a clock the test controls."""
    fake = FakeClock()
    open_app.state.login_throttle = LoginThrottle(settings.login_max_failures, settings.login_window_seconds,
                                                  clock=fake)
    return fake


def _log_in(client: TestClient, token: str = TOKEN, **kwargs):  # type: ignore[no-untyped-def]
    return client.post("/researcher/login", data={"token": token}, follow_redirects=False, **kwargs)


def test_closed_without_a_configured_token(client) -> None:
    assert client.get("/researcher/").status_code == 403
    r = client.get("/api/researcher/studies")
    assert r.status_code == 403 and "RESEARCHER_TOKEN" in r.json()["detail"]
    assert client.get("/api/researcher/export.zip").status_code == 403


def test_nothing_is_reachable_without_logging_in(open_client) -> None:
    assert open_client.get("/api/researcher/studies").status_code == 401
    assert open_client.get("/api/researcher/export.zip").status_code == 401
    r = open_client.get("/researcher/", follow_redirects=False)
    assert r.status_code == 303 and r.headers["location"] == "/researcher/login"
    assert open_client.get("/researcher/export.zip", follow_redirects=False).status_code == 303
    assert open_client.post("/researcher/login", data={"token": "wrong"}).status_code == 401
    bad = open_client.get("/api/researcher/studies", headers={"Authorization": "Bearer wrong"})
    assert bad.status_code == 401


def test_progress_and_download(open_client) -> None:
    created = {}
    for _ in range(2):  # the second entry resumes the first with its resume token
        created = open_client.post("/api/studies/tasc-nav1/sessions", json={
            "worker_id": "W-A1", "resume_token": created.get("resume_token")}).json()
    view = to_trials(open_client, created)
    assert view["status"] == "ready"
    text = json.dumps(view)
    for secret in ("condition", "legibility", "equal", "weights", "W-A1"):
        assert secret not in text  # participants see neither conditions nor other participants
    api = open_client.get("/api/researcher/studies", headers={"Authorization": "Bearer s3cret"}).json()
    nav1 = next(s for s in api if s["id"] == "tasc-nav1")
    assert nav1["sessions"] == 1  # the second entry resumed the first session
    assert sum(c["active"] for c in nav1["cells"]) == 1 and nav1["cells"][0]["target"] == 51
    assert open_client.post("/researcher/login", data={"token": "s3cret"}, follow_redirects=False).status_code == 303
    page = open_client.get("/researcher/")
    assert page.status_code == 200 and "Drive the car together" in page.text and "active sessions" in page.text
    z = open_client.get("/researcher/export.zip?study=tasc-nav1")
    assert z.headers["content-type"] == "application/zip"
    names = set(zipfile.ZipFile(io.BytesIO(z.content)).namelist())
    assert {"participants.csv", "trials.csv", "steps.csv", "predictions.csv", "survey.csv"} <= names
    assert any(n.startswith("configs/") for n in names)
    participants = zipfile.ZipFile(io.BytesIO(z.content)).read("participants.csv").decode()
    assert "W-A1" not in participants  # pseudonymized


# --- the lockout (issue 7, point 4) ----------------------------------------------------------

def test_the_login_locks_an_address_out_after_repeated_failures(open_client, clock, settings) -> None:
    assert settings.login_max_failures == 5 and settings.login_window_seconds == 900
    for attempt in range(1, 6):
        r = _log_in(open_client, "wrong")
        assert r.status_code == 401 and "not right" in r.text
        assert ("locked for 15 minutes" in r.text) == (attempt == 5)  # the fifth says what follows
    r = _log_in(open_client)  # the right token, but from a locked address
    assert r.status_code == 429 and r.headers["retry-after"] == "900"
    assert "Too many wrong tokens from your address" in r.text and "15 minutes" in r.text
    assert "ts_researcher" not in r.headers.get("set-cookie", "")
    clock.now += 899.5
    r = _log_in(open_client)
    assert r.status_code == 429 and r.headers["retry-after"] == "1"
    clock.now += 0.5  # the window has passed: the count starts again from zero
    assert _log_in(open_client).status_code == 303


def test_failures_only_add_up_within_the_window(open_client, clock) -> None:
    for _ in range(4):
        assert _log_in(open_client, "wrong").status_code == 401
    clock.now += 900
    for _ in range(4):
        assert _log_in(open_client, "wrong").status_code == 401
    assert _log_in(open_client).status_code == 303  # never 5 within 900 s
    for _ in range(4):  # and a good login forgets the failures before it
        assert _log_in(open_client, "wrong").status_code == 401
    assert _log_in(open_client).status_code == 303


def test_wrong_bearer_tokens_count_against_the_address_too(open_client, clock) -> None:
    for _ in range(3):
        assert open_client.get("/api/researcher/studies", headers={"Authorization": "Bearer wrong"}).status_code == 401
    for _ in range(2):
        assert _log_in(open_client, "wrong").status_code == 401
    r = open_client.get("/api/researcher/studies", headers={"Authorization": f"Bearer {TOKEN}"})
    assert r.status_code == 429 and r.headers["retry-after"] == "900" and "Too many" in r.json()["detail"]
    assert open_client.get("/api/researcher/export.zip", headers={"Authorization": f"Bearer {TOKEN}"}).status_code == 429
    assert _log_in(open_client).status_code == 429
    clock.now += 900
    assert open_client.get("/api/researcher/studies", headers={"Authorization": f"Bearer {TOKEN}"}).status_code == 200


def test_a_stranger_cannot_lock_out_another_address_nor_escape_by_forging_x_forwarded_for(
    open_app, clock
) -> None:
    """Behind Caddy (10.0.0.2, the only trusted proxy), the address is the one Caddy saw; a client
    that is not the proxy gets nothing from writing X-Forwarded-For itself."""
    app = ProxyHeadersMiddleware(open_app, trusted_hosts="10.0.0.2")
    researcher_ip, stranger_ip = "198.51.100.7", "192.0.2.66"
    with TestClient(app, client=("10.0.0.2", 40000)) as caddy, \
            TestClient(app, client=("203.0.113.9", 50000)) as direct:
        # A stranger through Caddy names the researcher's address; Caddy appends the real one.
        forged = {"X-Forwarded-For": f"{researcher_ip}, {stranger_ip}"}
        for _ in range(5):
            assert _log_in(caddy, "wrong", headers=forged).status_code == 401
        assert _log_in(caddy, headers={"X-Forwarded-For": stranger_ip}).status_code == 429
        # A stranger reaching the app directly forges the header: it is not read.
        for i in range(5):
            assert _log_in(direct, "wrong", headers={"X-Forwarded-For": researcher_ip}).status_code == 401
        for fresh in ("198.51.100.99", "10.0.0.2", researcher_ip):
            r = _log_in(direct, headers={"X-Forwarded-For": fresh})
            assert r.status_code == 429  # a new forged address does not escape the lockout
            r = direct.get("/api/researcher/studies", headers={"X-Forwarded-For": fresh,
                                                               "Authorization": f"Bearer {TOKEN}"})
            assert r.status_code == 429
        # The researcher, through Caddy, over https, is not locked out by either.
        r = _log_in(caddy, headers={"X-Forwarded-For": researcher_ip, "X-Forwarded-Proto": "https"})
        assert r.status_code == 303
        assert "secure" in r.headers["set-cookie"].lower().split("; ")
        r = caddy.get("/api/researcher/studies", headers={"X-Forwarded-For": researcher_ip,
                                                          "Authorization": f"Bearer {TOKEN}"})
        assert r.status_code == 200


# --- non-ASCII tokens ------------------------------------------------------------------------

def test_a_non_ascii_token_is_refused_with_401_in_the_header_the_form_and_the_cookie(open_client) -> None:
    r = open_client.get("/api/researcher/studies", headers={"Authorization": "Bearer tökén".encode()})
    assert r.status_code == 401
    assert _log_in(open_client, "tökén").status_code == 401
    cookie = {"Cookie": "ts_researcher=tökén".encode()}
    assert open_client.get("/api/researcher/studies", headers=cookie).status_code == 401
    r = open_client.get("/researcher/", headers=cookie, follow_redirects=False)
    assert r.status_code == 303 and r.headers["location"] == "/researcher/login"
    # Unicode digits are no issue time either (int() would take them).
    unicode_digits = f"ts_researcher=١٢٣.{'0' * 64}".encode()
    assert open_client.get("/api/researcher/studies", headers={"Cookie": unicode_digits}).status_code == 401


def test_a_non_ascii_researcher_token_works_as_utf8(settings, catalog) -> None:
    token = "tökén-ü"
    with TestClient(_open_app(settings, catalog, token)) as c:
        assert c.get("/api/researcher/studies", headers={"Authorization": f"Bearer {token}".encode()}).status_code == 200
        assert c.get("/api/researcher/studies", headers={"Authorization": "Bearer tokén-ü".encode()}).status_code == 401
        assert _log_in(c, token).status_code == 303
        assert c.get("/researcher/").status_code == 200


# --- the cookie ------------------------------------------------------------------------------

def test_the_cookie_expires_and_is_secure_only_over_https(open_app, settings) -> None:
    assert settings.login_cookie_hours == HOURS
    with TestClient(open_app) as c:
        before = int(time.time())
        set_cookie = _log_in(c).headers["set-cookie"]
        attributes = [a.lower() for a in set_cookie.split("; ")]
        assert f"max-age={HOURS * 3600}" in attributes and "httponly" in attributes
        assert "samesite=strict" in attributes and "path=/" in attributes and "secure" not in attributes
        value = re.match(r"ts_researcher=([^;]*)", set_cookie)[1]
        issued, mac = value.split(".")
        assert before <= int(issued) <= time.time() and re.fullmatch(r"[0-9a-f]{64}", mac)
    with TestClient(open_app, base_url="https://testserver") as c:
        r = _log_in(c)
        assert "secure" in [a.lower() for a in r.headers["set-cookie"].split("; ")]
        assert c.get("/researcher/").status_code == 200


@pytest.mark.parametrize(("age", "accepted"), [
    (0, True), (HOURS * 3600 - 60, True), (HOURS * 3600 + 1, False), (-3600, False),
])
def test_a_cookie_older_than_its_lifetime_is_refused_even_if_the_browser_keeps_it(
    open_client, age: int, accepted: bool
) -> None:
    value = researcher.login_cookie_value(TOKEN, int(time.time()) - age)
    cookie = {"Cookie": f"ts_researcher={value}"}
    assert open_client.get("/api/researcher/studies", headers=cookie).status_code == (200 if accepted else 401)
    page = open_client.get("/researcher/", headers=cookie, follow_redirects=False)
    assert page.status_code == (200 if accepted else 303)


def test_a_cookie_cannot_be_moved_in_time_nor_reused_in_its_old_form(open_client) -> None:
    _, mac = researcher.login_cookie_value(TOKEN, int(time.time()) - HOURS * 3600 - 10).split(".")
    renewed = f"{int(time.time())}.{mac}"  # a stolen expired cookie with a new issue time
    assert open_client.get("/api/researcher/studies", headers={"Cookie": f"ts_researcher={renewed}"}).status_code == 401
    legacy = hmac.new(TOKEN.encode(), b"teamstudy-researcher", hashlib.sha256).hexdigest()  # before issue 7
    assert open_client.get("/api/researcher/studies", headers={"Cookie": f"ts_researcher={legacy}"}).status_code == 401


def test_changing_the_token_revokes_every_cookie(settings, catalog) -> None:
    with TestClient(_open_app(settings, catalog)) as old:
        assert _log_in(old).status_code == 303
        cookie = {"Cookie": f"ts_researcher={old.cookies['ts_researcher']}"}
        assert old.get("/api/researcher/studies", headers=cookie).status_code == 200
    with TestClient(_open_app(settings, catalog, "n3w-token")) as new:
        assert new.get("/api/researcher/studies", headers=cookie).status_code == 401
        assert new.get("/researcher/", headers=cookie, follow_redirects=False).status_code == 303


# --- logout ----------------------------------------------------------------------------------

def test_logging_out_forgets_the_cookie_and_get_does_not_log_out(open_client) -> None:
    assert _log_in(open_client).status_code == 303
    page = open_client.get("/researcher/")
    assert page.status_code == 200 and '<form method="post" action="/researcher/logout"' in page.text
    assert open_client.get("/researcher/logout", follow_redirects=False).status_code == 405
    assert open_client.get("/researcher/").status_code == 200  # still logged in
    r = open_client.post("/researcher/logout", follow_redirects=False)
    assert r.status_code == 303 and r.headers["location"] == "/researcher/login?logged_out=1"
    assert "You are logged out." in open_client.get(r.headers["location"]).text
    attributes = [a.lower() for a in r.headers["set-cookie"].split("; ")]
    assert attributes[0] == 'ts_researcher=""' and "max-age=0" in attributes
    assert "ts_researcher" not in open_client.cookies
    r = open_client.get("/researcher/", follow_redirects=False)
    assert r.status_code == 303 and r.headers["location"] == "/researcher/login"


def test_an_ipv6_client_cannot_rotate_through_its_64() -> None:
    from types import SimpleNamespace

    from teamstudy.api.routes.researcher import _address

    def addr(host: str) -> str:
        return _address(SimpleNamespace(client=SimpleNamespace(host=host)))  # type: ignore[arg-type]

    assert addr("2001:db8:1:2::1") == addr("2001:db8:1:2:ffff::9") == "2001:db8:1:2::/64"
    assert addr("2001:db8:1:3::1") != addr("2001:db8:1:2::1")
    assert addr("::ffff:10.0.0.7") == addr("10.0.0.7") == "10.0.0.7"
    assert addr("testclient") == "testclient"
