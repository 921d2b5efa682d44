"""Persistence: SQLAlchemy models and the engine/session factory (used by services and api only)."""
