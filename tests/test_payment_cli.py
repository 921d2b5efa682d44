"""``teamstudy mturk`` and ``teamstudy prolific`` on the command line: dry runs that contact
nothing, one-line errors (credentials, network, arguments, database), and a Prolific review and
bonus end to end against httpx.MockTransport."""

from __future__ import annotations

from pathlib import Path

import httpx
import pytest
import yaml

from teamstudy import payment_commands
from teamstudy.cli import main
from teamstudy.core.settings import REPO_ROOT, get_settings
from tests.test_cli import AWS_VARIABLES, NO_AWS, one_line, run
from tests.unit.test_prolific import API, PSTUDY, FakeProlific, submission


@pytest.fixture
def migrated(tmp_path: Path) -> dict[str, str]:
    env = {"DATABASE_URL": f"sqlite:///{tmp_path / 'pay.db'}"}
    assert run("migrate", env=env).returncode == 0
    return env


def test_create_hit_dry_run_prints_the_request_without_credentials() -> None:
    out = run("mturk", "create-hit", "tasc-nav1", "--dry-run", "--reward", "1.50", "--assignments", "3",
              "--base-url", "https://study.example.org", env=NO_AWS, unset=AWS_VARIABLES)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("teamstudy: dry run, MTurk not contacted; CreateHIT (production) would send:")
    assert '"Reward": "1.50"' in out.stdout and '"IntegerValues": [\n        85\n      ]' in out.stdout


@pytest.mark.parametrize("command", ["list", "review", "bonus"])
def test_every_mturk_command_says_in_one_line_there_are_no_credentials(command: str, migrated, tmp_path) -> None:
    # The shipped study has no bonus rule, which bonus says before it looks for credentials.
    study = bonus_study(tmp_path, bonus={"measure": "reward", "per_unit": "0.01", "cap": "1"})
    out = run("mturk", command, study, "--hit", "HIT1", env={**NO_AWS, **migrated}, unset=AWS_VARIABLES)
    assert one_line(out).startswith("teamstudy: no AWS credentials: set AWS_ACCESS_KEY_ID and AWS_SECRET_ACCESS_KEY")


def test_an_unreachable_mturk_is_one_line(migrated) -> None:
    env = {**NO_AWS, **migrated, "AWS_ACCESS_KEY_ID": "x", "AWS_SECRET_ACCESS_KEY": "y",
           "AWS_ENDPOINT_URL_MTURK": "http://127.0.0.1:9", "AWS_MAX_ATTEMPTS": "1"}
    out = run("mturk", "list", "tasc-nav1", "--hit", "HIT1", env=env)
    assert one_line(out) == ('teamstudy: the request to MTurk failed: Could not connect to the endpoint '
                             'URL: "http://127.0.0.1:9/"')


def test_prolific_without_a_token_or_network_is_one_line(migrated) -> None:
    out = run("prolific", "list", "tasc-nav1", "--prolific-study", PSTUDY, env=migrated, unset=("PROLIFIC_TOKEN",))
    assert one_line(out).startswith("teamstudy: no Prolific token: set PROLIFIC_TOKEN")
    out = run("prolific", "review", "tasc-nav1", "--prolific-study", PSTUDY,
              env={**migrated, "PROLIFIC_TOKEN": "t", "PROLIFIC_API_URL": "http://127.0.0.1:9"})
    assert one_line(out).startswith("teamstudy: the request to Prolific failed (the submissions of "
                                    f"{PSTUDY}): ")


@pytest.mark.parametrize(("args", "line"), [
    (["mturk", "create-hit", "tasc-nav1", "--reward", "1.50", "--assignments", "0"],
     "teamstudy: --assignments must be a whole number from 1 (got '0')"),
    (["mturk", "bonus", "tasc-nav1", "--hit"], "teamstudy: argument --hit: expected one argument"),
    (["prolific", "bonus"], "teamstudy: the following arguments are required: study"),
    (["mturk", "list", "nostudy"], "teamstudy: no study 'nostudy' (looked for studies/nostudy.yaml)"),
])
def test_bad_arguments_are_one_line(args: list[str], line: str) -> None:
    assert one_line(run(*args, env=NO_AWS, unset=AWS_VARIABLES)) == line


def test_an_unmigrated_database_is_one_line(tmp_path: Path) -> None:
    out = run("mturk", "review", "tasc-nav1", "--dry-run", env={"DATABASE_URL": f"sqlite:///{tmp_path / 'new.db'}"})
    assert one_line(out) == "teamstudy: the database is not at the newest schema: run `teamstudy migrate` first"


# --- in process, beside a server's sessions ----------------------------------------------------


@pytest.fixture
def cli_env(db_url: str, monkeypatch: pytest.MonkeyPatch):  # type: ignore[no-untyped-def]
    monkeypatch.setenv("DATABASE_URL", db_url)
    monkeypatch.setenv("PROLIFIC_TOKEN", "secret-token")
    monkeypatch.setenv("PROLIFIC_API_URL", API)
    get_settings.cache_clear()
    yield
    get_settings.cache_clear()


def bonus_study(tmp_path: Path, **recruitment: object) -> str:
    data = yaml.safe_load((REPO_ROOT / "studies" / "tasc-nav1.yaml").read_text())
    data["recruitment"].update(recruitment)
    path = tmp_path / "tasc-nav1.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


def test_dry_runs_plan_from_our_sessions(client, cli_env, tmp_path, capsys) -> None:
    for worker, assignment in (("W1", "A1"), ("W2", "A2")):
        r = client.post("/api/studies/tasc-nav1/sessions", json={
            "worker_id": worker, "platform": "mturk", "assignment_id": assignment, "hit_id": "HIT1"})
        assert r.status_code == 201
    study = bonus_study(tmp_path, review={"reject_for": ["not_completed"]},
                        bonus={"measure": "reward", "per_unit": "0.01", "cap": "1"})
    assert main(["mturk", "review", study, "--dry-run"]) == 0
    assert capsys.readouterr().out.splitlines() == [
        "teamstudy: dry run, MTurk not contacted; rejecting for: not_completed",
        "reject   A1  W1  not_completed",
        "reject   A2  W2  not_completed"]
    assert main(["mturk", "bonus", study, "--dry-run"]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "teamstudy: 0 bonuses, 0 in all"
    assert main(["mturk", "list", "tasc-nav1", "--dry-run"]) == 0
    listing = capsys.readouterr().out.splitlines()
    assert listing[1].split() == ["submission", "worker", "status", "code", "session", "session_status", "reasons"]
    assert [line.split()[:4] for line in listing[2:]] == [["A1", "W1", "(planned)", "WRONG"], ["A2", "W2", "(planned)", "WRONG"]]


def test_prolific_review_and_bonus_end_to_end(client, cli_env, tmp_path, capsys, monkeypatch) -> None:
    from fastapi.testclient import TestClient

    for pid, sid in (("p1", "S1"), ("p2", "S2")):
        browser = TestClient(client.app)
        r = browser.post("/s/tasc-nav1/start", data={"PROLIFIC_PID": pid, "STUDY_ID": PSTUDY, "SESSION_ID": sid},
                         follow_redirects=False)
        assert r.status_code in (302, 303), r.text
    from sqlalchemy import select

    from teamstudy.db.engine import session_factory
    from teamstudy.db.models import StudySession, Trial

    with session_factory(get_settings().database_url)() as db:
        for s in db.scalars(select(StudySession)):
            s.status = "completed"
            for t in db.scalars(select(Trial).where(Trial.session_id == s.id)):
                t.reward = 0.0 if t.practice else 30.0
        db.commit()
    fake = FakeProlific([submission("S1", "p1", "TEAMSTUDY"), submission("S2", "p2", "WRONG")])
    monkeypatch.setattr(payment_commands, "_PROLIFIC_TRANSPORT", httpx.MockTransport(fake))
    # nav 1 has four test trials (one goal each) after one practice: 4 x 30 points x 0.01 = 1.20.
    study = bonus_study(tmp_path, review={"reject_for": ["wrong_completion_code"]},
                        bonus={"measure": "reward", "per_unit": "0.01", "cap": "2"})
    assert main(["prolific", "review", study]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out == ["approve  S1  p1  done", "reject   S2  p2  done  wrong_completion_code",
                   "teamstudy: 2 reviewed, 0 failed"]
    fake.submissions = [submission("S1", "p1", "TEAMSTUDY", "APPROVED"), submission("S2", "p2", "WRONG", "REJECTED")]
    fake.requests.clear()
    assert main(["prolific", "bonus", study]) == 0
    out = capsys.readouterr().out.splitlines()
    assert [r for r in fake.requests if r[0] == "POST"] == [
        ("POST", "/api/v1/submissions/bonus-payments/", {"study_id": PSTUDY, "csv_bonuses": "p1,1.20\n"}),
        ("POST", "/api/v1/bulk-bonus-payments/bulk1/pay/", None)]
    assert out == ["bonus    S1  p1  paid  1.20", "teamstudy: 1 bonuses paid, 0 already paid, 0 failed or unknown"]
    assert main(["prolific", "bonus", study]) == 0  # paid once
    assert capsys.readouterr().out.splitlines()[-1] == "teamstudy: 0 bonuses paid, 1 already paid, 0 failed or unknown"


def test_mturk_review_and_bonus_end_to_end(client, cli_env, tmp_path, capsys, monkeypatch) -> None:
    import boto3
    from botocore.stub import Stubber
    from sqlalchemy import select

    from teamstudy.db.engine import session_factory
    from teamstudy.db.models import Payment, StudySession, Trial
    from teamstudy.recruitment import mturk
    from teamstudy.recruitment.payments import payment_token
    from tests.unit.test_payments import answer

    r = client.post("/api/studies/tasc-nav1/sessions", json={
        "worker_id": "W1", "platform": "mturk", "assignment_id": "A1", "hit_id": "HIT1"})
    sid = r.json()["session_id"]
    with session_factory(get_settings().database_url)() as db:
        s = db.get(StudySession, sid)
        s.status, code = "completed", s.completion_code
        for t in db.scalars(select(Trial).where(Trial.session_id == sid)):
            t.reward = 5.0 if t.practice else 25.0
        db.commit()
    c = boto3.client("mturk", region_name="us-east-1", aws_access_key_id="x", aws_secret_access_key="y")
    monkeypatch.setattr(mturk, "mturk_client", lambda sandbox: c)
    study = bonus_study(tmp_path, bonus={"measure": "reward", "per_unit": "0.02", "cap": "1.50"})
    listed = {"Assignments": [{"AssignmentId": "A1", "WorkerId": "W1", "HITId": "HIT1",
                               "AssignmentStatus": "Submitted", "Answer": answer(code)}]}
    query = {"HITId": "HIT1", "MaxResults": 100, "AssignmentStatuses": ["Submitted", "Approved", "Rejected"]}
    with Stubber(c) as stub:
        stub.add_response("list_assignments_for_hit", listed, query)
        stub.add_response("approve_assignment", {}, {"AssignmentId": "A1",
                                                     "RequesterFeedback": "Thank you for taking part in our study."})
        assert main(["mturk", "review", study, "--sandbox"]) == 0
        stub.assert_no_pending_responses()
    assert capsys.readouterr().out.splitlines() == ["approve  A1  W1  done", "teamstudy: 1 reviewed (sandbox), 0 failed"]
    listed["Assignments"][0]["AssignmentStatus"] = "Approved"
    token = payment_token("tasc-nav1", "mturk", True, "A1", "bonus")
    with Stubber(c) as stub:  # 4 test trials x 25 points x 0.02 = 2.00, capped at 1.50
        stub.add_response("list_assignments_for_hit", listed, query)
        stub.add_response("send_bonus", {}, {"WorkerId": "W1", "BonusAmount": "1.50", "AssignmentId": "A1",
                                             "Reason": "A bonus for your score in the game. Thank you for taking part!",
                                             "UniqueRequestToken": token})
        stub.add_response("list_assignments_for_hit", listed, query)  # the rerun: listed, not paid
        assert main(["mturk", "bonus", study, "--sandbox"]) == 0
        assert main(["mturk", "bonus", study, "--sandbox"]) == 0
        stub.assert_no_pending_responses()
    assert capsys.readouterr().out.splitlines() == [
        "bonus    A1  W1  paid  1.50", "teamstudy: 1 bonuses paid (sandbox), 0 already paid, 0 failed or unknown",
        "bonus    A1  W1  already  1.50", "teamstudy: 0 bonuses paid (sandbox), 1 already paid, 0 failed or unknown"]
    with session_factory(get_settings().database_url)() as db:
        assert [(p.action, p.status, p.sandbox, p.amount) for p in db.scalars(select(Payment).order_by(Payment.id))] == [
            ("approve", "done", True, None), ("bonus", "paid", True, "1.50")]
    assert main(["mturk", "bonus", "tasc-nav1"]) == 2  # the shipped study has no bonus rule
    assert capsys.readouterr().err.strip() == (
        "teamstudy: study tasc-nav1 has no bonus: set recruitment.bonus (measure, per_unit, cap)")
