"""ClipTextEncoder on a tiny random open_clip model saved to a temporary checkpoint."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ovsg.encoders import ENCODERS, ClipTextEncoder

TINY = "ovsg-test-tiny-clip"
TINY_CONFIG = {
    "embed_dim": 16,
    "vision_cfg": {"image_size": 32, "layers": 1, "width": 32, "head_width": 16, "patch_size": 16},
    "text_cfg": {"context_length": 77, "vocab_size": 49408, "width": 32, "heads": 2, "layers": 1},
}
TEXTS = ["a red mug", "a sofa", "a red mug"]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, np.ndarray]:
    """Config path, checkpoint path, and the saved model's own features for TEXTS."""
    import open_clip
    import torch

    folder = tmp_path_factory.mktemp("clip")
    config = folder / f"{TINY}.json"
    config.write_text(json.dumps(TINY_CONFIG))
    open_clip.add_model_config(config)
    torch.manual_seed(0)
    model = open_clip.create_model(TINY).eval()
    checkpoint = folder / "tiny.pt"
    torch.save(model.state_dict(), checkpoint)
    with torch.no_grad():
        expected = model.encode_text(open_clip.get_tokenizer(TINY)(TEXTS), normalize=True)
    return config, checkpoint, expected.numpy()


def test_encodes_like_the_saved_model(tiny: tuple[Path, Path, np.ndarray]) -> None:
    config, checkpoint, expected = tiny
    encoder = ClipTextEncoder(model=TINY, model_config=str(config), pretrained=str(checkpoint))
    assert ENCODERS.get("clip") is ClipTextEncoder
    assert encoder.encoder_id == f"clip:{TINY}:tiny.pt" and encoder.dim == 16
    x = encoder.encode(TEXTS)
    assert x.shape == (3, 16) and x.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(x, axis=1), 1.0, atol=1e-5)
    np.testing.assert_allclose(x, expected, atol=1e-5)
    np.testing.assert_array_equal(x[0], x[2])


@pytest.mark.parametrize("pretrained", ["", "/no/such/checkpoint.pt", "not-a-tag"])
def test_missing_weights(tiny: tuple[Path, Path, np.ndarray], pretrained: str) -> None:
    config, _, _ = tiny
    with pytest.raises(ValueError, match="local checkpoint"):
        ClipTextEncoder(model=TINY, model_config=str(config), pretrained=pretrained)


def test_unknown_architecture(tiny: tuple[Path, Path, np.ndarray]) -> None:
    _, checkpoint, _ = tiny
    with pytest.raises(ValueError, match="unknown open_clip architecture"):
        ClipTextEncoder(model="no-such-arch", pretrained=str(checkpoint))


def test_config_must_be_named_after_model(tiny: tuple[Path, Path, np.ndarray]) -> None:
    config, checkpoint, _ = tiny
    with pytest.raises(ValueError, match="name the file other.json"):
        ClipTextEncoder(model="other", model_config=str(config), pretrained=str(checkpoint))
