"""Request bodies of the participant API."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

__all__ = ["ActionRequest", "DropRequest", "NewSession", "PressRequest"]


class NewSession(BaseModel):
    model_config = ConfigDict(extra="forbid")

    condition: str | None = None
    participant_id: str | None = Field(None, max_length=200)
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
