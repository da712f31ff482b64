"""Tests of the plan language (``campaign.plan``)."""
