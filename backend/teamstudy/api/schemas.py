"""Request bodies of the participant API."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from teamstudy.core.worker_identity import normalized_id
from teamstudy.core.text_fields import ANSWERS_MAX, FreeText, ItemId, Name, RecruitmentId, Token

__all__ = ["NewSession", "PageAnswers", "SERVER_FIELDS"]


# The fields of NewSession that belong to the server: only a client sending the simulation key
# (the X-Simulation-Key header) may set them.
SERVER_FIELDS = ("participant_id", "simulated", "seed")


class NewSession(BaseModel):
    """A new participant. A worker id already seen resumes its session only with ``resume_token``
    or the platform ids of the entry that created it (MTurk: ``assignment_id`` and ``hit_id``;
    Prolific: ``prolific_study_id`` and ``prolific_session_id``)."""

    model_config = ConfigDict(extra="forbid", strict=True)  # "1", 1.0 and true are not 1

    condition: Name | None = Field(None, description="pilot servers only: the condition to assign")
    worker_id: RecruitmentId | None = None
    platform: Literal["mturk", "prolific", "link"] = "link"
    assignment_id: RecruitmentId | None = None
    hit_id: RecruitmentId | None = None
    prolific_study_id: RecruitmentId | None = None
    prolific_session_id: RecruitmentId | None = None
    resume_token: Token | None = None
    participant_id: Name | None = Field(None, description="simulation clients only")
    simulated: bool = Field(False, description="simulation clients only")
    seed: int | None = Field(None, ge=0, lt=2**48, description="simulation clients only")

    @model_validator(mode="after")
    def _platform_spelling(self) -> NewSession:
        """MTurk and Prolific ids in their one spelling (core/worker_identity.py)."""
        try:
            for name in ("worker_id", "assignment_id", "hit_id", "prolific_study_id", "prolific_session_id"):
                value = getattr(self, name)
                if value is not None:
                    setattr(self, name, normalized_id(self.platform, value))
        except ValueError as exc:
            raise ValueError(f"{name} {exc}") from None
        return self

    def entry_params(self) -> dict[str, str]:
        """The platform ids under the names the platforms give them in a study link."""
        names = {"assignment_id": "assignmentId", "hit_id": "hitId",
                 "prolific_study_id": "STUDY_ID", "prolific_session_id": "SESSION_ID"}
        return {names[k]: v for k, v in self.model_dump(include=set(names)).items() if v}


class PageAnswers(BaseModel):
    """A form page's answers by item id (Likert items 1..points; ``choice``/``why``; ``age``/``gender``)."""

    model_config = ConfigDict(extra="forbid", strict=True)  # "1", 1.0 and true are not 1

    answers: dict[ItemId, FreeText] = Field({}, max_length=ANSWERS_MAX)


