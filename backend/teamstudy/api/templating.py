"""The Jinja2 templates of the participant pages."""

from fastapi.templating import Jinja2Templates

from teamstudy.core.settings import REPO_ROOT

FRONTEND = REPO_ROOT / "frontend"
templates = Jinja2Templates(directory=str(FRONTEND / "templates"))
