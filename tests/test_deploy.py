"""The deployment: the image (Dockerfile, requirements.lock) and the compose stack around it.

No Docker engine runs here, so the files are checked statically (`docker-compose config`, and their
structure), and the image's own command lines run without Docker: the files the Dockerfile copies
are laid out as in the image, and its migration and CMD run from that layout on PostgreSQL.
"""

from __future__ import annotations

import csv
import json
import re
import shlex
import shutil
import subprocess
import sys
import tomllib
import uuid
from collections.abc import Iterator
from importlib import metadata
from pathlib import Path, PurePosixPath

import httpx
import pytest
import yaml
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from teamstudy.core.settings import REPO_ROOT
from tests.conftest import _admin, free_port, start_server, stop_server

DOCKER_COMPOSE = "docker-compose"
REQUIRED = ["DOMAIN", "RESEARCHER_TOKEN", "PSEUDONYM_KEY", "SIMULATION_KEY", "POSTGRES_PASSWORD"]
SAMPLE = {"DOMAIN": "study.example.org", "RESEARCHER_TOKEN": "a1" * 32, "PSEUDONYM_KEY": "b2" * 32,
          "SIMULATION_KEY": "c3" * 32, "POSTGRES_PASSWORD": "d4" * 32}


# --- the Dockerfile, read as Docker reads it ----------------------------------------------------

def instructions(path: Path = REPO_ROOT / "Dockerfile") -> list[tuple[str, str]]:
    """(INSTRUCTION, arguments) in order, continuation lines joined and comments dropped."""
    out, pending = [], ""
    for line in path.read_text().splitlines():
        if not pending and (not line.strip() or line.lstrip().startswith("#")):
            continue
        pending += line.rstrip()
        if pending.endswith("\\"):
            pending = pending[:-1] + " "
            continue
        word, _, rest = pending.strip().partition(" ")
        out.append((word.upper(), rest.strip()))
        pending = ""
    return out


def stages() -> list[list[tuple[str, str]]]:
    out: list[list[tuple[str, str]]] = []
    for word, rest in instructions():
        if word == "FROM":
            out.append([])
        out[-1].append((word, rest))
    return out


def exec_form(arguments: str) -> list[str]:
    """A JSON-array (exec form) command; the shell form would hide what actually runs."""
    value = json.loads(arguments)
    assert isinstance(value, list) and all(isinstance(a, str) for a in value), arguments
    return value


def the(stage: list[tuple[str, str]], word: str) -> str:
    found = [rest for w, rest in stage if w == word]
    assert len(found) == 1, f"expected one {word} in the runtime stage, got {found}"
    return found[0]


def image_cmd() -> list[str]:
    return exec_form(the(stages()[-1], "CMD"))


def image_healthcheck() -> list[str]:
    _options, _, command = the(stages()[-1], "HEALTHCHECK").partition("CMD ")
    return exec_form(command)


def image_env() -> dict[str, str]:
    env: dict[str, str] = {}
    for stage in stages():
        for word, rest in stage:
            if word == "ENV":
                env.update(item.split("=", 1) for item in shlex.split(rest))
    return env


def test_dockerfile_builds_a_locked_non_root_image() -> None:
    all_stages = stages()
    assert len(all_stages) >= 2, "a multi-stage build: the runtime stage holds no build tools"
    runtime = all_stages[-1]
    user = the(runtime, "USER")
    assert user not in ("root", "0") and not user.startswith("0:")
    run_lines = [rest for stage in all_stages for w, rest in stage if w == "RUN"]
    assert any("pip install --no-deps -r /tmp/requirements.lock" in r for r in run_lines)
    assert any(re.search(r"pip install --no-deps .*-e \.", r) for r in run_lines)
    copies = [rest for stage in all_stages for w, rest in stage if w == "COPY"]
    assert "requirements.lock /tmp/requirements.lock" in copies
    # Nothing installs when a container starts: no pip in what runs.
    cmd = image_cmd()
    assert not [w for w, _ in runtime if w == "ENTRYPOINT"]
    assert "pip" not in " ".join(cmd) and "pip" not in " ".join(image_healthcheck())
    assert cmd[:2] == ["teamstudy", "serve"]
    assert int(cmd[cmd.index("--workers") + 1]) > 1
    assert "--proxy-headers" in cmd and "--no-migrate" in cmd
    assert "/healthz" in " ".join(image_healthcheck())
    assert image_env()["PATH"].startswith("/opt/venv/bin:")


def test_secrets_stay_out_of_git_and_out_of_the_image() -> None:
    gitignore = (REPO_ROOT / ".gitignore").read_text().split()
    dockerignore = (REPO_ROOT / ".dockerignore").read_text().split()
    assert ".env" in gitignore
    assert {".env", ".git", ".venv", "data"} <= set(dockerignore)


# --- requirements.lock --------------------------------------------------------------------------

def lock() -> dict[str, str]:
    pins = {}
    for line in (REPO_ROOT / "requirements.lock").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, sep, version = line.partition("==")
            assert sep and re.fullmatch(r"[\w.]+", version), f"not an exact pin: {line}"
            pins[canonicalize_name(name)] = version
    return pins


def runtime_requirements() -> list[Requirement]:
    project = tomllib.loads((REPO_ROOT / "pyproject.toml").read_text())["project"]
    names = project["dependencies"] + project["optional-dependencies"]["postgres"]
    return [Requirement(r) for r in names]


def test_lock_pins_each_dependency_at_the_pyproject_version() -> None:
    pins = lock()
    for req in runtime_requirements():
        (spec,) = req.specifier
        assert spec.operator == "==", f"pyproject pins exactly: {req}"
        assert pins.get(canonicalize_name(req.name)) == spec.version, f"{req} in requirements.lock"


def test_lock_holds_everything_the_dependencies_need() -> None:
    """The closure over the installed packages' metadata (with extras and Linux markers): pip
    installs the lock with --no-deps, so a missing transitive dependency would break the image."""
    pins = lock()
    todo = [(req, frozenset(req.extras)) for req in runtime_requirements()]
    seen: set[tuple[str, frozenset[str]]] = set()
    while todo:
        req, extras = todo.pop()
        name = canonicalize_name(req.name)
        assert name in pins, f"{req.name} (needed by the runtime dependencies) is not in the lock"
        if (name, extras) in seen:
            continue
        seen.add((name, extras))
        for line in metadata.distribution(req.name).requires or []:
            sub = Requirement(line)
            environments = [{"extra": e, "sys_platform": "linux"} for e in extras or {""}]
            if sub.marker is None or any(sub.marker.evaluate(env) for env in environments):
                todo.append((sub, frozenset(sub.extras)))
    assert {"uvloop", "psycopg-binary"} <= {name for name, _ in seen}  # the extras were followed
    build = tomllib.loads((REPO_ROOT / "pyproject.toml").read_text())["build-system"]["requires"]
    setuptools = next(Requirement(r) for r in build if r.startswith("setuptools"))
    assert setuptools.specifier.contains(pins["setuptools"]), "the image builds teamstudy with it"


# --- docker-compose.yml -------------------------------------------------------------------------

def compose_dir(tmp: Path, settings: dict[str, str]) -> Path:
    """The compose file and its Caddyfile beside an .env filled in like .env.example asks."""
    shutil.copy(REPO_ROOT / "docker-compose.yml", tmp)
    shutil.copy(REPO_ROOT / "Caddyfile", tmp)
    example = (REPO_ROOT / ".env.example").read_text()
    listed = re.findall(r"^([A-Z_]+)=$", example, flags=re.M)
    assert listed == REQUIRED, ".env.example lists the required settings, empty"
    (tmp / ".env").write_text("".join(f"{k}={settings.get(k, '')}\n" for k in listed))
    return tmp


def docker_compose(where: Path, *args: str) -> subprocess.CompletedProcess:
    if shutil.which(DOCKER_COMPOSE) is None:
        pytest.fail(f"{DOCKER_COMPOSE} is missing: it validates docker-compose.yml (`make test` "
                    "installs it as root; otherwise `apt-get install -y docker-compose`)")
    return subprocess.run([DOCKER_COMPOSE, "-f", "docker-compose.yml", *args], cwd=where,
                          capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def compose(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """docker-compose.yml as docker-compose resolves it with a sample .env."""
    where = compose_dir(tmp_path_factory.mktemp("compose"), SAMPLE)
    out = docker_compose(where, "config")
    assert out.returncode == 0, out.stderr
    return yaml.safe_load(out.stdout)


def test_compose_config_passes(tmp_path: Path) -> None:
    out = docker_compose(compose_dir(tmp_path, SAMPLE), "config", "-q")
    assert out.returncode == 0, out.stderr


@pytest.mark.parametrize("missing", REQUIRED)
def test_compose_refuses_to_start_without_a_required_setting(tmp_path: Path, missing: str) -> None:
    out = docker_compose(compose_dir(tmp_path, {**SAMPLE, missing: ""}), "config", "-q")
    assert out.returncode != 0
    assert f"set {missing} in .env" in out.stderr


def test_compose_stack(compose: dict) -> None:
    services = compose["services"]
    db, migrate, app, caddy = (services[n] for n in ("db", "migrate", "app", "caddy"))
    # PostgreSQL keeps its data in a named volume; its password comes from .env.
    assert db["image"].startswith("postgres:15")
    assert "pgdata:/var/lib/postgresql/data:rw" in db["volumes"] and "pgdata" in compose["volumes"]
    assert db["environment"]["POSTGRES_PASSWORD"] == SAMPLE["POSTGRES_PASSWORD"]
    # The migration: the same image, once, before the app.
    assert migrate["image"] == app["image"] and migrate["build"] == app["build"]
    assert migrate["command"] == ["teamstudy", "migrate"] and migrate["restart"] == "no"
    assert migrate["depends_on"]["db"]["condition"] == "service_healthy"
    assert app["depends_on"]["migrate"]["condition"] == "service_completed_successfully"
    url = f"postgresql+psycopg://teamstudy:{SAMPLE['POSTGRES_PASSWORD']}@db:5432/teamstudy"
    for service in (migrate, app):
        assert service["environment"]["DATABASE_URL"] == url
        assert service["environment"]["RESEARCHER_TOKEN"] == SAMPLE["RESEARCHER_TOKEN"]
        assert service["environment"]["PSEUDONYM_KEY"] == SAMPLE["PSEUDONYM_KEY"]
        assert service["environment"]["ALLOW_CONDITION_OVERRIDE"] == "false"
    # The app runs the image's CMD (tested below) and is reached only through Caddy.
    assert "command" not in app and "entrypoint" not in app
    assert [n for n, s in services.items() if s.get("ports")] == ["caddy"]
    assert {(p["published"], p["target"]) for p in caddy["ports"]} == {(80, 80), (443, 443)}
    caddy_address = caddy["networks"]["front"]["ipv4_address"]
    assert app["environment"]["FORWARDED_ALLOW_IPS"] == caddy_address
    assert set(app["networks"]) == {"front", "back"} and set(caddy["networks"]) == {"front"}
    assert compose["networks"]["back"]["internal"] is True and set(db["networks"]) == {"back"}
    # Caddy: HTTPS for DOMAIN, its certificates in volumes.
    assert caddy["image"].startswith("caddy:2")
    assert caddy["environment"]["DOMAIN"] == SAMPLE["DOMAIN"]
    mounts = {v.split(":")[1] for v in caddy["volumes"]}
    assert mounts >= {"/etc/caddy/Caddyfile", "/data", "/config"}
    caddyfile = (REPO_ROOT / "Caddyfile").read_text()
    assert re.search(r"^\{\$DOMAIN\} \{$", caddyfile, flags=re.M)
    assert re.search(r"^\s+reverse_proxy app:8000$", caddyfile, flags=re.M)
    # `docker compose run app teamstudy export --out /exports`: a writable place on the host.
    assert any(v.endswith(":/exports:rw") for v in app["volumes"])
    assert (REPO_ROOT / "exports" / ".gitkeep").exists()
    assert not any("pip" in json.dumps(s.get("command", "")) for s in services.values())


# --- the image's command lines, run without Docker -----------------------------------------------

def image_layout(root: Path) -> Path:
    """Copy what the Dockerfile COPYs from the build context into ROOT/app, honouring
    .dockerignore's patterns; returns the app directory (the image's WORKDIR /app)."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info")
    app = root / "app"
    app.mkdir()
    for stage in stages():
        workdir = PurePosixPath("/")
        for word, rest in stage:
            if word == "WORKDIR":
                workdir = workdir / rest
            if word != "COPY" or rest.startswith("--from"):
                continue
            *sources, dest = shlex.split(rest)
            target = workdir / dest
            if not target.is_relative_to("/app"):
                continue  # the lock, for pip in the builder
            where = app / target.relative_to("/app")
            for source in sources:
                src = REPO_ROOT / source
                if src.is_dir():
                    shutil.copytree(src, where, ignore=ignore, dirs_exist_ok=True)
                elif dest.endswith("/"):
                    where.mkdir(parents=True, exist_ok=True)
                    shutil.copy(src, where / src.name)
                else:
                    shutil.copy(src, where)
    return app


def image_command(argv: list[str], app: Path) -> list[str]:
    """An image command line on this machine: its `teamstudy` and `python` from the venv that runs
    the tests (the image's /opt/venv/bin is first on PATH)."""
    venv = Path(sys.executable).parent
    programs = {"teamstudy": str(venv / "teamstudy"), "python": sys.executable}
    return [programs.get(argv[0], argv[0]), *argv[1:]]


@pytest.fixture
def pg_url(postgres_server: str) -> Iterator[str]:
    name = f"t_{uuid.uuid4().hex[:12]}"
    _admin(postgres_server, f"CREATE DATABASE {name}")
    yield f"{postgres_server}/{name}"
    _admin(postgres_server, f"DROP DATABASE {name} WITH (FORCE)")


@pytest.fixture
def image(tmp_path: Path, cache_dir: Path, pg_url: str) -> tuple[Path, dict[str, str]]:
    """The image's files and the environment docker-compose gives its containers (the database
    being the test cluster, Caddy being this machine)."""
    app = image_layout(tmp_path)
    env = {**image_env(), "PATH": f"{Path(sys.executable).parent}:/usr/bin:/bin",
           "PYTHONPATH": str(app / "backend"),  # what the editable install points the venv at
           "HOST": "127.0.0.1", "PORT": str(free_port()),
           # As under compose, with a password (the test cluster trusts; it must not be logged).
           "DATABASE_URL": pg_url.replace("postgres@", f"postgres:{SAMPLE['POSTGRES_PASSWORD']}@"),
           "CACHE_DIR": str(cache_dir), "FORWARDED_ALLOW_IPS": "127.0.0.1",
           **{k: SAMPLE[k] for k in ("RESEARCHER_TOKEN", "PSEUDONYM_KEY", "SIMULATION_KEY")}}
    return app, env


def test_image_layout_holds_what_the_app_reads(image: tuple[Path, dict[str, str]]) -> None:
    app, env = image
    code = "from teamstudy.core.settings import REPO_ROOT; print(REPO_ROOT)"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True)
    assert Path(out.stdout.strip()) == app
    for needed in ("alembic.ini", "migrations/env.py", "frontend/templates", "frontend/static",
                   "studies/tasc-nav1.yaml", "backend/teamstudy/cli.py", "pyproject.toml"):
        assert (app / needed).exists(), needed
    assert not list(app.rglob(".env")) and not (app / "tests").exists()


def test_image_cmd_serves_on_postgres(image: tuple[Path, dict[str, str]], compose: dict,
                                      pg_url: str, tmp_path: Path) -> None:
    from sqlalchemy import select

    from teamstudy.db.engine import session_factory
    from teamstudy.db.models import StudySession

    app, env = image
    migrate = subprocess.run(image_command(compose["services"]["migrate"]["command"], app),
                             env=env, cwd=app, capture_output=True, text=True, timeout=120)
    assert migrate.returncode == 0, migrate.stderr
    assert "postgres:***@" in migrate.stdout and SAMPLE["POSTGRES_PASSWORD"] not in migrate.stdout
    port = int(env["PORT"])
    proc = start_server(image_command(image_cmd(), app), env, port)
    base = f"http://127.0.0.1:{port}"
    try:
        health = subprocess.run(image_command(image_healthcheck(), app), env=env, timeout=30)
        assert health.returncode == 0
        assert httpx.get(f"{base}/s/tasc-nav1").status_code == 200
        made = httpx.post(f"{base}/api/studies/tasc-nav1/sessions", json={}, timeout=30)
        assert made.status_code == 201, made.text
        # Not a pilot: participants cannot pick their condition.
        picked = httpx.post(f"{base}/api/studies/tasc-nav1/sessions", json={"condition": "value"})
        assert 400 <= picked.status_code < 500, picked.text
    finally:
        output = stop_server(proc)
    assert "4 workers" in output and "PILOT MODE" not in output and "?condition=" not in output
    assert "trusted only from 127.0.0.1" in output and SAMPLE["POSTGRES_PASSWORD"] not in output
    after = subprocess.run(image_command(image_healthcheck(), app), env=env, timeout=30)
    assert after.returncode != 0
    with session_factory(pg_url)() as db:
        (session,) = db.scalars(select(StudySession)).all()
    assert session.id == made.json()["session_id"]
    # What `docker compose run app teamstudy export --out /exports` runs.
    export = ["teamstudy", "export", "--out", str(tmp_path / "x")]
    exported = subprocess.run(image_command(export, app), env=env, cwd=app, capture_output=True,
                              text=True, timeout=120)
    assert exported.returncode == 0, exported.stderr
    with open(tmp_path / "x" / "participants.csv") as fh:
        assert [row["session_id"] for row in csv.DictReader(fh)] == [session.id]


def test_image_cmd_refuses_a_database_not_yet_migrated(image: tuple[Path, dict[str, str]]) -> None:
    app, env = image
    out = subprocess.run(image_command(image_cmd(), app), env=env, cwd=app, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 2
    assert out.stderr.strip() == ("teamstudy: refusing to start, the database is not at the newest "
                                  "schema: run `teamstudy migrate` first")


# --- docs/deploy.md --------------------------------------------------------------------------------

DOC = REPO_ROOT / "docs" / "deploy.md"
# docker compose run/exec options that take a value (the service name follows the options).
VALUE_OPTIONS = {"-e", "--env", "-v", "--volume", "-u", "--user", "-w", "--workdir", "--name",
                 "--entrypoint", "-p", "--publish", "--tail"}


def doc_command_lines() -> list[list[str]]:
    """The shell lines of the guide's ```sh blocks, split as the shell would (without expanding)."""
    blocks = re.findall(r"^ *```sh\n(.*?)^ *```", DOC.read_text(), flags=re.MULTILINE | re.DOTALL)
    lines = [line.strip() for block in blocks for line in block.replace("\\\n", " ").splitlines()]
    return [shlex.split(line, comments=True) for line in lines if line and not line.startswith("#")]


def compose_calls(tokens: list[str]) -> Iterator[tuple[str, str | None, list[str]]]:
    """(subcommand, service, the command after the service) of each `docker compose` in a line."""
    for i in range(len(tokens) - 2):
        if tokens[i:i + 2] != ["docker", "compose"]:
            continue
        sub, rest = tokens[i + 2], tokens[i + 3:]
        while rest and rest[0].startswith("-"):
            rest = rest[2:] if rest[0] in VALUE_OPTIONS else rest[1:]
        end = next((j for j, t in enumerate(rest) if t in ("&&", "|", ">", "<", ";")), len(rest))
        rest = rest[:end]
        yield sub, (rest[0] if rest else None), rest[1:]


def test_deploy_guide_walks_from_a_fresh_server_to_a_sandbox_hit() -> None:
    text = DOC.read_text()
    for step in ("A record", "openssl rand -hex 32", "docker compose up -d --build", "/healthz",
                 "create-hit tasc-nav1 --sandbox", "workersandbox.mturk.com", "pg_dump", "pg_restore",
                 "git pull", "docker compose run --rm migrate", "teamstudy export"):
        assert step in text, step
    for setting in REQUIRED:
        assert f"`{setting}`" in text, setting
    assert "(docs/deploy.md)" in (REPO_ROOT / "README.md").read_text()


def test_deploy_guide_commands_name_real_services_and_options(compose: dict) -> None:
    """Each `docker compose run/exec/logs/...` names a service of docker-compose.yml, and each
    `teamstudy ...` it runs is a command line the CLI accepts."""
    from teamstudy.cli import build_parser

    checked = 0
    for tokens in doc_command_lines():
        for sub, service, command in compose_calls(tokens):
            if sub in ("run", "exec", "stop", "start", "logs"):
                assert service in compose["services"], (sub, service, tokens)
                checked += 1
            if sub in ("logs", "stop", "start"):
                assert set(command) <= set(compose["services"]), tokens
            if command[:1] == ["teamstudy"]:
                try:
                    build_parser().parse_args(command[1:])
                except SystemExit:
                    pytest.fail(f"the guide's command line is not one teamstudy accepts: {tokens}")
    assert checked >= 10
