"""The ``teamstudy`` command: serve, migrate, validate, simulate, export, bench."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from teamstudy.core.settings import Settings, get_settings

__all__ = ["main"]


def _links(settings: Settings, host: str, port: int) -> list[str]:
    from teamstudy.study.loader import load_studies

    base = f"http://{host}:{port}"
    out = []
    for study in load_studies(settings.studies_dir).values():
        out.append(f"  {study.title}: {base}/s/{study.id}")
        for c in study.conditions:
            out.append(f"      condition {c.name}: {base}/s/{study.id}?condition={c.name}")
    return out


def cmd_serve(args: argparse.Namespace) -> int:
    import uvicorn

    from teamstudy.db.migrate import upgrade
    from teamstudy.main import create_app
    from teamstudy.study.loader import StudyError

    settings = get_settings()
    port = args.port or settings.port
    host = args.host or settings.host
    try:
        app = create_app(settings)
    except StudyError as exc:
        print("teamstudy: refusing to start, a study is invalid:", file=sys.stderr)
        print(str(exc), file=sys.stderr)
        return 2
    upgrade(settings.database_url)
    print(f"teamstudy: database {settings.database_url}")
    print(f"teamstudy: serving on http://{host}:{port}/  (participant links below)")
    print("\n".join(_links(settings, host, port)), flush=True)
    uvicorn.run(app, host=host, port=port, log_level=args.log_level)
    return 0


def cmd_migrate(_: argparse.Namespace) -> int:
    from teamstudy.db.migrate import upgrade

    settings = get_settings()
    upgrade(settings.database_url)
    print(f"teamstudy: {settings.database_url} is at the newest schema")
    return 0


def cmd_validate(args: argparse.Namespace) -> int:
    from teamstudy.study.loader import StudyError, load_study

    failed = 0
    for path in args.files:
        try:
            study = load_study(path)
        except StudyError as exc:
            failed += 1
            print(str(exc), file=sys.stderr)
        else:
            print(f"{path}: ok ({study.id}, {len(study.conditions)} conditions, {study.design}-subjects)")
    return 1 if failed else 0


def cmd_simulate(args: argparse.Namespace) -> int:
    from teamstudy.sim.runner import simulate

    summary = simulate(
        Path(args.study), participants=args.participants, seed=args.seed, url=args.url,
        noise=args.noise, misbehave=args.misbehave, progress=not args.quiet,
    )
    print(summary)
    return 0


def cmd_export(args: argparse.Namespace) -> int:
    from teamstudy.db.engine import session_factory
    from teamstudy.services.export import export_all

    settings = get_settings()
    with session_factory(settings.database_url)() as db:
        summary = export_all(db, Path(args.out), study_id=args.study, key=settings.pseudonym_key_bytes(),
                             raw_ids=args.raw_ids, include_simulated=not args.no_simulated)
    print(
        f"teamstudy: wrote {summary.sessions} participants ({summary.excluded} excluded), "
        f"{summary.trials} trials, {summary.steps} steps and {summary.configs} configurations to {args.out}"
    )
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    from teamstudy.bench import run_bench

    run_bench(quick=args.quick, decisions=args.decisions)
    return 0


def cmd_links(args: argparse.Namespace) -> int:
    from teamstudy.recruitment.links import study_links
    from teamstudy.study.loader import StudyError, load_study

    try:
        study = load_study(_study_path(args.study))
    except StudyError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    for name, link in study_links(study, args.base_url).items():
        print(f"{name}: {link}")
    return 0


def cmd_mturk_create_hit(args: argparse.Namespace) -> int:
    from teamstudy.recruitment.mturk import HitRequest, create_hit, mturk_client
    from teamstudy.study.loader import load_study

    study = load_study(_study_path(args.study))
    url = args.url or f"{args.base_url.rstrip('/')}/s/{study.id}"
    request = HitRequest(url=url, reward=args.reward, assignments=args.assignments)
    result = create_hit(mturk_client(sandbox=args.sandbox), study, request)
    where = "sandbox" if args.sandbox else "production"
    print(f"teamstudy: created HIT {result['hit_id']} ({where}) for {study.id} -> {url}")
    return 0


def _study_path(value: str) -> Path:
    """A study given by file or by id (studies/<id>.yaml)."""
    path = Path(value)
    if path.suffix in (".yaml", ".yml"):
        return path
    return get_settings().studies_dir / f"{value}.yaml"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="teamstudy", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("serve", help="migrate the database, load the studies and serve them")
    p.add_argument("--host", default=None)
    p.add_argument("--port", type=int, default=None, help="default: PORT or 8000")
    p.add_argument("--log-level", default="info")
    p.set_defaults(func=cmd_serve)

    p = sub.add_parser("migrate", help="bring the database to the newest schema")
    p.set_defaults(func=cmd_migrate)

    p = sub.add_parser("validate", help="check study YAML files, reporting every error")
    p.add_argument("files", nargs="+")
    p.set_defaults(func=cmd_validate)

    p = sub.add_parser("simulate", help="play simulated participants through the HTTP API")
    p.add_argument("study", help="a study YAML file")
    p.add_argument("--participants", type=int, default=10)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--url", default=None, help="a running server; default: start one in-process")
    p.add_argument("--noise", type=float, default=0.1, help="chance of a random move (default 0.1)")
    p.add_argument("--misbehave", type=float, default=0.0,
                   help="share of participants who misbehave (straight-lining, failed attention "
                        "checks, incomplete questionnaires, refreshes, repeat entries)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("export", help="write the data as CSV with the configurations")
    p.add_argument("--out", required=True)
    p.add_argument("--study", default=None, help="only this study id")
    p.add_argument("--raw-ids", action="store_true",
                   help="write recruitment ids as they are (default: pseudonymized by a keyed hash)")
    p.add_argument("--no-simulated", action="store_true", help="leave simulated participants out")
    p.set_defaults(func=cmd_export)

    p = sub.add_parser("links", help="print a study's direct, MTurk and Prolific links")
    p.add_argument("study", help="a study id or YAML file")
    p.add_argument("--base-url", default="http://127.0.0.1:8000", help="where the server is reached")
    p.set_defaults(func=cmd_links)

    mturk = sub.add_parser("mturk", help="Mechanical Turk").add_subparsers(dest="mturk_command", required=True)
    p = mturk.add_parser("create-hit", help="post the study as an ExternalQuestion HIT (boto3)")
    p.add_argument("study", help="a study id or YAML file")
    p.add_argument("--sandbox", action="store_true", help="the requester sandbox")
    p.add_argument("--reward", required=True, help="USD per assignment, e.g. 1.50")
    p.add_argument("--assignments", type=int, required=True)
    p.add_argument("--base-url", default="http://127.0.0.1:8000")
    p.add_argument("--url", default=None, help="the study URL (https); default: BASE_URL/s/STUDY")
    p.set_defaults(func=cmd_mturk_create_hit)

    p = sub.add_parser("bench", help="time the solvers and the agent beside pymdptoolbox")
    p.add_argument("--quick", action="store_true", help="skip the large synthetic MDP")
    p.add_argument("--decisions", type=int, default=1000)
    p.set_defaults(func=cmd_bench)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args.func(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
