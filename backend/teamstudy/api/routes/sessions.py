"""The participant API: the browser sends intentions, the server validates, applies and stores.

Each route returns its reply as a FastJSONResponse (``response_model`` documents it): no second
validation pass over a reply the service built.
"""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Path, status

from teamstudy.api.responses import FastJSONResponse, api_errors
from teamstudy.api.deps import SIMULATION_KEY_HEADER, CatalogDep, DbDep, SettingsDep, SimulationClientDep
from teamstudy.api.schemas import SERVER_FIELDS, NewSession, PageAnswers
from teamstudy.services import sessions
from teamstudy.services.trial_play import EventBody
from teamstudy.services.errors import Forbidden, InvalidRequest

router = APIRouter(prefix="/api", tags=["participant"])


@router.post("/studies/{study_id}/sessions", status_code=status.HTTP_201_CREATED,
             responses=api_errors(403, 404, 410), response_model=dict[str, Any])
def create_session(
    study_id: str, body: NewSession, db: DbDep, catalog: CatalogDep, settings: SettingsDep,
    simulation_client: SimulationClientDep,
) -> FastJSONResponse:
    if body.condition is not None and not settings.allow_condition_override:
        raise InvalidRequest("this server assigns conditions itself (it is not a pilot server)")
    # A field at its default (None, or simulated: false) sets nothing; seed 0 is a choice.
    set_by_client = [f for f in SERVER_FIELDS if getattr(body, f) is not None and getattr(body, f) is not False]
    if set_by_client and not simulation_client:
        raise Forbidden(f"{', '.join(set_by_client)}: set by the server; only a client sending the "
                        f"simulation key ({SIMULATION_KEY_HEADER}) may choose them")
    return FastJSONResponse(sessions.create_session(
        db, catalog, study_id, condition=body.condition, participant_id=body.participant_id,
        worker_id=body.worker_id, platform=body.platform, simulated=body.simulated, seed=body.seed,
        entry_params=body.entry_params(), resume_token=body.resume_token,
    ), status_code=status.HTTP_201_CREATED)


@router.get("/sessions/{session_id}", responses=api_errors(404), response_model=dict[str, Any])
def get_session(session_id: str, db: DbDep, catalog: CatalogDep) -> FastJSONResponse:
    return FastJSONResponse(sessions.get_session_view(db, catalog, session_id, seen=True))


@router.post("/sessions/{session_id}/trials/{trial_index}/start", responses=api_errors(403, 404, 409), response_model=dict[str, Any])
def start_trial(session_id: str, trial_index: Annotated[int, Path(ge=0, le=10_000)], db: DbDep, catalog: CatalogDep) -> FastJSONResponse:
    return FastJSONResponse(sessions.start_trial(db, catalog, session_id, trial_index))


@router.post("/sessions/{session_id}/events", responses=api_errors(403, 404, 409), response_model=dict[str, Any])
def post_event(session_id: str, body: EventBody, db: DbDep, catalog: CatalogDep,
               simulation_client: SimulationClientDep) -> FastJSONResponse:
    """A participant event of the running trial; its ``type`` says which (each task registers its
    own events: see the body's variants).

    The reply: while the trial goes on, only what changed, ``{"session_id", "status": "playing",
    "scope": "trial", "trial": ..., "events": ...}``, to merge into the view the page holds; when
    the event ends the trial, the whole view (no ``scope``), as ``GET /api/sessions/{id}`` gives it."""
    given = [f for f in type(body).simulation_only if getattr(body, f) is not None]
    if given and not simulation_client:
        raise Forbidden(f"{', '.join(given)}: the server times participants; only a client sending "
                        f"the simulation key ({SIMULATION_KEY_HEADER}) may give it")
    return FastJSONResponse(sessions.apply_event(db, catalog, session_id, body))


@router.post("/sessions/{session_id}/pages/{page_index}", responses=api_errors(403, 404, 409), response_model=dict[str, Any])
def submit_page(session_id: str, page_index: Annotated[int, Path(ge=0, le=10_000)], body: PageAnswers, db: DbDep, catalog: CatalogDep) -> FastJSONResponse:
    return FastJSONResponse(sessions.submit_page(db, catalog, session_id, page_index, body.answers))
