"""Generated plans that have a complete execution (the ones ``compile_executive`` accepts)."""

from teamstudy.planning.chaski import compile_executive
from teamstudy.planning.errors import PlanningError
from teamstudy.planning.plan import EqualPartnersPlan
from teamstudy.planning.plan_generator import random_plan


def schedulable_plans(
    count: int, *, first_seed: int = 0, tries: int = 60, **kw
) -> list[EqualPartnersPlan]:
    """The first ``count`` schedulable plans among seeds ``first_seed, first_seed + 1, ...``."""
    out = []
    for seed in range(first_seed, first_seed + tries):
        plan = random_plan(seed, **kw)
        try:
            compile_executive(plan)
        except PlanningError:
            continue
        out.append(plan)
        if len(out) == count:
            break
    return out
