"""The unit model's blocks: conduits, turbine, nonlinear pieces, steady state."""
