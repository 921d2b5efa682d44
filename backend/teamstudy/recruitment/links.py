"""The links a researcher gives each platform for a study."""

from __future__ import annotations

from urllib.parse import urlsplit

from teamstudy.core.allowed_urls import is_loopback

from teamstudy.recruitment.errors import InsecureURL
from teamstudy.study.schema import StudyConfig

__all__ = ["direct_link", "is_loopback", "platform_links", "require_https", "study_links"]

PROLIFIC_QUERY = "PROLIFIC_PID={{%PROLIFIC_PID%}}&STUDY_ID={{%STUDY_ID%}}&SESSION_ID={{%SESSION_ID%}}"


def require_https(url: str, *, what: str) -> None:
    """Refuse a URL that a platform's participants would open over plain http.

    http stays allowed on a loopback host, where a researcher tries the flow on their own machine.

    Raises
    ------
    InsecureURL
        For any other scheme than https, unless the URL is http on a loopback host.
    """
    scheme = urlsplit(url).scheme
    if scheme == "https" or (scheme == "http" and is_loopback(url)):
        return
    host = urlsplit(url).hostname or url
    raise InsecureURL(
        f"{what} need an https base URL (got {url}; plain http is only for 127.0.0.1 or "
        f"localhost): use --base-url https://{host}"
    )


def direct_link(study: StudyConfig, base_url: str) -> str:
    """The study's own link, for a lab or a pilot (any scheme the researcher's network serves)."""
    scheme = urlsplit(base_url).scheme
    if scheme not in ("http", "https") or not urlsplit(base_url).hostname:
        raise InsecureURL(
            f"the base URL must look like https://study.example.org (got {base_url!r})")
    return f"{base_url.rstrip('/')}/s/{study.id}"


def platform_links(study: StudyConfig, base_url: str) -> dict[str, str]:
    """MTurk ExternalQuestion URL, Prolific study URL and completion URL; https only (see
    ``require_https``)."""
    base = direct_link(study, base_url)
    require_https(base_url, what="the MTurk and Prolific links")
    links = {"mturk_external_question": base, "prolific_study_url": f"{base}?{PROLIFIC_QUERY}"}
    if study.recruitment.prolific_completion_url:
        links["prolific_completion_url"] = study.recruitment.prolific_completion_url
    return links


def study_links(study: StudyConfig, base_url: str) -> dict[str, str]:
    """Direct (lab) link, MTurk ExternalQuestion URL, Prolific study URL and completion URL.

    Raises
    ------
    InsecureURL
        When the base URL is plain http on a host other than this machine.
    """
    return {"direct": direct_link(study, base_url), **platform_links(study, base_url)}
