"""Simulation and experiments: the closed-loop simulator (C and python engines), the SIL
plant mirror, scenarios, the main mission, campaigns, long runs, stability margins, run health."""
