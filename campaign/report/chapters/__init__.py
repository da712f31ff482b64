"""The report's context, one module per chapter of the report (the templates' chapters of
the same names), each returning what its template shows and adding its figures to the
report's figure list:

==========================  ===================================================
module                      chapter
==========================  ===================================================
:mod:`.introduction`        title page and introduction: the run, the dates
:mod:`.preparation`         preparation before tests (methodology, section 3)
:mod:`.turbine`             hydraulic turbine model (Figures 1-4, Table 1)
:mod:`.governor`            speed governor model: settings, Figures 5-7, PSS
:mod:`.tests`               tests: one section per test
:mod:`.test_figures`        the figures of a test, by its kind (Figures 8-23)
:mod:`.validation`          model validation, when ``campaign validate`` has run
:mod:`.conclusion`          recommendations and conclusion (discussion.md)
==========================  ===================================================

:mod:`.figure_list` is the one place a chapter asks for a figure; :mod:`.model_curves`
gives the model's curves drawn beside the records (the validation's replays, or
simulations); :mod:`.words` the words they share. The entry point that assembles the whole
context is :func:`campaign.report.context.build_context`.
"""
