"""Model validation: compare a bench run with its simulation, diagnose, extend the model."""
