"""The HTTP layer: FastAPI routers for participants and pages."""
