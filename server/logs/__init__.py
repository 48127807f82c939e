"""Monitors and game logs."""
