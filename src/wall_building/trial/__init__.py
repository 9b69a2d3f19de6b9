"""Trials: the simulated runs a user starts with `make trial`, their flights and reports."""
