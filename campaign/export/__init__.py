"""Export the validated model as the stability programs' standard governor-turbine models.

:mod:`.models` declares the standard models (HYGOV, WPIDHY), :mod:`.kernel` integrates them on
the campaign's test bench, :mod:`.simulate` runs one bench test, :mod:`.mapping` maps the
plan's model onto them, :mod:`.fit` fits them to the validated model, :mod:`.bases` converts
to the programs' per-unit bases, :mod:`.formats` writes and reads PSS/E ``.dyr``, PSLF
``.dyd`` and CIM (CGMES RDF/XML) records, and :mod:`.export` does it all for a run folder.
"""
