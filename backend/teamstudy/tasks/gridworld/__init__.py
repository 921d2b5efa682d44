"""The TASC navigation task: two agents take turns moving one car on a grid (``gridworld-v1``)."""

from teamstudy.tasks.gridworld.rules import ACTIONS, Cell, GridSpec, GridTrial
from teamstudy.tasks.gridworld.task import GridworldTask

__all__ = ["ACTIONS", "Cell", "GridSpec", "GridTrial", "GridworldTask"]
