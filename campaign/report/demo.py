"""The embedded demo: the example plan run on the simulator and on its bundled bench
recordings, the bench run validated and its model exported as HYGOV, and both reports
rendered (what a new user starts with)."""

from __future__ import annotations

import dataclasses
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import CampaignError
from ..progress import Progress, prefixed


@dataclass
class DemoOutput:
    """The demo's folder, its runs by source (``sim``, ``bench``), their reports, the bench
run's validation (``validation.json``'s content) and its export (``export.json``'s)."""

    folder: Path
    plan: Path
    runs: dict = field(default_factory=dict)
    reports: dict = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    validation: dict | None = None
    export: dict | None = None


def example_plan() -> Path:
    """The bundled example plan (``campaign.examples``, or the checkout's ``plans/``)."""
    try:
        from importlib import resources

        return Path(str(resources.files("campaign.examples") / "example.yaml"))
    except ModuleNotFoundError:  # pragma: no cover
        return Path(__file__).resolve().parents[2] / "plans" / "example.yaml"


def run_demo(out_dir=None, progress: Progress | None = None,
             templates_dir=None, plan: Path | None = None) -> DemoOutput:
    """Run the example plan on the simulator and on the bench recordings, render both reports.

    Parameters
    ----------
    out_dir : path, optional
        Folder to create (must not exist): ``<out>/sim`` and ``<out>/bench`` are the runs,
        each with its ``report.pdf``. ``runs/demo-<time>`` if absent.
    plan : path, optional
        The plan to run instead of the bundled example.
    progress : callable(stage, done, total, item), optional
        Told the stages of the two runs and the two reports, each stage named after its
        part: ``"sim run: Simulating"``, ``"bench report: Figures"`` (see
        :mod:`campaign.progress`).

    Raises
    ------
    CampaignError
        If the folder exists, or a run or a report fails.
    """
    from ..runner import default_run_folder, run_plan
    from .render import render_report

    plan = Path(plan) if plan is not None else example_plan()
    folder = Path(out_dir) if out_dir is not None else default_run_folder("demo")
    if folder.exists():
        raise CampaignError(f"{folder}: exists already; the demo never overwrites, choose "
                            "another --out")
    # everything is written under a hidden name and renamed at the end: a failure leaves
    # nothing behind
    from ..run_folder import partial_name, remove_stale_partials

    if folder.parent.is_dir():
        remove_stale_partials(folder.parent)  # of earlier demos killed hard
    tmp = partial_name(folder)
    out = DemoOutput(folder, plan)
    try:
        for source in ("sim", "bench"):
            out.runs[source] = run_plan(plan, out=tmp / source, source=source,
                                        progress=prefixed(progress, f"{source} run: "))
        # the bench run is validated before its report, so that the report has its
        # validation chapter (what the simulation gets wrong, the extended model)
        from ..validation.validate import validate_run

        out.validation = validate_run(tmp / "bench",
                                      progress=prefixed(progress, "bench validation: "))
        # and the validated model handed over as PSS/E, PSLF and CIM HYGOV records
        from ..export.export import export_run

        out.export = export_run(tmp / "bench", model="hygov",
                                progress=prefixed(progress, "bench export: "))
        for source, summary in out.runs.items():
            out.reports[source] = render_report(summary.folder, templates_dir=templates_dir,
                                                progress=prefixed(progress, f"{source} report: "))
        folder.parent.mkdir(parents=True, exist_ok=True)
        tmp.rename(folder)
        _moved(tmp / "bench", folder / "bench", out.validation, "validation.json")
        _moved(tmp / "bench", folder / "bench", out.export, "export/export.json")
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    out.runs = {k: dataclasses.replace(v, folder=folder / k) for k, v in out.runs.items()}
    out.reports = {k: dataclasses.replace(v, pdf=folder / k / v.pdf.name,
                                          discussion=folder / k / v.discussion.name)
                   for k, v in out.reports.items()}
    return out


def _moved(old: Path, new: Path, result: dict, name: str) -> None:
    """A result's record of where it was written (``result`` and the file ``name`` in
    ``new``), after the demo's folder got its final name."""
    import json

    from ..results_io import dumps

    def moved(x):
        if isinstance(x, str):
            return x.replace(str(old), str(new), 1) if x.startswith(str(old)) else x
        if isinstance(x, list):
            return [moved(v) for v in x]
        return x

    path = new / name
    data = json.loads(path.read_text())
    for key in ("run", "files", "folder", "extended_plan"):
        if key in data:
            data[key] = moved(data[key])
        if key in result:
            result[key] = moved(result[key])
    path.write_text(dumps(data))
