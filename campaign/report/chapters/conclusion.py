"""The recommendations and the conclusion: the engineer's, from the run's discussion file."""

from __future__ import annotations

from ..discussion import Discussion, render_markdown


def closing_chapters(discussion: Discussion) -> dict:
    """The recommendations and the conclusion (``discussion`` in the templates), None when
    the discussion file leaves them empty."""
    return {
        "recommendations": render_markdown(discussion.recommendations)
        if discussion.recommendations.strip() else None,
        "conclusion": render_markdown(discussion.conclusion)
        if discussion.conclusion.strip() else None,
        "file": discussion.path.name,
    }
