"""The report's exception."""

from __future__ import annotations

from ..errors import CampaignError


class ReportError(CampaignError):
    """A report cannot be made: a missing or invalid run folder, a bad templates folder, a
    template error (with its file and line), a malformed discussion file."""
