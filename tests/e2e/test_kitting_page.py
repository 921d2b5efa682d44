"""The kitting page (Tercio's study) against a stand-in server that speaks the kitting-v1 contract
(/work/briefs/kitting-contract.md): the page's own behaviour, each checked on the page's state and
on the events the stand-in received (never on a duration).

The stand-in (``Contract``) serves the real template (rendered with Jinja2), the real static files
and a small model of the contract's session view: the allocation rules (manual: all 16 subtasks, the
co-leader fetches only; semi: the participant's own), the manipulations' order (walk first, carry
last), Done refused until every manipulation is done, and a clock that moves one second per poll.
Playwright's routing serves it, so no app server is needed.

- manual: 16 rows, the co-leader offered for the 8 fetches only, every agent's expected time, the
  count of what is left; Send only when nothing is; the assignment sent is the one clicked;
- a server's refusal (422) is shown under Send, in the server's words;
- semi: ticking three subtasks sends exactly those, each to the subject;
- autonomous: no allocation screen, the page says the co-leader is scheduling;
- a fetch by mouse: drag the avatar onto the station, tick the parts, drag the kit onto the build
  station; Done enabled only then; the events in the contract's order;
- a build by keyboard (Tab, Enter) and a build by finger (touch drags) on a phone;
- a reload mid-fetch redraws the parts already ticked;
- screenshots at 1366x768, 1280x800 and 390x844, with no sideways scroll.
"""

from __future__ import annotations

import json
import re
import time
from pathlib import Path
from typing import Any

import jinja2
import pytest
from playwright.sync_api import Browser, Page, Route, expect

from teamstudy.core.settings import REPO_ROOT
from tests.e2e.participant import until
from tests.e2e.screen import inside_viewport, scrolls_sideways

BASE = "http://kitting.test"
SID = "s-kitting"
FRONTEND = REPO_ROOT / "frontend"
STEP = "document.body.dataset.kitStep"
SHOTS = REPO_ROOT / "exports" / "screens" / "kitting"

COLORS = ["#e03131", "#1971c2", "#2f9e44", "#f08c00"]
PART_LABELS = ["2x4 red brick", "2x2 blue brick", "1x6 green plate", "round yellow tile"]
SHAPES = ["brick", "brick", "plate", "round"]
AGENTS = ["subject", "co-leader", "assistant"]


def task_view() -> dict[str, Any]:
    """A floor plan of the contract's shape: 8 kits of 3 parts and 3 pieces."""
    kits = []
    for i in range(1, 9):
        parts = [{"name": f"p{j + 1}", "label": PART_LABELS[(i + j) % 4], "color": COLORS[(i + j) % 4],
                  "shape": SHAPES[(i + j) % 4]} for j in range(3)]
        pieces = [{"name": n, "label": f"{PART_LABELS[(i + j) % 4]} ({n})", "color": COLORS[(i + j) % 4],
                   "shape": SHAPES[(i + j) % 4], "x": 0.2 + 0.3 * j, "y": 0.3 + 0.2 * (j % 2)}
                  for j, n in enumerate("abc")]
        kits.append({"name": f"k{i}", "label": f"Kit {i}", "station": "inspect_1" if i <= 4 else "inspect_2",
                     "parts": parts, "pieces": pieces})
    view = {
        "time_scale": 0.15,
        "stations": [
            {"name": "inspect_1", "label": "Inspection station 1", "kind": "fetch", "kits": ["k1", "k2", "k3", "k4"], "x": 0.15, "y": 0.2},
            {"name": "inspect_2", "label": "Inspection station 2", "kind": "fetch", "kits": ["k5", "k6", "k7", "k8"], "x": 0.85, "y": 0.2},
            {"name": "build_subject", "label": "Your build station", "kind": "build", "builder": "subject", "x": 0.3, "y": 0.8},
            {"name": "build_assistant", "label": "Assistant's build station", "kind": "build", "builder": "assistant", "x": 0.7, "y": 0.8},
        ],
        "kits": kits,
        "agents": [{"name": "subject", "label": "You"}, {"name": "co-leader", "label": "Robot co-leader"},
                   {"name": "assistant", "label": "Assistant"}],
    }
    view["manipulations"] = {k["name"]: {"fetch": ["walk", *[f"check:{p['name']}" for p in k["parts"]], "carry"],
                                         "build": [f"place:{p['name']}" for p in k["pieces"]]} for k in kits}
    return view


def manipulations(task: dict[str, Any], subtask: str) -> list[str]:
    kit = next(k for k in task["kits"] if k["name"] == subtask.split(".")[0])
    if subtask.endswith(".fetch"):
        return ["walk", *[f"check:{p['name']}" for p in kit["parts"]], "carry"]
    return [f"place:{p['name']}" for p in kit["pieces"]]


class Refused(Exception):
    def __init__(self, status: int, detail: str) -> None:
        super().__init__(detail)
        self.status, self.detail = status, detail


class Contract:
    """The kitting-v1 session view, one trial of ``authority``, on a clock of one second a poll."""

    def __init__(self, authority: str, refuse_allocation: str | None = None) -> None:
        self.task = task_view()
        self.authority = authority
        self.refuse_allocation = refuse_allocation
        self.status = "ready"
        self.phase = "allocate" if authority in ("manual", "semi") else "dispatch"
        self.now_ms = 0
        self.step_index = 0
        self.events: list[dict[str, Any]] = []
        self.subtasks: list[dict[str, Any]] = []
        self.done: list[str] = []
        self.allocation: dict[str, str] | None = None
        self.subject_at = "build_subject"
        if self.phase == "dispatch":
            self.allocate(self.default_allocation(), "co-leader")

    def names(self) -> list[str]:
        return [f"{k['name']}.{kind}" for k in self.task["kits"] for kind in ("fetch", "build")]

    def expected_s(self) -> dict[str, dict[str, float]]:
        out = {}
        for n in self.names():
            i = int(n[1])
            times = {"subject": 9.8 + i / 10, "assistant": 9.0 + i / 10}
            if n.endswith(".fetch"):
                times["co-leader"] = 18.0
            out[n] = times
        return out

    def default_allocation(self) -> dict[str, str]:
        mine = {"k1.fetch", "k1.build", "k2.build"}
        return {n: "subject" if n in mine else "co-leader" if n.endswith(".fetch") else "assistant" for n in self.names()}

    def allocate(self, assignment: dict[str, str], by: str) -> None:
        self.allocation = assignment
        self.chosen_by = {n: by for n in assignment}
        free = {a: 0 for a in AGENTS}
        self.subtasks = []
        for n in self.names():
            agent = assignment[n]
            begin = free[agent]
            free[agent] = begin + 3000
            kit = n.split(".")[0]
            station = next(k["station"] for k in self.task["kits"] if k["name"] == kit) if n.endswith(".fetch") \
                else "build_subject" if agent == "subject" else "build_assistant"
            self.subtasks.append({"subtask": n, "kit": kit, "kind": n.split(".")[1], "agent": agent, "station": station,
                                  "status": "waiting", "scheduled_begin_ms": begin, "scheduled_end_ms": begin + 3000,
                                  "begin_ms": None, "end_ms": None})
        self.phase = "dispatch"

    def by_name(self, n: str) -> dict[str, Any]:
        return next(s for s in self.subtasks if s["subtask"] == n)

    def advance(self) -> None:
        if self.phase != "dispatch":
            return
        busy = any(s["agent"] == "subject" and s["status"] in ("due", "running") for s in self.subtasks)
        for s in self.subtasks:
            if s["agent"] != "subject":
                s["status"] = "done" if self.now_ms >= s["scheduled_end_ms"] else "running" if self.now_ms >= s["scheduled_begin_ms"] else "waiting"
            elif s["status"] == "waiting" and not busy and self.now_ms >= s["scheduled_begin_ms"]:
                fetched = s["kind"] == "fetch" or self.by_name(f"{s['kit']}.fetch")["status"] == "done"
                if fetched:
                    s["status"] = "due"
                    busy = True
        if all(s["status"] == "done" for s in self.subtasks):
            self.phase = "over"

    def mine(self) -> dict[str, Any]:
        # As the backend: current is the subtask under way; one due to begin is only in the subtasks.
        current = next((s["subtask"] for s in self.subtasks if s["agent"] == "subject" and s["status"] == "running"), None)
        later = [s for s in self.subtasks if s["agent"] == "subject" and s["status"] == "waiting"]
        return {"current": current, "done": list(self.done), "next": later[0]["subtask"] if later else None,
                "next_due_ms": later[0]["scheduled_begin_ms"] if later else None}

    def view(self) -> dict[str, Any]:
        mine = self.mine() if self.phase == "dispatch" else {"current": None, "done": [], "next": None, "next_due_ms": None}
        running = {s["agent"]: s for s in self.subtasks if s["status"] == "running"}
        positions = {"subject": self.subject_at,
                     "co-leader": running["co-leader"]["station"] if "co-leader" in running else "inspect_1",
                     "assistant": running["assistant"]["station"] if "assistant" in running else "build_assistant"}
        cur = mine["current"] or next((s["subtask"] for s in self.subtasks if s["agent"] == "subject" and s["status"] == "due"), None)
        message = ""
        if cur:
            kit = cur.split(".")[0].replace("k", "Kit ")
            message = f"Please {cur.split('.')[1]} {kit} now."
        trial = {"index": 0, "number": 1, "label": "Trial 1 of 1", "practice": False,
                 "status": "active" if self.status == "playing" else "pending", "goal": None,
                 "step_index": self.step_index, "phase": self.phase, "authority": self.authority, "now_ms": self.now_ms,
                 "next_due_ms": self.now_ms + 1000 if self.phase == "dispatch" else None,
                 "expected_s": self.expected_s(), "allocation": self.allocation,
                 "chosen_by": getattr(self, "chosen_by", None), "subtasks": self.subtasks, "mine": mine,
                 "positions": positions, "message": message}
        return {"session_id": SID, "study_id": "tercio-authority", "trial_count": 1, "task": self.task,
                "previous_trial": None, "page": {"index": 2, "kind": "trials", "count": 5},
                "teammate": {"name": "Robot co-leader", "color": "#7048e8"}, "status": self.status, "trial": trial}

    # -- events -------------------------------------------------------------------------------
    def event(self, body: dict[str, Any]) -> dict[str, Any]:
        self.events.append(body)
        if body.get("step_index") != self.step_index:
            raise Refused(409, "This page is out of date.")
        kind = body["type"]
        if kind == "allocate":
            self.on_allocate(body["assignment"])
        elif kind == "begin_subtask":
            s = self.by_name(body["subtask"])
            if s["agent"] != "subject" or s["status"] != "due":
                raise Refused(409, "That subtask is not yours to begin now.")
            s.update(status="running", begin_ms=self.now_ms)
            self.done = []
        elif kind == "manipulate":
            self.on_manipulate(body["subtask"], body["what"])
            return self.view()  # a manipulation does not move the step index
        elif kind == "end_subtask":
            s = self.by_name(body["subtask"])
            if s["status"] != "running" or set(self.done) != set(manipulations(self.task, s["subtask"])):
                raise Refused(409, "Finish every step of this subtask first.")
            s.update(status="done", end_ms=self.now_ms)
            self.done = []
        self.step_index += 1
        self.advance()
        return self.view()

    def on_allocate(self, assignment: dict[str, str]) -> None:
        if self.phase != "allocate":
            raise Refused(409, "The subtasks are already allocated.")
        if self.refuse_allocation:
            raise Refused(422, self.refuse_allocation)
        if self.authority == "manual":
            if set(assignment) != set(self.names()):
                raise Refused(422, "Every one of the 16 subtasks needs a worker.")
            if any(a == "co-leader" and n.endswith(".build") for n, a in assignment.items()):
                raise Refused(422, "The co-leader only fetches kits.")
            self.allocate(assignment, "participant")
        else:
            if any(a != "subject" for a in assignment.values()):
                raise Refused(422, "Choose only your own subtasks.")
            full = self.default_allocation()
            full.update({n: ("co-leader" if n.endswith(".fetch") else "assistant") for n in full if full[n] == "subject"})
            full.update(assignment)
            self.allocate(full, "co-leader")

    def on_manipulate(self, subtask: str, what: str) -> None:
        s = self.by_name(subtask)
        order = manipulations(self.task, subtask)
        if s["status"] != "running" or what not in order:
            raise Refused(409, "That is not a step of your subtask.")
        if what in self.done:
            raise Refused(409, "Already done.")
        if subtask.endswith(".fetch"):
            if what != "walk" and "walk" not in self.done:
                raise Refused(409, "Walk to the station first.")
            if what == "carry" and len(self.done) != len(order) - 1:
                raise Refused(409, "Check every part first.")
        self.done.append(what)
        if what == "walk":
            self.subject_at = next(k["station"] for k in self.task["kits"] if k["name"] == s["kit"])
        if what == "carry":
            self.subject_at = "build_subject"

    # -- the routes -----------------------------------------------------------------------------
    def serve(self, route: Route) -> None:
        url = route.request.url[len(BASE):].split("?")[0]
        method = route.request.method
        if url.startswith("/static/"):
            path = FRONTEND / url.lstrip("/")
            kind = "text/javascript" if path.suffix == ".js" else "text/css"
            route.fulfill(status=200, body=path.read_text(), content_type=kind)
            return
        if url == f"/play/{SID}":
            route.fulfill(status=200, body=page_html(), content_type="text/html")
            return
        try:
            if method == "GET" and url == f"/api/sessions/{SID}":
                self.now_ms += 1000
                self.advance()
                body = self.view()
            elif method == "POST" and url == f"/api/sessions/{SID}/trials/0/start":
                self.status = "playing"
                self.advance()
                body = self.view()
            elif method == "POST" and url == f"/api/sessions/{SID}/events":
                body = self.event(json.loads(route.request.post_data or "{}"))
            else:
                route.fulfill(status=404, body="{}", content_type="application/json")
                return
        except Refused as refusal:
            route.fulfill(status=refusal.status, content_type="application/json",
                          body=json.dumps({"detail": refusal.detail, "state": self.view()}))
            return
        route.fulfill(status=200, body=json.dumps(body), content_type="application/json")

    def sent(self, kind: str) -> list[dict[str, Any]]:
        return [e for e in self.events if e["type"] == kind]


def page_html() -> str:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(FRONTEND / "templates")), autoescape=True)
    return env.get_template("play_kitting.html").render(
        title="Kitting with a co-leader", session_id=SID,
        instructions=["Fetch and build the kits the co-leader gives you."])


def open_page(page: Page, contract: Contract, size: dict[str, int] | None = None) -> None:
    page.route(f"{BASE}/**", contract.serve)
    page.set_viewport_size(size or {"width": 1366, "height": 768})
    page.goto(f"{BASE}/play/{SID}")
    until(page, "document.body.dataset.phase === 'ready'")
    expect(page.locator("#overlay-button")).to_have_text("Start round 1 of 1")
    page.click("#overlay-button")
    until(page, f"{STEP} !== undefined")


def shoot(page: Page, name: str) -> Path:
    SHOTS.mkdir(parents=True, exist_ok=True)
    path = SHOTS / f"{name}.png"
    page.screenshot(path=str(path), full_page=True)
    return path


def drag(page: Page, source: str, target: str) -> None:
    a = page.locator(source).bounding_box()
    b = page.locator(target).bounding_box()
    assert a is not None and b is not None
    page.mouse.move(a["x"] + a["width"] / 2, a["y"] + a["height"] / 2)
    page.mouse.down()
    page.mouse.move(b["x"] + b["width"] / 2, b["y"] + b["height"] / 2, steps=8)
    page.mouse.up()


class Finger:
    """Touches through Chrome's touch events (as the assembly page's test drags), each stamped with
    a person's pace: moves 16 ms apart, a finger at rest on the target before it lifts, a tap held
    for 80 ms and begun 300 ms after the touch before it. The stamps are the events' own
    timestamps, nothing waits on them; without them Chrome takes a lift while moving as a fling
    and swallows the next tap (to stop it), which no person's hand does."""

    def __init__(self, page: Page) -> None:
        self.page = page
        self.cdp = page.context.new_cdp_session(page)
        self.t = 0.0

    def _send(self, kind: str, points: list[dict[str, float]], after: float) -> None:
        self.t = max(time.time(), self.t + after)
        self.cdp.send("Input.dispatchTouchEvent", {"type": kind, "touchPoints": points, "timestamp": self.t})

    def _centre(self, selector: str) -> dict[str, float]:
        box = self.page.locator(selector).bounding_box()
        assert box is not None
        return {"x": box["x"] + box["width"] / 2, "y": box["y"] + box["height"] / 2}

    def drag(self, source: str, target: str, steps: int = 10) -> None:
        a, b = self._centre(source), self._centre(target)
        self._send("touchStart", [a], 0.3)
        for i in range(1, steps + 1):
            f = i / steps
            self._send("touchMove", [{"x": a["x"] + (b["x"] - a["x"]) * f, "y": a["y"] + (b["y"] - a["y"]) * f}], 0.016)
        for _ in range(4):
            self._send("touchMove", [b], 0.05)
        self._send("touchEnd", [], 0.05)

    def tap(self, selector: str) -> None:
        """A tap: a touch that starts and ends at the element's centre."""
        self.page.locator(selector).scroll_into_view_if_needed()
        point = self._centre(selector)
        self._send("touchStart", [point], 0.3)
        self._send("touchEnd", [], 0.08)


def settled(page: Page) -> None:
    until(page, "document.body.dataset.phase !== 'busy'")


# ---- the allocation screen -----------------------------------------------------------------------

def test_manual_allocation_offers_every_agent_and_sends_what_was_chosen(page: Page) -> None:
    contract = Contract("manual")
    open_page(page, contract)
    until(page, f"{STEP} === 'allocate'")
    rows = page.locator("#allocation tbody tr")
    expect(rows).to_have_count(16)
    # The co-leader column holds a choice on the 8 fetch rows only; the others on all 16.
    assert page.locator("input[data-agent='co-leader']").count() == 8
    assert page.locator("input[data-agent='subject']").count() == 16
    assert page.locator("input[data-agent='assistant']").count() == 16
    assert page.locator("tr[data-subtask='k1.build'] input[data-agent='co-leader']").count() == 0
    # Every agent's expected time, as the server gives it (k3.fetch: 10.1, 18.0, 9.3 s).
    expect(page.locator("tr[data-subtask='k3.fetch'] td")).to_have_text(["10.1 s", "18.0 s", "9.3 s"])
    expect(page.locator("#alloc-count")).to_have_text("16 of 16 subtasks left to assign.")
    expect(page.locator("#alloc-send")).to_be_disabled()
    expect(page.locator("#alloc-explain")).to_contain_text("the co-leader can only fetch")
    shoot(page, "manual-allocation-1366x768")
    chosen = {}
    for n in contract.names():
        agent = "subject" if n in ("k1.fetch", "k1.build") else "co-leader" if n.endswith(".fetch") else "assistant"
        page.check(f"tr[data-subtask='{n}'] input[data-agent='{agent}']")
        chosen[n] = agent
        if len(chosen) == 15:
            expect(page.locator("#alloc-count")).to_have_text("1 of 16 subtasks left to assign.")
            expect(page.locator("#alloc-send")).to_be_disabled()
    expect(page.locator("#alloc-count")).to_have_text("All 16 subtasks are assigned.")
    page.click("#alloc-send")
    until(page, f"{STEP} !== 'allocate'")
    assert contract.sent("allocate") == [{"type": "allocate", "step_index": 0, "assignment": chosen}]
    expect(page.locator("#allocation")).to_be_hidden()
    expect(page.locator("#authority")).to_have_text("You allocated the subtasks; the co-leader schedules them.")


def test_a_refused_allocation_is_shown_in_the_servers_words(page: Page) -> None:
    contract = Contract("semi", refuse_allocation="The deadline of Kit 4 cannot be met with this choice.")
    open_page(page, contract)
    until(page, f"{STEP} === 'allocate'")
    page.check("tr[data-subtask='k4.build'] input")
    page.click("#alloc-send")
    expect(page.locator("#alloc-error")).to_have_text("The deadline of Kit 4 cannot be met with this choice.")
    until(page, f"{STEP} === 'allocate'")  # the screen stays, with the participant's tick
    expect(page.locator("tr[data-subtask='k4.build'] input")).to_be_checked()


def test_semi_sends_only_the_participants_own_subtasks(page: Page) -> None:
    contract = Contract("semi")
    open_page(page, contract)
    until(page, f"{STEP} === 'allocate'")
    expect(page.locator("#allocation tbody tr")).to_have_count(16)
    expect(page.locator("tr[data-subtask='k2.build'] td").nth(1)).to_have_text("10.0 s")  # 9.8 + 0.2
    expect(page.locator("#alloc-count")).to_have_text("You take 0 of 16 subtasks; the co-leader allocates the other 16.")
    for n in ("k1.fetch", "k1.build", "k6.build"):
        page.check(f"tr[data-subtask='{n}'] input")
    expect(page.locator("#alloc-count")).to_have_text("You take 3 of 16 subtasks; the co-leader allocates the other 13.")
    page.click("#alloc-send")
    until(page, f"{STEP} !== 'allocate'")
    assert contract.sent("allocate")[0]["assignment"] == {"k1.fetch": "subject", "k1.build": "subject", "k6.build": "subject"}


def test_autonomous_has_no_allocation_screen(page: Page) -> None:
    contract = Contract("autonomous")
    open_page(page, contract)
    until(page, f"{STEP} === 'begin'")
    expect(page.locator("#allocation")).to_be_hidden()
    expect(page.locator("#authority")).to_have_text("The co-leader is scheduling: it allocated every subtask.")
    assert contract.sent("allocate") == []


# ---- the participant's subtasks ------------------------------------------------------------------

def test_a_fetch_by_mouse_then_a_build_by_keyboard(page: Page) -> None:
    contract = Contract("autonomous")
    open_page(page, contract)
    until(page, f"{STEP} === 'begin'")
    expect(page.locator("#speech")).to_have_text("Robot co-leader: Please fetch Kit 1 now.")
    expect(page.locator("#turn")).to_have_text("Now: fetch Kit 1. Press Begin.")
    expect(page.locator("#my-tasks li")).to_have_count(3)
    # The team's: the 2 under way, the next 4, and "7 more later" (13 subtasks).
    expect(page.locator("#team-tasks li")).to_have_count(7)
    expect(page.locator("#team-tasks li").last).to_have_text("7 more later")
    shoot(page, "fetch-due-1366x768")
    page.click("#begin")
    until(page, f"{STEP} === 'work'")
    expect(page.locator("#done")).to_be_disabled()
    expect(page.locator("input[data-what='check:p1']")).to_be_disabled()  # walk first
    drag(page, ".avatar.subject", ".station[data-station='inspect_1']")
    until(page, "document.querySelector(\"input[data-what='check:p1']\").disabled === false")
    expect(page.locator(".avatar.subject")).to_have_attribute("aria-label", "You: at Inspection station 1")
    expect(page.locator("button[data-what='carry']")).to_be_disabled()
    for p in ("p2", "p1", "p3"):  # any order
        page.check(f"input[data-what='check:{p}']")
    settled(page)
    expect(page.locator("#done")).to_be_disabled()
    shoot(page, "fetch-checked-1366x768")
    drag(page, "button[data-what='carry']", ".station[data-station='build_subject']")
    until(page, "document.querySelector('#done').disabled === false")
    page.click("#done")
    until(page, f"{STEP} === 'begin'")  # Kit 1's build is due next
    kinds = [(e["type"], e.get("what")) for e in contract.events]
    assert kinds == [("begin_subtask", None), ("manipulate", "walk"), ("manipulate", "check:p2"),
                     ("manipulate", "check:p1"), ("manipulate", "check:p3"), ("manipulate", "carry"),
                     ("end_subtask", None)]
    assert all(e["subtask"] == "k1.fetch" for e in contract.events)
    assert contract.by_name("k1.fetch")["status"] == "done"
    # The build, by keyboard: Tab to Begin, Enter; Tab to each piece, Enter; Done.
    expect(page.locator("#work-title")).to_have_text("Build Kit 1")
    page.focus("#begin")
    page.keyboard.press("Enter")
    until(page, f"{STEP} === 'work'")
    shoot(page, "build-1366x768")
    for name in "abc":
        page.focus(f"button[data-what='place:{name}']")
        page.keyboard.press("Enter")
        settled(page)
    until(page, "document.querySelector('#done').disabled === false")
    expect(page.locator(".slot.filled")).to_have_count(3)
    page.focus("#done")
    page.keyboard.press("Enter")
    until(page, "document.body.dataset.phase !== 'busy'")
    assert contract.by_name("k1.build")["status"] == "done"
    assert [e.get("what") for e in contract.sent("manipulate")][-3:] == ["place:a", "place:b", "place:c"]


def test_a_reload_mid_fetch_redraws_the_parts_ticked(page: Page) -> None:
    contract = Contract("autonomous")
    open_page(page, contract)
    until(page, f"{STEP} === 'begin'")
    page.click("#begin")
    until(page, f"{STEP} === 'work'")
    page.click("button[data-what='walk']")
    until(page, "document.querySelector(\"input[data-what='check:p1']\").disabled === false")
    page.check("input[data-what='check:p3']")
    settled(page)
    page.reload()
    until(page, f"{STEP} === 'work'")
    expect(page.locator("input[data-what='check:p3']")).to_be_checked()
    expect(page.locator("input[data-what='check:p1']")).not_to_be_checked()
    expect(page.locator("li.step.done button[data-what='walk']")).to_have_count(1)
    expect(page.locator("#turn")).to_have_text("Now: tick the parts of Kit 1 against the list (2 left).")


@pytest.mark.parametrize("size", [{"width": 390, "height": 844}])
def test_a_fetch_and_a_build_by_finger_on_a_phone(browser: Browser, size: dict[str, int]) -> None:
    context = browser.new_context(viewport=size, has_touch=True, is_mobile=True, bypass_csp=True)
    page = context.new_page()
    contract = Contract("autonomous")
    open_page(page, contract, size)
    until(page, f"{STEP} === 'begin'")
    assert not scrolls_sideways(page)
    shoot(page, "fetch-due-390x844")
    page.tap("#begin")
    until(page, f"{STEP} === 'work'")
    finger = Finger(page)
    page.locator(".floor-plan").scroll_into_view_if_needed()
    finger.drag(".avatar.subject", ".station[data-station='inspect_1']")
    until(page, "document.querySelector(\"input[data-what='check:p1']\").disabled === false")
    for p in ("p1", "p2", "p3"):
        finger.tap(f"input[data-what='check:{p}']")
        settled(page)
    # The kit carried by a drag onto the build station on the floor, above the panel on a phone.
    page.evaluate("window.scrollBy(0, document.querySelector(\".station[data-station='build_subject']\").getBoundingClientRect().top - 10)")
    assert inside_viewport(page, ".station[data-station='build_subject']") and inside_viewport(page, "button[data-what='carry']")
    finger.drag("button[data-what='carry']", ".station[data-station='build_subject']")
    until(page, "document.querySelector('#done').disabled === false")
    shoot(page, "fetch-checked-390x844")
    finger.tap("#done")
    until(page, f"{STEP} === 'begin'")
    finger.tap("#begin")
    until(page, f"{STEP} === 'work'")
    for name in "abc":
        finger.drag(f"button[data-what='place:{name}']", f".slot[data-piece='{name}']")
        settled(page)
    until(page, "document.querySelector('#done').disabled === false")
    assert not scrolls_sideways(page)
    shoot(page, "build-390x844")
    assert [e.get("what") for e in contract.sent("manipulate")] == [
        "walk", "check:p1", "check:p2", "check:p3", "carry", "place:a", "place:b", "place:c"]
    context.close()


@pytest.mark.parametrize("size", [{"width": 1280, "height": 800}, {"width": 390, "height": 844}])
def test_the_allocation_screen_fits(page: Page, size: dict[str, int]) -> None:
    contract = Contract("manual")
    open_page(page, contract, size)
    until(page, f"{STEP} === 'allocate'")
    assert not scrolls_sideways(page)
    shoot(page, f"manual-allocation-{size['width']}x{size['height']}")
    label = re.sub(r"\s+", " ", page.locator("#alloc-explain").inner_text())
    assert "16 subtasks" in label
