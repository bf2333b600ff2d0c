"""Shared fixtures: the real packaged encoders (loaded once per session) and the demo scene."""

from __future__ import annotations

import os

import pytest

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("WANDB_MODE", "offline")


@pytest.fixture(scope="session")
def encoders():
    from ovsg.encoders.encoder_set import EncoderSet

    return EncoderSet.from_config()


@pytest.fixture(scope="session")
def demo_graph(encoders):
    from ovsg.scenes import DEMO_SCENE, load_scene_file

    return load_scene_file(DEMO_SCENE).build(encoders)
