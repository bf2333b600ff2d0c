"""SentenceEncoder on the packaged all-MiniLM-L6-v2."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ovsg.encoders import ENCODERS, SentenceEncoder


@pytest.fixture(scope="module")
def minilm() -> SentenceEncoder:
    return SentenceEncoder()


def test_packaged_model(minilm: SentenceEncoder) -> None:
    assert ENCODERS.get("minilm") is SentenceEncoder
    assert minilm.encoder_id == "minilm:all-MiniLM-L6-v2"
    x = minilm.encode(["cup", "mug", "sofa"])
    assert x.shape == (3, 384) and x.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(x, axis=1), 1.0, atol=1e-5)
    # Observed: cup/mug 0.71, cup/sofa 0.31.
    assert x[0] @ x[1] > x[0] @ x[2]


def test_cache_encodes_each_string_once(minilm: SentenceEncoder, monkeypatch: pytest.MonkeyPatch) -> None:
    seen: list[str] = []
    encode_batch = minilm._encode_batch

    def counting(texts: list[str]) -> np.ndarray:
        seen.extend(texts)
        return encode_batch(texts)

    monkeypatch.setattr(minilm, "_encode_batch", counting)
    first = minilm.encode(["a blue kettle", "a blue kettle", "a stool"])
    second = minilm.encode(["a stool", "a blue kettle"])
    assert sorted(seen) == ["a blue kettle", "a stool"]
    np.testing.assert_array_equal(first[0], first[1])
    np.testing.assert_array_equal(second, first[[2, 0]])


def test_empty_string(minilm: SentenceEncoder) -> None:
    with pytest.raises(ValueError, match="empty"):
        minilm.encode(["mug", " "])


def test_missing_model_path(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="not a sentence-transformers model folder"):
        SentenceEncoder(model_path=str(tmp_path / "nowhere"))
