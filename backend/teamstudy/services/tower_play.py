"""Playing the tower task: time steps that begin with a press (or the idle timeout) and end with a
drop, both agents moving in each; the exhaustion meter; restarts.

A time step: at the press, in state s, the robot decides (C_A from the pressed block) and the page
animates its move; at the drop (sent at pointer-up, while the robot's animation may still play) the
server applies the participant's move (an illegal drop, or a release without moving, is idle), then
the robot's if it is still legal (otherwise it is void), adds ``rate x charged seconds`` to the meter
(the charge is the participant's own effort only: see ``pacing.charge_drag``), and, if the meter
reached its limit without the tower built, starts the tower over.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from sqlalchemy.orm import Session

from teamstudy.db.models import StudySession, Trial
from teamstudy.core.clock import now_ms
from teamstudy.services.errors import InvalidRequest
from teamstudy.services.step_log import record_step
from teamstudy.study.runtime import StudyRuntime
from teamstudy.tasks.tower.pacing import DropInput, add_exhaustion, charge_drag, keyboard_ms
from teamstudy.tasks.tower.rules import MOVE_AREAS, TowerState, move_distance, parse_action

__all__ = ["AREAS", "begin", "drop", "measures", "press", "tower_state"]

AREAS = ("storage", "prep", "table")


def tower_state(trial: Trial) -> TowerState:
    return TowerState.from_json(trial.task_state or {"table": [], "prep": []})


def begin(trial: Trial) -> None:
    trial.task_state = {
        "table": [], "prep": [], "exhaustion": 0.0, "restarts": 0, "reward": 0.0,
        "built": False, "failed": False, "human_moves": 0, "robot_moves": 0, "void_moves": 0,
        "pending": None,
    }


def _move_event(actor: str, action: str, state: TowerState, **extra: Any) -> dict[str, Any]:
    parsed = parse_action(action)
    if parsed is None:
        return {"actor": actor, "action": action, "block": None, "from": None, "to": None, **extra}
    move, block = parsed
    origin, target = MOVE_AREAS[move]
    return {"actor": actor, "action": action, "block": block, "from": origin, "to": target, **extra}


def press(
    runtime: StudyRuntime, trial: Trial, step_index: int, block: int | None, conflict: Any,
) -> dict[str, Any]:
    """Begin a time step: the robot decides now, in the current state; returns its planned move.

    Pressing again for the step already under way, with the same block, returns the same plan.
    """
    data = dict(trial.task_state or {})
    if step_index != trial.next_step:
        raise conflict(f"expected step {trial.next_step}, got {step_index}")
    n_blocks = runtime.task.spec.n_blocks  # type: ignore[union-attr]
    if block is not None and not 0 <= block < n_blocks:
        raise InvalidRequest(f"unknown block {block}; blocks are 0 to {n_blocks - 1}")
    state = tower_state(trial)
    pending = data.get("pending")
    if pending is not None:
        if pending["block"] != block:
            raise conflict("a time step is already under way with another block")
        return _move_event("robot", pending["decision"]["chosen"], state)
    agent = runtime.agents[trial.condition]
    decision = agent.decide_simultaneous(state, np.array(trial.belief), block)
    data["pending"] = {
        "block": block,
        "press_ms": now_ms(),
        "started_by": "press" if block is not None else "idle_timeout",
        "decision": decision.to_json(),
    }
    trial.task_state = data
    return _move_event("robot", decision.chosen, state)


def _human_action(runtime: StudyRuntime, state: TowerState, block: int | None, to: str | None) -> str:
    """The participant's move: the pressed block's legal move into ``to``, else idle."""
    if block is None or to is None:
        return "idle"
    for action in runtime.task.block_moves(state, block):  # type: ignore[union-attr]
        parsed = parse_action(action)
        assert parsed is not None
        if MOVE_AREAS[parsed[0]] == (state.area_of(block), to):
            return action
    return "idle"


def drop(
    db: Session, session: StudySession, runtime: StudyRuntime, trial: Trial, *,
    step_index: int, block: int | None, to: str | None, drag_ms: int | None, conflict: Any,
    held_ms: int | None = None, input: DropInput = "pointer",
) -> tuple[bool, list[dict[str, Any]]]:
    """End the time step under way; returns (trial over, events).

    ``held_ms`` is the pointer-down to pointer-up time the page measured; ``drag_ms`` the duration a
    simulation client gives in place of the server's clock; ``input`` how the drop was made. The
    human row's details keep every raw figure beside the charge (see DragCharge). A page can only
    lower its charge with ``held_ms``; ``server_ms`` stays in the export beside it.
    """
    data = dict(trial.task_state or {})
    if step_index != trial.next_step:
        raise conflict(f"expected step {trial.next_step}, got {step_index}")
    pending = data.get("pending")
    if pending is None:
        raise conflict("no time step is under way: press a block first")
    if block != pending["block"]:
        raise InvalidRequest(f"the drop names block {block} but the press was block {pending['block']}")
    if to is not None and to not in AREAS:
        raise InvalidRequest(f"unknown area {to!r}; areas are {', '.join(AREAS)}")
    if drag_ms is not None and not session.simulated:
        raise InvalidRequest("drag_ms is accepted from simulated participants only")
    if held_ms is not None and (block is None or input != "pointer"):
        raise InvalidRequest("held_ms is the hold of a pointer drag: it needs a pressed block and input 'pointer'")
    if input == "keyboard" and block is None:
        raise InvalidRequest("a keyboard drop needs the block that was picked")
    if input == "resume" and to is not None:
        # A resumed step is the page ending a step it lost (a reload): it moves nothing, so it
        # charges nothing; a move under that name would be a free move.
        raise InvalidRequest("a resumed step (input 'resume') ends without a move: 'to' must be null")
    task, pacing, spec = runtime.task, runtime.task.pacing, runtime.task.spec  # type: ignore[union-attr]
    state = tower_state(trial)
    human_action = _human_action(runtime, state, block, to)
    server_ms = max(0, now_ms() - int(pending["press_ms"]))
    by_keys = None
    if input == "keyboard" and block is not None:
        by_keys = keyboard_ms(spec.size_units(block), move_distance(spec, human_action), pacing.speed_cap)
    charge = charge_drag(pressed=block is not None, input=input, server_ms=server_ms, page_ms=held_ms,
                         sim_ms=drag_ms, keyboard_ms=by_keys, cap_ms=pacing.cap_ms)
    before = float(data["exhaustion"])
    exhaustion = add_exhaustion(before, charge.charged_ms / 1000.0, pacing.exhaustion_rate)

    after_human = task.successor(state, human_action)  # type: ignore[arg-type]
    robot_action = pending["decision"]["chosen"]
    void = not task.is_legal(after_human, robot_action)  # type: ignore[union-attr]
    after_robot = after_human if void else task.successor(after_human, robot_action)  # type: ignore[arg-type]
    step_reward = task.reward(state, trial.goal)  # type: ignore[union-attr]
    built = after_robot.table == spec.tower(trial.goal)
    restart = not built and exhaustion >= pacing.exhaustion_limit

    n = spec.n_blocks
    record_step(
        db, trial, actor="human", before=state.to_json(n), action=human_action,
        after=after_human.to_json(n), reward=step_reward,
        details={
            "pressed_block": block, "started_by": pending["started_by"], "drop": to,
            **charge.to_json(), "exhaustion_after": exhaustion, "restart": restart,
        },
    )
    record_step(
        db, trial, actor="robot", before=after_human.to_json(n), action=robot_action,
        after=after_robot.to_json(n), reward=spec.goal_reward if built else 0.0,
        decision=pending["decision"], details={"void": void},
    )
    trial.next_step += 1
    if not runtime.config.agent.robot_knows_goal:
        agent = runtime.agents[trial.condition]
        trial.belief = agent.update_belief(state, after_human, np.array(trial.belief)).tolist()

    data["reward"] = float(data["reward"]) + step_reward + (spec.goal_reward if built else 0.0)
    data["human_moves"] = int(data["human_moves"]) + (human_action != "idle")
    data["robot_moves"] = int(data["robot_moves"]) + (robot_action != "idle" and not void)
    data["void_moves"] = int(data["void_moves"]) + void
    data["pending"] = None
    final = TowerState.initial() if restart else after_robot
    data["table"], data["prep"] = list(final.table), sorted(final.prep)
    data["exhaustion"] = 0.0 if restart else exhaustion
    data["restarts"] = int(data["restarts"]) + restart
    data["built"] = built
    data["failed"] = not built and trial.next_step >= pacing.step_cap
    trial.task_state = data
    events = [
        _move_event("human", human_action, state, drop=to, charged_ms=charge.charged_ms,
                    exhaustion_added=exhaustion - before, exhaustion_after=exhaustion),
        _move_event("robot", robot_action, after_human, void=void),
    ]
    if restart:
        events.append({"actor": "system", "action": "restart"})
    return built or data["failed"], events


def measures(trial: Trial) -> None:
    data = trial.task_state or {}
    trial.status = "succeeded" if data.get("built") else "failed"
    trial.reward = float(data.get("reward", 0.0))
    trial.human_moves = int(data.get("human_moves", 0))
    trial.robot_moves = int(data.get("robot_moves", 0))
    trial.exhaustion = float(data.get("exhaustion", 0.0))
    trial.restarts = int(data.get("restarts", 0))
    trial.path_length = trial.next_step  # time steps
