"""Request bodies of the participant API."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

__all__ = ["ActionRequest", "NewSession"]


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
