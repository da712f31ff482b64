"""The title page and the introduction: the run's facts (where its results come from, how
many tests, the files changed after it) and the campaign's dates."""

from __future__ import annotations

import datetime as _dt


def run_facts(run) -> dict:
    """What the title page and the introduction say of the run (``run`` in the templates)."""
    created = run.manifest.get("created") or ""
    return {
        "folder": run.folder.name,
        "source": run.source,
        "source_text": "bench recordings" if run.source != "sim" else "simulation",
        "created": created[:10],
        "tests": len(run.test_numbers),
        "all_tests": len(run.plan.tests),
        # files changed after the run (checksums against the manifest's), by their names
        "integrity": [w.replace(f"{run.folder}/", "") for w in run.warnings],
    }


def dates(plan) -> dict:
    """The campaign's first and last days and the report's date, ISO (``dates``)."""
    c = plan.campaign
    end_date = c.start_date + _dt.timedelta(days=c.days - 1)
    return {"start": c.start_date.isoformat(), "end": end_date.isoformat(),
            "report": _dt.date.today().isoformat()}
