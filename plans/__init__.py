"""Bundled example plans and bench recordings (installed as ``campaign.examples``)."""
