"""Spatial language: frames, geometric rules, and the spatial scorers (rule baseline and trained SRP)."""
