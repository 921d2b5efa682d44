"""The TASC tower assembly task: both agents move blocks between storage, prep and a stacked table
(``tower-v1``)."""

from teamstudy.tasks.tower.rules import TowerSpec, TowerState
from teamstudy.tasks.tower.task import TowerTask

__all__ = ["TowerSpec", "TowerState", "TowerTask"]
