"""Figures drawn from saved runs: learning curves over seeds with bands, and policy maps."""
