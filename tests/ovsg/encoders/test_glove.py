"""GloveEncoder on the packaged GloVe 6B 50d vectors."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pytest

from ovsg.encoders import ENCODERS, GloveEncoder
from ovsg.graph.vectors import unit_rows


@pytest.fixture(scope="module")
def glove() -> GloveEncoder:
    return GloveEncoder()


def cos(encoder: GloveEncoder, a: str, b: str) -> float:
    x = encoder.encode([a, b])
    return float(x[0] @ x[1])


def test_registered_with_shape_and_unit_norm(glove: GloveEncoder) -> None:
    assert ENCODERS.get("glove") is GloveEncoder
    x = glove.encode(["red mug", "likes", "on top of"])
    assert x.shape == (3, 50) and x.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(x, axis=1), 1.0, atol=1e-6)


def test_sentiment_neighbours(glove: GloveEncoder) -> None:
    # Observed: like/likes 0.82, like/love 0.77, like/table 0.54, like/dislike 0.42.
    assert cos(glove, "like", "likes") > 0.8
    assert cos(glove, "like", "love") > cos(glove, "like", "dislike")
    assert cos(glove, "like", "love") > cos(glove, "like", "table")


def test_phrase_is_unit_mean_of_words(glove: GloveEncoder) -> None:
    red, mug = glove.encode(["red", "mug"])
    rows = [glove._rows["red"], glove._rows["mug"]]
    expected = unit_rows(glove._vectors[rows].mean(axis=0, keepdims=True))[0]
    np.testing.assert_allclose(glove.encode_one("Red mug"), expected, atol=1e-6)
    # Word vectors are unit-normalised only after averaging, so this is not mean(red, mug).
    assert not np.allclose(expected, unit_rows((red + mug)[None])[0], atol=1e-3)


def test_tokens_split_clitics_only_for_unknown_words(glove: GloveEncoder) -> None:
    assert glove.tokens("Zoro's sword") == ["zoro", "'s", "sword"]
    assert glove.tokens("don't") == ["do", "n't"]
    assert glove.tokens("o'clock e-mail") == ["o'clock", "e-mail"]


def test_unknown_words_are_reported_and_skipped(glove: GloveEncoder, caplog: pytest.LogCaptureFixture) -> None:
    assert glove.unknown_words("the zxqvw mug") == ["zxqvw"]
    with caplog.at_level(logging.WARNING, logger="ovsg.encoders.glove"):
        vector = glove.encode_one("the zxqvw mug")
    assert "zxqvw" in caplog.text
    np.testing.assert_array_equal(vector, glove.encode_one("the mug"))


def test_all_unknown_gives_zero_vector(glove: GloveEncoder, caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.WARNING, logger="ovsg.encoders.glove"):
        vector = glove.encode_one("zxqvw blorfq")
    np.testing.assert_array_equal(vector, np.zeros(50, dtype=np.float32))
    assert "no known word" in caplog.text


def test_missing_files(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="glove_6B_50d_emb.npy"):
        GloveEncoder(path=str(tmp_path))
