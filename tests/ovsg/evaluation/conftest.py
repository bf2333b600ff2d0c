"""Fixtures shared by the evaluation tests."""

from __future__ import annotations

import logging

import pytest


@pytest.fixture
def log_levels_restored():
    """An in-process emulated run mutes the ovsg loggers for its lifetime (emulated._Worker); later tests need them."""
    names = ("ovsg.parsing", "ovsg.encoders", "ovsg.grounding", "ovsg.query")
    levels = {name: logging.getLogger(name).level for name in names}
    yield
    for name, level in levels.items():
        logging.getLogger(name).setLevel(level)
