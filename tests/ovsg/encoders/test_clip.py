"""ClipTextEncoder on a tiny random open_clip model saved to a temporary checkpoint (``tiny_clip``)."""

from __future__ import annotations

import numpy as np
import pytest

from ovsg.encoders import ENCODERS, ClipTextEncoder

TEXTS = ["a red mug", "a sofa", "a red mug"]


def test_encodes_like_the_saved_model(tiny_clip) -> None:
    import open_clip
    import torch

    encoder = ClipTextEncoder(**tiny_clip.options())
    assert ENCODERS.get("clip") is ClipTextEncoder
    assert encoder.encoder_id == f"clip:{tiny_clip.name}:tiny.pt" and encoder.dim == 16
    with torch.no_grad():
        expected = tiny_clip.model.encode_text(open_clip.get_tokenizer(tiny_clip.name)(TEXTS), normalize=True)
        assert encoder.logit_scale == pytest.approx(float(tiny_clip.model.logit_scale.exp()))
    x = encoder.encode(TEXTS)
    assert x.shape == (3, 16) and x.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(x, axis=1), 1.0, atol=1e-5)
    np.testing.assert_allclose(x, expected.numpy(), atol=1e-5)
    np.testing.assert_array_equal(x[0], x[2])


@pytest.mark.parametrize("pretrained", ["", "/no/such/checkpoint.pt", "not-a-tag"])
def test_missing_weights(tiny_clip, pretrained: str) -> None:
    with pytest.raises(ValueError, match="local checkpoint"):
        ClipTextEncoder(**{**tiny_clip.options(), "pretrained": pretrained})


def test_unknown_architecture(tiny_clip) -> None:
    with pytest.raises(ValueError, match="unknown open_clip architecture"):
        ClipTextEncoder(model="no-such-arch", pretrained=str(tiny_clip.checkpoint))


def test_config_must_be_named_after_model(tiny_clip) -> None:
    with pytest.raises(ValueError, match="name the file other.json"):
        ClipTextEncoder(**{**tiny_clip.options(), "model": "other"})
