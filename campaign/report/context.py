"""The report's context: everything the templates show, built from a run folder.

:func:`build_context` reads the run (plan, results, traces, validation) and returns the
context dict and the list of figures to make (:class:`~.chapters.figure_list.FigureJob`: an
id, a caption and a function of the data that returns the figure). Each chapter's part is
built by its module of :mod:`campaign.report.chapters`; the figures are drawn by the
renderer, after the HTML, from the one figure list the chapters add to.
"""

from __future__ import annotations

from .chapters.conclusion import closing_chapters
from .chapters.exported import exported_chapter
from .chapters.figure_list import FigureJob, FigureList
from .chapters.governor import governor_chapter, governor_figures
from .chapters.introduction import dates, run_facts
from .chapters.model_curves import ModelCurves
from .chapters.preparation import preparation_chapter
from .chapters.tests import tests_chapter
from .chapters.turbine import turbine_chapter, turbine_figures
from .chapters.validation import validation_chapter
from .discussion import Discussion

__all__ = ["FigureJob", "build_context"]


def build_context(run, discussion: Discussion) -> tuple[dict, list[FigureJob]]:
    """The templates' context and the figures to make, from a run folder.

    The context's keys (the variables of the templates): ``campaign``, ``plan``, ``unit``,
    ``run``, ``dates``, ``prep``, ``turbine``, ``settings``, ``model_figures``, ``tests``,
    ``discussion``, ``validation`` (None without a validation), ``exported`` (None without
    an export) and ``figures`` (every
    figure, in the order of the table of illustrations).
    """
    plan = run.plan
    figures = FigureList()
    curves = ModelCurves(run)
    # the figures are numbered in the chapters' order: the models', the tests', the validation's
    model_figures = {**turbine_figures(figures, run), **governor_figures(figures, plan)}
    tests = tests_chapter(run, discussion, figures, curves)
    validation = validation_chapter(run, figures, curves)
    exported = exported_chapter(run, figures)
    context = {
        "campaign": plan.campaign,
        "plan": plan,
        "unit": plan.unit,
        "run": run_facts(run),
        "dates": dates(plan),
        "prep": preparation_chapter(run),
        "turbine": turbine_chapter(plan),
        "settings": governor_chapter(plan),
        "model_figures": model_figures,
        "tests": tests,
        "discussion": closing_chapters(run, discussion, curves.validation),
        "validation": validation,
        "exported": exported,
        "figures": figures.jobs,
    }
    return context, figures.jobs
