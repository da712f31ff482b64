"""Exceptions of the library. Only the CLI catches them and prints one line."""


class CampaignError(ValueError):
    """Base class of every error caused by the user's input."""


class PlanError(CampaignError):
    """A plan file is malformed, incomplete or physically inconsistent."""


class SimulationError(CampaignError):
    """A simulation cannot be set up or run (unreachable operating point, unstable step)."""


class RunError(CampaignError):
    """A run folder cannot be written (it exists already, the disk refuses)."""


class RecordingError(CampaignError):
    """A bench recording is missing, corrupt, or does not fit its plan entry."""
