"""``teamstudy bench``: our solver and agent timed beside pymdptoolbox, in one run, as ratios.

Figures, not tests: nothing here asserts a time. pymdptoolbox is a test dependency
(``pip install -e '.[test]'``).
"""

from __future__ import annotations

import statistics
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from teamstudy.core.settings import REPO_ROOT
from teamstudy.mdp import DeterministicMDP, iteration_bound, policy_iteration, value_iteration
from teamstudy.mdp.bellman import sweep
from teamstudy.study.loader import load_study
from teamstudy.study.runtime import StudyRuntime
from teamstudy.tasks.tower.task import TowerTask

__all__ = ["run_bench"]

NAV_STUDIES = ("tasc-nav1", "tasc-nav2")


def _best_of(fn: Callable[[], object], repeat: int) -> float:
    """Best wall time of ``repeat`` calls, in seconds (the least disturbed run)."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def _reference():
    try:
        import mdptoolbox.mdp
        import mdptoolbox.util
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise SystemExit("teamstudy bench needs pymdptoolbox: pip install -e '.[test]'") from exc
    return mdptoolbox.mdp, mdptoolbox.util


def _sparse_inputs(mdp: DeterministicMDP):
    return list(mdp.to_stochastic().transitions), mdp.reward


def _dense_inputs(mdp: DeterministicMDP):
    p = np.zeros((mdp.n_actions, mdp.n_states, mdp.n_states))
    rows = np.arange(mdp.n_states)
    for a in range(mdp.n_actions):
        p[a, rows, mdp.next_state[:, a]] = 1.0
    return p, mdp.reward


def _row(label: str, ours: float, theirs: float, unit: str = "ms") -> str:
    scale = 1e3 if unit == "ms" else 1e6
    return f"  {label:<46} {ours * scale:>10.3f} {theirs * scale:>12.3f} {theirs / ours:>9.1f}x"


def _header(unit: str = "ms") -> str:
    return f"  {'':<46} {'teamstudy':>10} {'pymdptoolbox':>12} {'ratio':>10}\n  {'':<46} {unit:>10} {unit:>12}"


def bench_navigation(mdptoolbox_mdp) -> list[str]:
    mdps = []
    for name in NAV_STUDIES:
        runtime = StudyRuntime(load_study(REPO_ROOT / "studies" / f"{name}.yaml"))
        mdps.extend(runtime.task.goal_mdps.values())
    worst = 0.0
    for mdp in mdps:
        ours = value_iteration(mdp).values
        p, r = _sparse_inputs(mdp)
        vi = mdptoolbox_mdp.ValueIteration(p, r, 0.9, 0.01, 1000)
        vi.run()
        worst = max(worst, float(np.abs(ours - np.array(vi.V)).max()))

    def ours_all() -> None:
        for mdp in mdps:
            value_iteration(mdp, gamma=0.9, epsilon=0.01, max_iter=1000)

    def theirs(build) -> Callable[[], None]:
        def run() -> None:
            for mdp in mdps:
                p, r = build(mdp)
                mdptoolbox_mdp.ValueIteration(p, r, 0.9, 0.01, 1000).run()
        return run

    t_ours = _best_of(ours_all, 20)
    t_sparse = _best_of(theirs(_sparse_inputs), 5)
    t_dense = _best_of(theirs(_dense_inputs), 5)
    mdp = mdps[0]
    values = np.random.default_rng(0).normal(size=mdp.n_states)
    vi_sparse = mdptoolbox_mdp.ValueIteration(*_sparse_inputs(mdp), 0.9)
    vi_dense = mdptoolbox_mdp.ValueIteration(*_dense_inputs(mdp), 0.9)
    vi_sparse.V = vi_dense.V = values
    n = 2000
    s_ours = _best_of(lambda: [sweep(mdp, values, 0.9) for _ in range(n)], 3) / n
    s_sparse = _best_of(lambda: [vi_sparse._bellmanOperator() for _ in range(n)], 3) / n
    s_dense = _best_of(lambda: [vi_dense._bellmanOperator() for _ in range(n)], 3) / n
    return [
        f"Navigation: every goal's MDP of nav 1 and nav 2 ({len(mdps)} MDPs, {mdps[0].n_states} "
        f"states, {mdps[0].n_actions} actions), value iteration, gamma 0.9, epsilon 0.01",
        _header("ms"),
        _row("solve all, end to end (sparse P)", t_ours, t_sparse),
        _row("solve all, end to end (dense P)", t_ours, t_dense),
        _header("us"),
        _row("one Bellman sweep (sparse P)", s_ours, s_sparse, "us"),
        _row("one Bellman sweep (dense P)", s_ours, s_dense, "us"),
        f"  largest |V_teamstudy - V_pymdptoolbox| over all states and goals: {worst:.2e}",
    ]


@contextmanager
def _without_quadratic_setup(mdptoolbox_mdp, mdptoolbox_util, bound: int) -> Iterator[None]:
    """pymdptoolbox's input check and _boundIter are quadratic in S (tens of GB, many minutes at
    60,000 states): skip both, with max_iter set from the closed-form bound instead."""
    original_check = mdptoolbox_util.check
    original_bound = mdptoolbox_mdp.ValueIteration._boundIter
    mdptoolbox_util.check = lambda *_a, **_k: None
    mdptoolbox_mdp.ValueIteration._boundIter = lambda self, _eps: setattr(self, "max_iter", bound)
    try:
        yield
    finally:
        mdptoolbox_util.check = original_check
        mdptoolbox_mdp.ValueIteration._boundIter = original_bound


def bench_large(mdptoolbox_mdp, mdptoolbox_util, states: int = 60_000, actions: int = 20) -> list[str]:
    rng = np.random.default_rng(2026)
    mdp = DeterministicMDP(rng.integers(0, states, size=(states, actions)), rng.normal(size=(states, actions)))
    t0 = time.perf_counter()
    ours = value_iteration(mdp)
    t_ours = time.perf_counter() - t0
    bound = iteration_bound(mdp, gamma=0.9, epsilon=0.01)
    assert bound is not None
    p, r = _sparse_inputs(mdp)
    with _without_quadratic_setup(mdptoolbox_mdp, mdptoolbox_util, bound):
        vi = mdptoolbox_mdp.ValueIteration(p, r, 0.9, 0.01, 1000)
    t0 = time.perf_counter()
    vi.run()
    t_run = time.perf_counter() - t0
    diff = float(np.abs(ours.values - np.array(vi.V)).max())
    values = np.random.default_rng(1).normal(size=states)
    vi.V = values
    s_ours = _best_of(lambda: sweep(mdp, values, 0.9), 10)
    s_theirs = _best_of(vi._bellmanOperator, 10)
    return [
        f"Synthetic deterministic MDP: {states:,} states, {actions} actions, random successors and "
        f"rewards ({ours.iterations} sweeps, pymdptoolbox {vi.iter}; closed-form bound {bound})",
        "  pymdptoolbox: input check and _boundIter bypassed (monkeypatched; quadratic in states),",
        "  max_iter set from the closed-form bound; only its run() is timed. teamstudy: end to end.",
        _header("ms"),
        _row("solve (teamstudy end to end vs pymdptoolbox run())", t_ours, t_run),
        _row("one Bellman sweep (sparse P)", s_ours, s_theirs),
        f"  largest |V_teamstudy - V_pymdptoolbox|: {diff:.2e}",
    ]


def bench_decisions(count: int) -> list[str]:
    """Decision latency of the agent alone, in robot states reached by simulated participants."""
    from sqlalchemy import select

    from teamstudy.db.engine import session_factory
    from teamstudy.db.models import Step, StudySession, Trial
    from teamstudy.sim.runner import simulate

    lines = []
    with tempfile.TemporaryDirectory() as tmp:
        url = f"sqlite:///{Path(tmp) / 'bench.db'}"
        for name, participants in (("tasc-nav1", 12), ("tasc-nav2", 6)):
            simulate(REPO_ROOT / "studies" / f"{name}.yaml", participants=participants, seed=5,
                     noise=0.2, database_url=url)
        with session_factory(url)() as db:
            rows = db.execute(
                select(StudySession.study_id, Trial.condition, Trial.goal, Step.state_before, Step.decision)
                .join(Trial, (Trial.session_id == Step.session_id) & (Trial.trial_index == Step.trial_index))
                .join(StudySession, StudySession.id == Step.session_id)
                .where(Step.actor == "robot")
            ).all()
    runtimes = {n: StudyRuntime(load_study(REPO_ROOT / "studies" / f"{n}.yaml")) for n in NAV_STUDIES}
    samples = []
    for study_id, condition, goal, state, decision in rows:
        runtime = runtimes[study_id]
        agent = runtime.agents[condition]
        told = runtime.task.goal_names.index(goal) if runtime.config.agent.robot_knows_goal else None
        samples.append((agent, (state["x"], state["y"]), np.array(list(decision["belief"].values())), told))
    rng = np.random.default_rng(0)
    picks = rng.integers(0, len(samples), size=count)
    times = []
    for i in picks:
        agent, cell, belief, told = samples[i]
        t0 = time.perf_counter_ns()
        agent.decide(cell, belief, robot_goal=told)
        times.append((time.perf_counter_ns() - t0) / 1e3)
    lines.append(
        f"TASC decision latency, agent alone, {count} decisions in {len(samples)} robot states of "
        "simulated nav 1 and nav 2 trials:"
    )
    lines.append(_latency(times, "1 ms"))
    return lines


def _tower(blocks: int) -> TowerTask:
    """The shipped tower study's task, cut to its first ``blocks`` blocks (order kept) or grown by
    large blocks added at the top of every tower."""
    params = dict(load_study(REPO_ROOT / "studies" / "tasc-tower.yaml").task.params)
    shipped = params["blocks"]
    extra = [{"color": "#777777", "size": "large"}] * max(0, blocks - len(shipped))
    params["blocks"] = (shipped + extra)[:blocks]
    params["towers"] = [
        {"name": t["name"], "order": [b for b in t["order"] if b < blocks] + list(range(len(shipped), blocks))}
        for t in params["towers"]
    ]
    return TowerTask.from_params(params)


#: The tower figures of commit 1e79bd3 (issue 12's "today"), measured with the same rows on this
#: 2-core machine, shared but quiet then (load average 1.4 to 1.9): (build, solve) CPU seconds,
#: best of 2 or 3. That commit builds every goal's MDP at once, so its one-goal rows build all three.
TOWER_BEFORE = {(7, 1): (0.13, 0.21), (7, 3): (0.13, 0.61), (8, 1): (0.99, 2.41), (8, 3): (1.41, 6.79)}


def _tower_build_and_solve(blocks: int, goals: int) -> tuple[tuple[float, float, float, float], TowerTask, dict]:
    """Build a fresh ``blocks``-block tower (state space and its first ``goals`` goal MDPs) and solve
    them: (build CPU, solve CPU, build wall, solve wall) in seconds, the task and the solutions."""
    from teamstudy.tasks.tower.goal_mdp import goal_mdp

    c0, w0 = time.process_time(), time.perf_counter()
    task = _tower(blocks)
    mdps = {g: goal_mdp(task.space, task.spec, g) for g in task.goal_names[:goals]}
    c1, w1 = time.process_time(), time.perf_counter()
    solutions = {g: policy_iteration(m, gamma=0.9) for g, m in mdps.items()}
    c2, w2 = time.process_time(), time.perf_counter()
    return (c1 - c0, c2 - c1, w1 - w0, w2 - w1), task, solutions


def bench_tower(mdptoolbox_mdp, mdptoolbox_util, *, quick: bool) -> list[str]:
    lines = ["Tower: goal MDPs built and solved by policy iteration, gamma 0.9, from nothing (state space,"
             " legal moves, rewards, solve), best of 3; CPU seconds (time.process_time), wall beside",
             f"  {'':<22} {'build CPU':>10} {'solve CPU':>10} {'total CPU':>10} {'wall':>7}"
             f"   {'1e79bd3 build + solve CPU':>26}"]
    solved = {}
    for blocks in (7,) if quick else (7, 8):
        for goals in (1, 3):
            runs = [_tower_build_and_solve(blocks, goals) for _ in range(3)]
            (build, solve, w_build, w_solve), task, solutions = min(runs, key=lambda r: r[0][0] + r[0][1])
            before = TOWER_BEFORE[(blocks, goals)]
            lines.append(
                f"  {blocks} blocks, {goals} goal{'s' if goals > 1 else ' '}      {build:>10.3f} {solve:>10.3f}"
                f" {build + solve:>10.3f} {w_build + w_solve:>7.3f}   {before[0]:>7.2f} + {before[1]:.2f} = {sum(before):.2f}"
            )
            if goals == 3:
                solved[blocks] = (task, solutions)
    for blocks, (task, solutions) in solved.items():
        lines.append(
            f"  {blocks} blocks: {task.space.n_states:,} states + terminal, {len(task.actions)} actions,"
            f" {task.space.legal_moves.state.size:,} legal pairs; policy iteration"
            f" {', '.join(str(s.iterations) for s in solutions.values())} iteration(s) from the shortest build"
        )
    lines.append("  targets: 8 blocks, 3 goals under 1 s; 7 blocks well under 0.5 s")
    if not quick:
        task, solutions = solved[8]
        worst = max(
            float(np.abs(value_iteration(m, gamma=0.9, epsilon=1e-12).values - solutions[g].values).max())
            for g, m in task.goal_mdps.items()
        )
        lines.append(f"  largest |V_PI - V_VI| at 8 blocks (our value iteration, epsilon 1e-12): {worst:.2e}")
    # pymdptoolbox end to end where it can run: its input check and _boundIter are quadratic.
    lines.append(_header("ms"))
    for blocks, goals in ((5, 3),) if quick else ((5, 3), (6, 1)):
        task = _tower(blocks)
        chosen = list(task.goal_mdps.items())[:goals]

        def ours() -> None:
            fresh = _tower(blocks)
            for g, _ in chosen:
                policy_iteration(fresh.goal_mdps[g], gamma=0.9)

        def theirs() -> None:
            for _, m in chosen:
                mdptoolbox_mdp.ValueIteration(*_sparse_inputs(m), 0.9, 0.01, 1000).run()

        label = f"{blocks} blocks, {goals} goal{'s' if goals > 1 else ''}, end to end (PI vs their VI)"
        lines.append(_row(label, _best_of(ours, 3), _best_of(theirs, 1)))
    task, solutions = solved[7]
    t_vi_ours = 0.0
    t_run = 0.0
    worst = 0.0
    for g, m in task.goal_mdps.items():
        t0 = time.perf_counter()
        value_iteration(m, gamma=0.9, epsilon=0.01)
        t_vi_ours += time.perf_counter() - t0
        bound = iteration_bound(m, gamma=0.9, epsilon=0.01)
        assert bound is not None
        with _without_quadratic_setup(mdptoolbox_mdp, mdptoolbox_util, bound):
            vi = mdptoolbox_mdp.ValueIteration(*_sparse_inputs(m), 0.9, 0.01, 1000)
        t0 = time.perf_counter()
        vi.run()
        t_run += time.perf_counter() - t0
        worst = max(worst, float(np.abs(np.array(vi.V) - solutions[g].values).max()))
    lines.append(_row("7 blocks, 3 goals, VI: teamstudy vs pymdptoolbox run()*", t_vi_ours, t_run))
    lines.append("  * pymdptoolbox's check and _boundIter bypassed (quadratic: ~30 min per goal at 7 blocks);")
    lines.append("    its PolicyIteration evaluates with a dense 37,201 x 37,201 solve (11 GB): not run.")
    lines.append(f"  largest |V_PI teamstudy - V_VI pymdptoolbox| at 7 blocks: {worst:.2e}")
    return lines


def bench_tower_decisions(count: int) -> list[str]:
    from sqlalchemy import select

    from teamstudy.db.engine import session_factory
    from teamstudy.db.models import Step, Trial
    from teamstudy.sim.runner import simulate

    with tempfile.TemporaryDirectory() as tmp:
        url = f"sqlite:///{Path(tmp) / 'bench.db'}"
        simulate(REPO_ROOT / "studies" / "tasc-tower.yaml", participants=3, seed=9, noise=0.2,
                 database_url=url)
        with session_factory(url)() as db:
            rows = db.execute(
                select(Trial.condition, Step.state_before, Step.details, Step.step_index, Step.trial_index,
                       Step.session_id)
                .join(Trial, (Trial.session_id == Step.session_id) & (Trial.trial_index == Step.trial_index))
                .where(Step.actor == "human")
            ).all()
            beliefs = {
                (r.session_id, r.trial_index, r.step_index): list(r.decision["belief"].values())
                for r in db.scalars(select(Step).where(Step.actor == "robot"))
            }
    runtime = StudyRuntime(load_study(REPO_ROOT / "studies" / "tasc-tower.yaml"))
    from teamstudy.tasks.tower.rules import TowerState

    samples = [
        (runtime.agents[cond], TowerState.from_json(state), np.array(beliefs[(sid, ti, si)]),
         details["pressed_block"])
        for cond, state, details, si, ti, sid in rows
    ]
    rng = np.random.default_rng(0)
    times = []
    for i in rng.integers(0, len(samples), size=count):
        agent, state, belief, pressed = samples[i]
        t0 = time.perf_counter_ns()
        agent.decide_simultaneous(state, belief, pressed)
        times.append((time.perf_counter_ns() - t0) / 1e3)
    return [
        f"TASC tower decision latency (C_A from intent + candidates), agent alone, {count} decisions"
        f" in {len(samples)} states of simulated tower trials:",
        _latency(times, "10 ms"),
    ]


def _latency(times_us: list[float], target: str) -> str:
    """Median, p99 and max of decision times in microseconds."""
    times = sorted(times_us)
    p99 = times[min(len(times) - 1, int(np.ceil(0.99 * len(times))) - 1)]
    return (f"  median {statistics.median(times):.1f} us   p99 {p99:.1f} us   max {times[-1]:.1f} us"
            f"   (target: p99 under {target})")


def bench_chaski(*, quick: bool) -> list[str]:
    """Chaski's dispatch latency beside the component-STN baseline (planning/latency_bench.py):
    the paper's plan and generated plans of growing size (target: p99 under 10 ms on the paper's
    plan; the paper reports 89% of decisions within 250 ms for Chaski, 24% for the baseline)."""
    from teamstudy.planning.latency_bench import latency_lines, latency_rows

    head = ("Chaski: robot decisions while simulated teams run each plan (compile once, then every "
            "decision timed); baseline: the Tsamardinos dispatcher over every component STN")
    return [head, *latency_lines(latency_rows(quick=quick))]


def bench_tercio(*, quick: bool) -> list[str]:
    """Tercio's makespan and solve time beside CP-SAT's optimum, by instance size
    (planning/tercio/bench.py; targets: within 5% of the optimum, under 100 ms on the paper's
    instance). Needs ortools (the test extra)."""
    from teamstudy.planning.tercio.bench import bench_tercio as tercio_lines

    return tercio_lines(quick=quick)


#: Server CPU per request (median ms) on commit 1e79bd3, before the lean request path (issue 12),
#: measured on this machine with ``sim.request_cost`` (SQLite, 5 nav 1 participants after a warm
#: one): the route kinds' figures the rows below stand beside.
REQUEST_COST_1E79BD3_MS = {"create": 12.54, "page": 7.46, "start": 9.24, "move": 9.84}


def bench_request_path(*, quick: bool) -> list[str]:
    """The server's CPU per request by route kind (sim/request_cost.py), nav 1 on SQLite, beside
    the same figures on commit 1e79bd3."""
    from teamstudy.sim.request_cost import request_costs

    costs = request_costs(REPO_ROOT / "studies" / "tasc-nav1.yaml", participants=2 if quick else 5)
    lines = ["Request path: server CPU per request (median), nav 1 participants one after another, "
             "SQLite, server in this process",
             f"  {'':<46} {'teamstudy':>10} {'1e79bd3':>12} {'ratio':>10}\n  {'':<46} {'ms':>10} {'ms':>12}"]
    for c in costs:
        then = REQUEST_COST_1E79BD3_MS.get(c.kind)
        label = f"{c.kind} ({c.count} requests, mean {c.mean_ms:.2f} ms)"
        if then:
            lines.append(f"  {label:<46} {c.median_ms:>10.3f} {then:>12.3f} {then / c.median_ms:>9.1f}x")
        else:
            lines.append(f"  {label:<46} {c.median_ms:>10.3f} {'':>12}")
    return lines


def run_bench(*, quick: bool = False, decisions: int = 1000) -> None:
    import warnings

    from scipy.sparse import SparseEfficiencyWarning

    # pymdptoolbox's own input check warns on every call; it says nothing about the figures.
    warnings.simplefilter("ignore", SparseEfficiencyWarning)
    mdptoolbox_mdp, mdptoolbox_util = _reference()
    sections = [bench_navigation(mdptoolbox_mdp)]
    if not quick:
        sections.append(bench_large(mdptoolbox_mdp, mdptoolbox_util))
    sections.append(bench_decisions(decisions))
    sections.append(bench_tower(mdptoolbox_mdp, mdptoolbox_util, quick=quick))
    sections.append(bench_tower_decisions(decisions))
    sections.append(bench_chaski(quick=quick))
    sections.append(bench_tercio(quick=quick))
    sections.append(bench_request_path(quick=quick))
    print("ratio = the reference's time / teamstudy's time (higher is better for teamstudy); the "
          "references: pymdptoolbox, the component-STN dispatcher, CP-SAT\n")
    print("\n\n".join("\n".join(s) for s in sections), flush=True)
