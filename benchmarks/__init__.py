"""Benchmarks: scripts that measure speed and success and write JSON (and PNG) under results/."""
