"""The robot teammates as a participant meets them: a name and a colour per condition of their
session, and the preference question's choices built from those names.

By default robots are named by the position in which the participant meets them (see
``schema.DEFAULT_ROBOTS`` for why never by condition); a study that names a robot for each
condition (``conditions[].robot``) gets those, whatever the order.
"""

from __future__ import annotations

from teamstudy.study.schema import DEFAULT_ROBOTS, NO_PREFERENCE, Robot, StudyConfig

__all__ = ["NO_PREFERENCE", "preference_choices", "robot_at", "teammates"]



def robot_at(position: int) -> Robot:
    """The default robot met in ``position`` (0 = first)."""
    if position < len(DEFAULT_ROBOTS):
        return DEFAULT_ROBOTS[position]
    color = DEFAULT_ROBOTS[position % len(DEFAULT_ROBOTS)].color
    return Robot(name=f"Robot {position + 1}", color=color)


def teammates(config: StudyConfig, order: list[str]) -> dict[str, Robot]:
    """The robot of each condition of a session whose conditions come in ``order``."""
    return {name: config.condition(name).robot or robot_at(k) for k, name in enumerate(order)}


def preference_choices(config: StudyConfig, order: list[str]) -> list[str]:
    """The post-study question's choices: the study's own, or the robots' names in the order the
    participant met them, then "No preference" (answer k = the k-th robot met)."""
    if config.post_study is not None and config.post_study.choices is not None:
        return list(config.post_study.choices)
    robots = teammates(config, order)
    return [robots[name].name for name in order] + [NO_PREFERENCE]
