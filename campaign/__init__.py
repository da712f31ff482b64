"""campaign: speed-governor test campaigns for hydroelectric generating units."""

__version__ = "0.1.0"
