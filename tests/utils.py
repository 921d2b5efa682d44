"""Helpers that walk a session through its form pages, as a participant's browser would."""

from __future__ import annotations

FORM_ANSWERS = {"consent": {"agree": "yes"}, "instructions": {}}


def to_trials(client, view: dict) -> dict:
    """Submit consent and instructions until the session shows its next trial."""
    sid = view["session_id"]
    while view["status"] == "page" and view["page"]["kind"] in FORM_ANSWERS:
        r = client.post(f"/api/sessions/{sid}/pages/{view['page']['index']}",
                        json={"answers": FORM_ANSWERS[view["page"]["kind"]]})
        assert r.status_code == 200, r.text
        view = r.json()
    return view
