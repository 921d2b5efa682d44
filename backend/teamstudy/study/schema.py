"""The pydantic schema of a study YAML file.

Only what the navigation studies need so far; the study-manager issue extends it (page sequence,
surveys, exclusions, recruitment).
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

__all__ = [
    "AgentConfig", "Assignment", "Condition", "Consent", "Demographics", "Exclusions", "LikertItem",
    "PostStudy", "Questionnaire", "Recruitment", "SolverConfig", "StudyConfig", "TaskConfig",
    "WeightsConfig",
]

WEIGHT_SUM_TOLERANCE = 0.01
SLUG = r"^[a-z0-9][a-z0-9_-]*$"


class StrictModel(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class WeightsConfig(StrictModel):
    value: float = Field(ge=0, le=1)
    effort: float = Field(ge=0, le=1)
    legibility: float = Field(ge=0, le=1)

    @model_validator(mode="after")
    def _sum_to_one(self) -> WeightsConfig:
        total = self.value + self.effort + self.legibility
        if abs(total - 1.0) > WEIGHT_SUM_TOLERANCE:
            raise ValueError(f"weights must sum to 1 (got {total:g})")
        return self


class Condition(StrictModel):
    name: str = Field(pattern=SLUG)
    label: str = ""
    weights: WeightsConfig


class SolverConfig(StrictModel):
    method: Literal["value_iteration", "policy_iteration"] = "value_iteration"
    discount: float = Field(0.9, gt=0, lt=1)
    epsilon: float = Field(0.01, gt=0)
    max_iter: int = Field(1000, gt=0)


class AgentConfig(StrictModel):
    type: Literal["tasc"] = "tasc"
    # Pr[E|a] per action or per kind (gridworld); the tower computes it from sizes and distances.
    effort: dict[str, float] | None = None
    solver: SolverConfig = SolverConfig()
    robot_knows_goal: bool = False


class TaskConfig(StrictModel):
    type: Literal["gridworld-v1", "tower-v1"]
    params: dict[str, Any]
    participant_knows_goal: bool = True


class TrialsConfig(StrictModel):
    goal_order: Literal["random", "yaml"] = "random"
    # Practice trials with random goals; their data are kept and marked ``practice``. By default
    # once, before the first condition (with its robot); ``each``: before every condition.
    practice_trials: int = Field(0, ge=0, le=10)
    practice_before: Literal["first", "each"] = "first"


class LikertScale(StrictModel):
    points: int = Field(5, ge=2, le=11)
    labels: list[str] = ["Strongly disagree", "Disagree", "Neither agree nor disagree", "Agree",
                         "Strongly agree"]

    @model_validator(mode="after")
    def _labels_fit(self) -> LikertScale:
        if len(self.labels) != self.points:
            raise ValueError(f"{len(self.labels)} labels for a {self.points}-point scale")
        return self


class LikertItem(StrictModel):
    id: str = Field(pattern=SLUG)
    text: str
    subscale: str | None = None
    reverse: bool = False
    # An attention check: the one acceptable answer (1-based scale point); it scores no subscale.
    attention_answer: int | None = Field(None, ge=1)


class Questionnaire(StrictModel):
    """A Likert questionnaire given after each condition (the paper's Table I, adapted per task)."""

    title: str = "About the robot teammate"
    intro: str = ""
    scale: LikertScale = LikertScale()
    items: list[LikertItem] = Field(min_length=1)

    @model_validator(mode="after")
    def _check_items(self) -> Questionnaire:
        ids = [i.id for i in self.items]
        if len(set(ids)) != len(ids):
            raise ValueError("item ids must be unique")
        for item in self.items:
            if item.attention_answer is not None and item.attention_answer > self.scale.points:
                raise ValueError(f"item {item.id}: attention_answer {item.attention_answer} is off the scale")
        return self


class PostStudy(StrictModel):
    """The within-subjects preference question: which teammate, and why (choice + free text)."""

    question: str = "Out of the two robot teammate programs, which one do you prefer? Why?"
    choices: list[str] = ["The first robot", "The second robot", "No preference"]


class Demographics(StrictModel):
    ask_age: bool = True
    genders: list[str] = ["Female", "Male", "Non-binary", "Prefer to self-describe",
                          "Prefer not to answer"]


class Consent(StrictModel):
    title: str = "Consent to take part"
    paragraphs: list[str] = Field(min_length=1)
    agree_label: str = "I agree to take part"


class Assignment(StrictModel):
    per_cell: int = Field(50, ge=1, description="target sample per cell")
    lease_minutes: float = Field(30, gt=0, description="an unfinished session holds its cell this long")
    counterbalance: Literal["permutations", "latin_square"] = "permutations"


class Recruitment(StrictModel):
    platform: Literal["mturk", "prolific", "link"] = "link"
    payment: str = ""
    prolific_completion_url: str | None = None
    # Studies sharing a group count a worker once (a pilot and its main run, an MTurk and a
    # Prolific run of one study); default: the study's own id.
    group: str | None = None


class Exclusions(StrictModel):
    first_session_only: bool = True
    incomplete_questionnaire: bool = True
    straight_lining: bool = True
    attention_check: bool = True
    final_prediction_wrong: bool = False
    max_human_moves_per_trial: int | None = None


class StudyConfig(StrictModel):
    id: str = Field(pattern=SLUG)
    title: str
    description: str = ""
    instructions: list[str] = []
    design: Literal["between", "within"]
    task: TaskConfig
    agent: AgentConfig
    conditions: list[Condition] = Field(min_length=1)
    trials: TrialsConfig = TrialsConfig()
    consent: Consent | None = None
    questionnaire: Questionnaire | None = None
    post_study: PostStudy | None = None
    demographics: Demographics | None = None
    debrief: str = "Thank you for taking part."
    # Nav 2: after every robot move the participant predicts its goal and rates confidence.
    predict_robot_goal: bool = False
    # The page sequence, in order. ``conditions`` stands for every condition's practice, trials and
    # questionnaire; the completion page (with the debrief) always comes last. Default: every
    # configured section in this order.
    pages: list[Literal["consent", "instructions", "conditions", "post_study", "demographics"]] = [
        "consent", "instructions", "conditions", "post_study", "demographics",
    ]
    assignment: Assignment = Assignment()
    recruitment: Recruitment = Recruitment()
    exclusions: Exclusions = Exclusions()
    notes: list[str] = []

    @field_validator("conditions")
    @classmethod
    def _unique_names(cls, conditions: list[Condition]) -> list[Condition]:
        names = [c.name for c in conditions]
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            raise ValueError(f"condition names must be unique (repeated: {', '.join(dupes)})")
        return conditions

    @model_validator(mode="after")
    def _design_fits(self) -> StudyConfig:
        if self.design == "within" and len(self.conditions) < 2:
            raise ValueError("a within-subjects design needs at least two conditions")
        if self.predict_robot_goal and self.task.type != "gridworld-v1":
            raise ValueError("predict_robot_goal applies to the navigation task only")
        if self.recruitment.platform == "prolific" and not self.recruitment.prolific_completion_url:
            raise ValueError("recruitment.prolific_completion_url is required for Prolific")
        return self

    @model_validator(mode="after")
    def _pages_fit(self) -> StudyConfig:
        if len(set(self.pages)) != len(self.pages):
            raise ValueError("pages: each page may appear once")
        if "conditions" not in self.pages:
            raise ValueError("pages: 'conditions' (the trials) is required")
        return self

    @property
    def group(self) -> str:
        return self.recruitment.group or self.id

    @model_validator(mode="after")
    def _effort_where_needed(self) -> StudyConfig:
        if self.task.type == "gridworld-v1" and self.agent.effort is None:
            raise ValueError("agent.effort is required for gridworld-v1 (Pr[E|a] per action kind)")
        if self.task.type == "tower-v1" and self.agent.effort is not None:
            raise ValueError("agent.effort is not used by tower-v1: effort comes from block sizes and distances")
        return self

    def condition(self, name: str) -> Condition:
        for c in self.conditions:
            if c.name == name:
                return c
        raise KeyError(name)
