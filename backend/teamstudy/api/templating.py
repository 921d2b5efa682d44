"""The Jinja2 templates of the participant pages."""

from fastapi.templating import Jinja2Templates

from teamstudy.core.settings import REPO_ROOT
from teamstudy.core.text_fields import FREE_TEXT_MAX

FRONTEND = REPO_ROOT / "frontend"
templates = Jinja2Templates(directory=str(FRONTEND / "templates"))
# The forms' maxlength comes from the same declared maxima the server enforces.
templates.env.globals["limits"] = {"free_text": FREE_TEXT_MAX}
