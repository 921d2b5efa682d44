"""The links a researcher gives each platform for a study."""

from __future__ import annotations

from teamstudy.study.schema import StudyConfig

__all__ = ["study_links"]

PROLIFIC_QUERY = "PROLIFIC_PID={{%PROLIFIC_PID%}}&STUDY_ID={{%STUDY_ID%}}&SESSION_ID={{%SESSION_ID%}}"


def study_links(study: StudyConfig, base_url: str) -> dict[str, str]:
    """Direct (lab) link, MTurk ExternalQuestion URL, Prolific study URL and completion URL."""
    base = f"{base_url.rstrip('/')}/s/{study.id}"
    links = {
        "direct": base,
        "mturk_external_question": base,
        "prolific_study_url": f"{base}?{PROLIFIC_QUERY}",
    }
    if study.recruitment.prolific_completion_url:
        links["prolific_completion_url"] = study.recruitment.prolific_completion_url
    return links
