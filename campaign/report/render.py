"""Render in steps: the context from the run, the figures, the HTML, the PDF.

* Templates are ``*.html.j2`` files loaded with ``autoescape=True`` and ``StrictUndefined``
  from a search path: the user's folder (``--templates DIR``) first, then the defaults of
  ``campaign.templates``. Any template or stylesheet of the user's folder replaces the
  default of the same name; the others fall back to the defaults.
* The stylesheet is ``report.css`` (``planning.css`` for the planning), followed by
  ``custom.css`` when the search path has one (small company changes without copying the
  whole stylesheet).
* The PDF is written by weasyprint with a ``base_url`` (the folder of the figures) and a URL
  fetcher that refuses everything but local files inside the run folder, the templates'
  folders and the report's own figures.
* Every figure is drawn once and saved as ``figure-NN-<id>.svg`` (what the PDF shows),
  ``.png`` and ``.csv`` (the curves it plots, with their units); with the PDF, they replace
  the folder ``figures/`` beside it (``<stem>-figures/`` beside another PDF name) whole,
  and the manifest lists them. A failed report leaves the earlier figures as they were.
  The figure files are written by :mod:`.figure_files`; the contents and the list of tables
  are read from the first render by :mod:`.contents`.
"""

from __future__ import annotations

import mimetypes
import os
import shutil
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import unquote, urlparse

from ..progress import Progress, no_progress
from .contents import headings, numbered_tables
from .errors import ReportError
from .figure_files import assign_files, make_figures, wait_png
from .formatting import fmt_expected, fmt_fixed, fmt_value

STYLESHEET = "report.css"
CUSTOM_STYLESHEET = "custom.css"


@dataclass(frozen=True)
class ReportOutput:
    """What a render produced.

    Attributes
    ----------
    pdf : Path
        The PDF written.
    html : Path or None
        The intermediate HTML, when kept (``keep_html``); its figures are in the folder
        ``<pdf stem>_files`` beside it.
    discussion : Path or None
        The run's discussion file (None for the planning).
    pages : int
        Pages of the PDF.
    figures : int
        Figures in the document.
    seconds : float
        Wall time of the render [s].
    warnings : list of str
        What the run folder's checks found (a file edited after the run, stale reports).
    figures_folder : Path or None
        The folder of the report's figures (each as SVG, PNG and the CSV of its curves):
        ``figures/`` beside ``report.pdf``, ``<stem>-figures/`` beside another PDF.
    """

    pdf: Path
    html: Path | None
    discussion: Path | None
    pages: int
    figures: int
    seconds: float = 0.0
    warnings: list = field(default_factory=list)
    figures_folder: Path | None = None


def default_templates_dir() -> Path:
    """The default templates: the source tree's ``templates/`` beside the package when there
    is one (a checkout, or a second worktree of an editable install, renders its own), else
    the package data ``campaign.templates``."""
    source = Path(__file__).resolve().parents[2] / "templates"
    if (source / "report.html.j2").is_file():
        return source
    try:
        from importlib import resources

        return Path(str(resources.files("campaign.templates")))
    except ModuleNotFoundError:  # pragma: no cover - a source tree without install
        return Path(__file__).resolve().parents[2] / "templates"


def search_path(templates_dir: str | Path | None) -> list[Path]:
    """The template folders, the user's first.

    Raises
    ------
    ReportError
        If ``templates_dir`` is given but is not a folder.
    """
    dirs = []
    if templates_dir is not None:
        d = Path(templates_dir)
        if not d.exists():
            raise ReportError(f"--templates {d}: no such folder")
        if not d.is_dir():
            raise ReportError(f"--templates {d}: not a folder; expected a folder of *.html.j2 "
                              "templates and *.css stylesheets")
        dirs.append(d.resolve())
    dirs.append(default_templates_dir().resolve())
    return dirs


def environment(dirs: list[Path]):
    """The jinja2 environment on the search path."""
    from jinja2 import ChoiceLoader, Environment, FileSystemLoader, StrictUndefined

    env = Environment(
        loader=ChoiceLoader([FileSystemLoader(str(d)) for d in dirs]),
        autoescape=True,
        undefined=StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    env.filters["num"] = fmt_value
    env.filters["fixed"] = fmt_fixed
    env.filters["expected"] = fmt_expected

    def asset_url(name: str) -> str:
        """URL of a file of the template folders (a logo), the user's first."""
        for d in dirs:
            p = (d / name).resolve()
            if p.is_file() and p.is_relative_to(d):
                return p.as_uri()
        raise ReportError(f"asset_url({name!r}): no such file in the templates "
                          f"({', '.join(map(str, dirs))})")

    env.globals["asset_url"] = asset_url
    return env


def _template_location(exc: BaseException) -> str | None:
    """``file:line`` of the innermost template frame of an exception raised while rendering."""
    loc = None
    tb = exc.__traceback__
    while tb is not None:
        name = tb.tb_frame.f_code.co_filename
        if name.endswith((".j2", ".html", ".css")):
            loc = f"{name}:{tb.tb_lineno}"
        tb = tb.tb_next
    return loc


def render_template(env, name: str, context: dict) -> str:
    """Render a template; every template problem is one line of ReportError."""
    from jinja2 import TemplateError, TemplateNotFound, TemplateSyntaxError

    try:
        return env.get_template(name).render(context)
    except TemplateSyntaxError as exc:
        where = exc.filename or exc.name or name
        raise ReportError(f"{where}:{exc.lineno}: template syntax error: {exc.message}") from None
    except TemplateNotFound as exc:
        raise ReportError(f"template {exc.name!r} not found (search path: "
                          f"{', '.join(env.loader.loaders[i].searchpath[0] for i in range(len(env.loader.loaders)))})"
                          ) from None
    except ReportError:
        raise
    except (TemplateError, TypeError, ValueError, AttributeError, KeyError, IndexError) as exc:
        where = _template_location(exc) or name
        message = " ".join(str(exc).split()) or type(exc).__name__
        raise ReportError(f"{where}: template error: {message}") from None


def stylesheets(env) -> list[tuple[str, str]]:
    """(css text, its folder) of ``report.css`` and of ``custom.css`` if any."""
    return _styles(env, STYLESHEET)


def _styles(env, main: str) -> list[tuple[str, str]]:
    from jinja2 import TemplateNotFound

    out = []
    for name in (main, CUSTOM_STYLESHEET):
        try:
            source, filename, _ = env.loader.get_source(env, name)
        except TemplateNotFound:
            if name == main:
                raise ReportError(f"stylesheet {name!r} not found in the templates") from None
            continue
        out.append((source, str(Path(filename).parent)))
    return out


def render_with_contents(env, name: str, context: dict) -> str:
    """Render twice: the second time with ``toc``, the headings the first render made, and
    ``tables``, its numbered tables (the list of tables)."""
    first = render_template(env, name, {**context, "toc": [], "tables": []})
    return render_template(env, name, {**context, "toc": headings(first),
                                       "tables": numbered_tables(first)})


# ------------------------------------------------------------------- the URL fetcher


def _fetcher_base():
    try:
        from weasyprint.urls import URLFetcher

        return URLFetcher
    except ImportError:  # pragma: no cover - weasyprint < 66
        return object


class LocalFetcher(_fetcher_base()):
    """weasyprint's URL fetcher that only reads local files inside the allowed folders.

    Every refused URL is kept in :attr:`refused`; every URL asked in :attr:`asked`.
    """

    def __init__(self, roots):
        try:
            super().__init__(fail_on_errors=False)
        except TypeError:  # pragma: no cover
            super().__init__()
        self.roots = [Path(r).resolve() for r in roots]
        self.asked: list[str] = []
        self.refused: list[str] = []

    def _allowed(self, url: str) -> Path | None:
        parsed = urlparse(url)
        if parsed.scheme != "file" or parsed.netloc not in ("", "localhost"):
            return None
        path = Path(unquote(parsed.path)).resolve()
        if not path.is_file():
            return None
        if any(path.is_relative_to(r) for r in self.roots):
            return path
        return None

    def fetch(self, url, headers=None):
        self.asked.append(url)
        path = self._allowed(url)
        if path is None:
            self.refused.append(url)
            raise ValueError(f"refused: {url} (only local files of the run and the templates)")
        mime = mimetypes.guess_type(path.name)[0] or "application/octet-stream"
        from weasyprint.urls import URLFetcherResponse

        return URLFetcherResponse(path.as_uri(), body=path.read_bytes(),
                                  headers={"Content-Type": mime})

    def __call__(self, url):
        return self.fetch(url)


def write_pdf(html: str, base_dir: Path, out_pdf: Path, css: list[tuple[str, str]],
              roots, fetcher: LocalFetcher | None = None,
              progress: Progress | None = None) -> int:
    """Lay out the HTML and write the PDF; returns the number of pages.

    ``progress`` is told the two stages, ``"Layout"`` and ``"Writing the PDF"``, neither
    with a count (see :mod:`campaign.progress`).
    """
    import logging

    from weasyprint import CSS, HTML

    progress = progress or no_progress
    progress("Layout", 0, None)
    fetcher = fetcher or LocalFetcher(roots)
    logging.getLogger("weasyprint").setLevel(logging.ERROR)
    sheets = [CSS(string=text, base_url=Path(folder).as_uri() + "/", url_fetcher=fetcher)
              for text, folder in css]
    doc = HTML(string=html, base_url=base_dir.resolve().as_uri() + "/",
               url_fetcher=fetcher).render(stylesheets=sheets)
    progress("Writing the PDF", 0, None, f"{len(doc.pages)} pages")
    tmp = out_pdf.with_name(f".{out_pdf.name}.{os.getpid()}.tmp")
    try:
        doc.write_pdf(tmp)
        os.replace(tmp, out_pdf)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise ReportError(f"{out_pdf}: cannot write the PDF ({exc.strerror})") from None
    return len(doc.pages)


# ------------------------------------------------------------------- the report


def render_report(run_dir, out_pdf=None, templates_dir=None, keep_html: bool = False,
                  progress: Progress | None = None, force: bool = False) -> ReportOutput:
    """Render a run folder into a PDF report.

    Parameters
    ----------
    run_dir : path
        The run folder (``campaign run``'s output, simulation or bench).
    out_pdf : path, optional
        The PDF to write; ``RUN_DIR/report.pdf`` if absent. An existing file is replaced
        only if it is a report this run's manifest records, unchanged since (or ``force``).
    templates_dir : path, optional
        A folder of templates and stylesheets that replace the defaults of the same name.
    keep_html : bool
        Keep the intermediate HTML (``<pdf>.html``) and its figures (``<pdf stem>_files/``).
    progress : callable(stage, done, total, item), optional
        Told each stage: reading the run, the analysis, the HTML, each figure, the layout,
        writing the PDF (see :mod:`campaign.progress`).
    force : bool
        Replace an existing ``out_pdf`` (and HTML, figure folder) that is not the tool's own.

    Returns
    -------
    ReportOutput

    Raises
    ------
    ReportError
        A bad templates folder, a template error (file and line), a malformed discussion
        file, an output that would replace a file the tool did not write.
    RunError
        A missing or invalid run folder.
    """
    from ..run_folder import (
        figures_folder,
        guard_read,
        open_run,
        publish_figures,
        record_report,
        stale_reports,
    )
    from .context import build_context
    from .discussion import ensure_discussion, parse_discussion

    t0 = time.perf_counter()
    progress = progress or no_progress
    progress("Reading the run", 0, None, str(run_dir))
    run = open_run(run_dir)
    warnings = list(run.warnings) + stale_reports(run)
    dirs = search_path(templates_dir)
    env = environment(dirs)
    out_pdf = Path(out_pdf) if out_pdf is not None else run.folder / "report.pdf"
    html_out = out_pdf.with_suffix(".html")
    assets_out = out_pdf.parent / f"{out_pdf.stem}_files"
    figures_out = figures_folder(out_pdf)
    _check_targets(run, out_pdf, html_out if keep_html else None,
                   assets_out if keep_html else None, force, figures_out)
    plan = run.plan
    tests = [plan.test(n) for n in run.test_numbers]
    with guard_read(run, "the report"):
        observations = {n: run.analysis(n).observations for n in run.test_numbers}
    disc_path, stub_written = ensure_discussion(run.folder, plan, tests, observations,
                                                run.source)
    try:
        discussion = parse_discussion(disc_path, run.test_numbers)
        progress("Analysis", 0, None)
        with guard_read(run, "the report"):
            context, jobs = build_context(run, discussion)
        css = stylesheets(env)

        cleanup = tempfile.mkdtemp(prefix="campaign-report-")
        base = Path(cleanup)
        assets = base / f"{out_pdf.stem}_files"
        try:
            assign_files(jobs, assets)
            progress("HTML", 0, None)
            html = render_with_contents(env, "report.html.j2", context)  # template errors first
            with guard_read(run, "the report's figures"):
                png = make_figures(jobs, assets, progress, background_png=True)
            fetcher = LocalFetcher([run.folder, assets, *dirs])
            try:
                pages = write_pdf(html, base, out_pdf, css, None, fetcher, progress)
            except BaseException:
                wait_png(png, cancel=True)
                raise
            wait_png(png)
            try:
                figure_files = publish_figures(assets, figures_out,
                                               f"figures of {out_pdf.name}, made by campaign")
            except OSError as exc:
                raise ReportError(f"{figures_out}: cannot write the figures "
                                  f"({exc.strerror or exc}); the earlier ones are left as "
                                  "they were") from None
            html_path = None
            if keep_html:  # beside the PDF, with its figures (the tool's own folder, marked)
                from ..run_folder import ASSETS_MARK

                (assets / ASSETS_MARK).write_text(f"figures of {out_pdf.name}, made by campaign\n")
                if assets_out.exists():
                    shutil.rmtree(assets_out)
                shutil.copytree(assets, assets_out)
                html_path = html_out
                html_path.write_text(_with_styles(html, css), encoding="utf-8")
        finally:
            shutil.rmtree(cleanup, ignore_errors=True)
    except BaseException:  # a failed report leaves the folder as it was
        if stub_written:
            disc_path.unlink(missing_ok=True)
        raise
    record_report(run.folder, out_pdf, html_path, figures_out, figure_files)
    _write_drafts(out_pdf.parent / context["discussion"]["drafts_file"],
                  context["discussion"]["drafts"])
    return ReportOutput(out_pdf, html_path, disc_path, pages, len(jobs),
                        time.perf_counter() - t0, list(warnings), figures_out)


def _write_drafts(path: Path, drafts) -> None:
    """The closing chapters' drafts beside the report (rewritten on each render)."""
    try:
        path.write_text(drafts.markdown(), encoding="utf-8")
    except OSError as exc:
        raise ReportError(f"{path}: cannot write the drafts ({exc.strerror})") from None


def _check_targets(run, pdf: Path, html: Path | None, assets: Path | None, force: bool,
                   figures: Path | None = None) -> None:
    """The report may replace only what the tool wrote itself (or anything, with force)."""
    from ..run_folder import own_assets, own_file

    if pdf.suffix.lower() != ".pdf":
        raise ReportError(f"--out {pdf}: expected a file name ending in .pdf")
    if pdf.is_dir():
        raise ReportError(f"--out {pdf}: is a folder; expected a PDF file name")
    if not pdf.parent.is_dir():
        raise ReportError(f"--out {pdf}: no such folder {pdf.parent}")
    if force:
        return
    for path in (pdf, html):
        if path is not None and path.exists() and not own_file(run, path):
            raise ReportError(f"{path}: exists and is not a report this run made (or it was "
                              "changed since); not replaced: choose another --out, or --force")
    for folder in (assets, figures):
        if folder is not None and folder.exists() and not own_assets(folder):
            raise ReportError(f"{folder}: exists and is not a figure folder this tool made; "
                              "not replaced: choose another --out, or --force")


def _with_styles(html: str, css: list[tuple[str, str]]) -> str:
    """The HTML with its stylesheets inlined (the kept HTML reads alone in a browser)."""
    from markupsafe import escape

    style = "\n".join(f"<style>/* {escape(folder)} */\n{text}\n</style>" for text, folder in css)
    return html.replace("</head>", style + "\n</head>", 1)
