"""The run folder: its layout, how it is written, and how it is read back with every check.

A run folder is what ``campaign run`` made, and what ``validate`` and ``report`` read::

    manifest.json          what was run: plan checksum, inputs, versions, bases, tests,
                           and the reports made from the run
    plan.yaml              the plan as run (its bytes)
    results.json           the analysis of every test
    tests/<N>/trace.csv    each test's trace
    inputs/...             copies of the files the plan names (recordings, disturbance
                           files), at their place relative to the plan: ``campaign run
                           RUN_DIR`` runs the folder again from them
    validation.json        ``campaign validate``; earlier ones kept as validation-<k>.json
    validation/<N>.csv     its overlays (validation-<k>/ for the earlier ones)
    discussion.md          the engineer's discussion (``campaign report``)
    drafts.md              the closing chapters' drafts (``campaign report``, rewritten each time)
    report.pdf             ``campaign report``
    figures/               its figures: figure-NN-<id>.svg, .png and .csv (the curves
                           drawn, with their units), replaced whole with the report

A folder received from someone else is read without trusting it: every path it names must
stay inside it, every file whose checksum the manifest holds is checked (a difference is a
warning, a malformed file an error naming the file and the key), and only what the tool
wrote itself is ever replaced.

The package follows that life: :mod:`.files` (the names and the small pieces), :mod:`.create`
(a folder written whole or not at all, the inputs copied), :mod:`.checks` and :mod:`.reading`
(read back with every check), :mod:`.history` (the manifest updated, earlier validations kept)
and :mod:`.reports` (the reports recorded, stale or the tool's own). Every name is importable
from here.
"""

from __future__ import annotations

from .create import copy_inputs, create_folder, default_run_folder
from .files import (
    INPUTS,
    MANIFEST,
    MAX_JSON_BYTES,
    PLAN_COPY,
    REQUIRED,
    RESULTS,
    VALIDATION,
    inside,
    now_iso,
    partial_name,
    read_json,
    remove_stale_partials,
    sha256_file,
    write_columns_csv,
    write_text_atomic,
)
from .history import keep_earlier_validation, update_manifest
from .reading import RunFolder, Trace, guard_read, open_run, read_trace
from .reports import (
    ASSETS_MARK,
    FIGURE_SUFFIXES,
    figures_folder,
    mark_stale_reports,
    own_assets,
    own_file,
    publish_figures,
    record_report,
    report_inputs,
    stale_reports,
)

__all__ = [
    "MANIFEST",
    "PLAN_COPY",
    "RESULTS",
    "VALIDATION",
    "INPUTS",
    "REQUIRED",
    "MAX_JSON_BYTES",
    "sha256_file",
    "now_iso",
    "remove_stale_partials",
    "partial_name",
    "write_text_atomic",
    "inside",
    "write_columns_csv",
    "read_json",
    "default_run_folder",
    "create_folder",
    "copy_inputs",
    "Trace",
    "read_trace",
    "RunFolder",
    "open_run",
    "guard_read",
    "update_manifest",
    "keep_earlier_validation",
    "report_inputs",
    "stale_reports",
    "mark_stale_reports",
    "publish_figures",
    "own_file",
    "ASSETS_MARK",
    "FIGURE_SUFFIXES",
    "figures_folder",
    "own_assets",
    "record_report",
]
