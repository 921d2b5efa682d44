"""`teamstudy serve` trusts no X-Forwarded-For unless told to (issue 7, point 4): a client of a
server reached directly cannot name the address its failed logins are counted against."""

from __future__ import annotations

import sys

import httpx

from tests.conftest import free_port, start_server, stop_server


def test_a_direct_server_ignores_forged_forwarded_for(tmp_path, cache_dir) -> None:
    port = free_port()
    env = {"DATABASE_URL": f"sqlite:///{tmp_path / 'p.db'}", "PORT": str(port), "CACHE_DIR": str(cache_dir),
           "RESEARCHER_TOKEN": "right-token", "LOGIN_MAX_FAILURES": "3"}
    proc = start_server([sys.executable, "-m", "teamstudy.cli", "serve", "--log-level", "warning"], env, port)
    try:
        with httpx.Client(base_url=f"http://127.0.0.1:{port}") as c:
            codes = [c.post("/researcher/login", data={"token": "wrong"},
                            headers={"X-Forwarded-For": f"10.1.1.{i}"}).status_code for i in range(4)]
            assert codes == [401, 401, 401, 429]  # every forged address counted as this one
            right = c.post("/researcher/login", data={"token": "right-token"},
                           headers={"X-Forwarded-For": "10.9.9.9"}, follow_redirects=False)
            assert right.status_code == 429
    finally:
        stop_server(proc)
