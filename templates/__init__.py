"""Default report templates (installed as ``campaign.templates``)."""
