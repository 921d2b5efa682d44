"""The analysis package's typed errors."""

from __future__ import annotations

__all__ = ["AnalysisError", "ExportFolderError", "TooFewData"]


class AnalysisError(Exception):
    """Base class: ``teamstudy analyze`` prints it as one line and exits non-zero."""


class ExportFolderError(AnalysisError):
    """The folder is not a ``teamstudy export`` folder, or holds no data of the study asked for."""


class TooFewData(AnalysisError):
    """A test cannot run on the data given (too few participants or conditions)."""
