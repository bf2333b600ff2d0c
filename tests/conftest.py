"""Shared fixtures: the real packaged encoders (loaded once per session), the demo scene, a tiny CLIP."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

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


#: A tiny open_clip architecture (16-d features; small vision and text towers); no CLIP weights ship.
TINY_CLIP = "ovsg-test-tiny-clip"
TINY_CLIP_CONFIG = {
    "embed_dim": 16,
    "vision_cfg": {"image_size": 32, "layers": 1, "width": 32, "head_width": 16, "patch_size": 16},
    "text_cfg": {"context_length": 77, "vocab_size": 49408, "width": 32, "heads": 2, "layers": 1},
}


@dataclass(frozen=True)
class TinyClip:
    """A random tiny open_clip model saved as a user's checkpoint would be: config JSON and state dict."""

    name: str
    config: Path
    checkpoint: Path
    model: Any  # the open_clip model that was saved, in eval mode

    def flags(self) -> list[str]:
        """The ``ovsg ground`` flags that load it."""
        return ["--encoder", "clip", "--clip-model", self.name, "--clip-config", str(self.config),
                "--clip-checkpoint", str(self.checkpoint)]  # fmt: skip

    def options(self) -> dict[str, str]:
        """The same as ``EncoderConfig.feature_options``."""
        return {"model": self.name, "model_config": str(self.config), "pretrained": str(self.checkpoint)}


@pytest.fixture(scope="session")
def tiny_clip(tmp_path_factory: pytest.TempPathFactory) -> TinyClip:
    import open_clip
    import torch

    folder = tmp_path_factory.mktemp("clip")
    config = folder / f"{TINY_CLIP}.json"
    config.write_text(json.dumps(TINY_CLIP_CONFIG))
    open_clip.add_model_config(config)
    torch.manual_seed(0)
    model = open_clip.create_model(TINY_CLIP).eval()
    checkpoint = folder / "tiny.pt"
    torch.save(model.state_dict(), checkpoint)
    return TinyClip(TINY_CLIP, config, checkpoint, model)
