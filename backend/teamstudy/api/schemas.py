"""Request bodies of the participant API."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

__all__ = ["ActionRequest", "DropRequest", "NewSession", "PageAnswers", "PredictionRequest", "PressRequest"]


class NewSession(BaseModel):
    model_config = ConfigDict(extra="forbid")

    condition: str | None = None
    participant_id: str | None = Field(None, max_length=200)
    worker_id: str | None = Field(None, max_length=200)
    platform: Literal["mturk", "prolific", "link"] = "link"
    simulated: bool = False
    seed: int | None = Field(None, ge=0, lt=2**48)


class ActionRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")

    step_index: int = Field(ge=0, description="the step index this move is expected to take")
    action: str = Field(max_length=50)


class PressRequest(BaseModel):
    """A press on a block begins a tower time step; ``block: null`` is the idle timeout."""

    model_config = ConfigDict(extra="forbid")

    step_index: int = Field(ge=0)
    block: int | None = Field(None, ge=0)


class DropRequest(BaseModel):
    """The drop ends the time step: the pressed block and the area under it (null: no move)."""

    model_config = ConfigDict(extra="forbid")

    step_index: int = Field(ge=0)
    block: int | None = Field(None, ge=0)
    to: Literal["storage", "prep", "table"] | None = None
    drag_ms: int | None = Field(
        None, ge=0, le=600_000,
        description="simulated participants only: the drag's duration (real ones are timed by the server)",
    )


class PageAnswers(BaseModel):
    """A form page's answers by item id (Likert items 1..points; ``choice``/``why``; ``age``/``gender``)."""

    model_config = ConfigDict(extra="forbid")

    answers: dict[str, str] = {}


class PredictionRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")

    step_index: int = Field(ge=0, description="the robot move this prediction follows")
    goal: str = Field(max_length=100)
    confidence: int = Field(ge=1, le=5)
