"""create_encoder shares one instance per effective configuration and rejects bad options and inputs."""

from __future__ import annotations

import pytest

from ovsg.encoders import create_encoder


def test_default_options_share_the_instance():
    assert create_encoder("glove") is create_encoder("GloVe", path="")


def test_unknown_option_and_unknown_encoder():
    with pytest.raises(ValueError, match="does not take options"):
        create_encoder("glove", colour="red")
    with pytest.raises(ValueError, match="unknown encoder 'glovee'.*choose one of: clip, glove, minilm"):
        create_encoder("glovee")


def test_non_string_input_is_a_clear_error():
    with pytest.raises(ValueError, match="can only encode strings, got None"):
        create_encoder("glove").encode(["like", None])
    with pytest.raises(TypeError, match="not one string"):
        create_encoder("glove").encode("like")
