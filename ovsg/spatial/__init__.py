"""Spatial language: frames, geometric rules, and the spatial scorers (rule baseline and trained SRP)."""

from ovsg.spatial import srp_scorer  # noqa: F401  (registers "srp"; torch loads only when it is built)
