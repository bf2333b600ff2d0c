"""Text encoders; importing this package registers every built-in one.

The modules import their heavy dependencies (torch, sentence-transformers, open_clip,
pyarrow) only when an encoder is built, so importing ``ovsg`` stays fast.
"""

from __future__ import annotations

from ovsg.encoders.base import ENCODERS, ImageTextEncoder, TextEncoder, create_encoder
from ovsg.encoders.clip import ClipTextEncoder
from ovsg.encoders.glove import GloveEncoder
from ovsg.encoders.sentence import SentenceEncoder

__all__ = [
    "ENCODERS",
    "ClipTextEncoder",
    "GloveEncoder",
    "ImageTextEncoder",
    "SentenceEncoder",
    "TextEncoder",
    "create_encoder",
]
