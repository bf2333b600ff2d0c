"""The text-encoder interface and the per-process cache every encoder goes through.

Every feature in a scene or query graph is a unit vector from some ``TextEncoder``;
distances are ``1 - dot`` between vectors of the same encoder (METHOD.md).
"""

from __future__ import annotations

import inspect
import logging
from abc import ABC, abstractmethod
from collections.abc import Sequence

import numpy as np

from ovsg.registry import Registry

log = logging.getLogger(__name__)

ENCODERS: Registry[type[TextEncoder]] = Registry("encoder")


class TextEncoder(ABC):
    """Maps strings to unit-norm float32 vectors, encoding each distinct string once.

    Subclasses implement ``_encode_batch``; callers use ``encode``, which serves
    repeated strings from an in-process cache (scene graphs repeat labels a lot,
    and queries repeat across a benchmark).
    """

    #: Stable identifier of the weights, e.g. ``"minilm:all-MiniLM-L6-v2"``; stored in checkpoints.
    encoder_id: str
    #: Feature dimension D.
    dim: int

    def __init__(self) -> None:
        self._cache: dict[str, np.ndarray] = {}

    @abstractmethod
    def _encode_batch(self, texts: list[str]) -> np.ndarray:
        """Encode distinct, non-empty strings.

        Shapes:
            returns: (len(texts), dim), float32, rows of unit norm (or zero when nothing is known).
        """

    def encode(self, texts: Sequence[str]) -> np.ndarray:
        """Encode strings, reusing cached vectors.

        Shapes:
            returns: (len(texts), dim) float32.
        """
        if isinstance(texts, str):
            raise TypeError("encode() takes a sequence of strings, not one string")
        bad = [t for t in texts if not isinstance(t, str)]
        if bad:
            raise ValueError(f"{self.encoder_id}: can only encode strings, got {bad[0]!r}")
        missing = sorted({t for t in texts if t not in self._cache})
        if missing:
            empty = [t for t in missing if not t.strip()]
            if empty:
                raise ValueError(f"{self.encoder_id}: cannot encode an empty string")
            vectors = np.asarray(self._encode_batch(missing), dtype=np.float32)
            if vectors.shape != (len(missing), self.dim):
                raise RuntimeError(
                    f"{self.encoder_id} returned shape {vectors.shape}, expected {(len(missing), self.dim)}"
                )
            for text, vector in zip(missing, vectors):
                self._cache[text] = vector
        if not texts:
            return np.zeros((0, self.dim), dtype=np.float32)
        return np.stack([self._cache[t] for t in texts])

    def cache_mark(self) -> int:
        """A mark of the cache as it is now, for ``forget_since``."""
        return len(self._cache)

    def forget_since(self, mark: int) -> None:
        """Drop every string first encoded after ``cache_mark()`` returned ``mark`` (0: the whole cache).

        Why: a vector's last bits depend on the batch it was encoded in, so a cache makes results
        depend on what the process encoded before. A benchmark shard that starts from the same
        mark in every process computes the same bits however the shards are spread over processes.
        """
        for text in list(self._cache)[mark:]:  # dicts keep insertion order
            del self._cache[text]

    def encode_one(self, text: str) -> np.ndarray:
        """Shapes: returns (dim,)."""
        return self.encode([text])[0]

    def knows_word(self, word: str) -> bool:
        """Whether ``word`` is whole in the encoder's vocabulary (not pieced together from fragments).

        A reader of a fixed vocabulary (the SRP's phrase check) trusts only such words; an encoder
        without a word vocabulary says True.
        """
        return True


class ImageTextEncoder(TextEncoder):
    """The text tower of an image-text model (CLIP): its features compare with the model's image features,
    so it can read query names against a scene's instance features."""

    #: The model's trained temperature (CLIP: 100): nats of its zero-shot softmax per unit of cosine.
    logit_scale: float


_INSTANCES: dict[tuple[type[TextEncoder], tuple[tuple[str, object], ...]], TextEncoder] = {}


def create_encoder(name: str, **options: str) -> TextEncoder:
    """Build (once per process) the encoder registered as ``name`` with string options.

    The same ``(name, options)`` always returns the same instance, so its cache and
    its loaded weights are shared by every graph and query in the process.
    """
    cls = ENCODERS.get(name)
    try:
        bound = inspect.signature(cls).bind(**options)
    except TypeError as err:
        raise ValueError(f"encoder {name!r} does not take options {sorted(options)}: {err}") from None
    bound.apply_defaults()  # so that an option given at its default shares the instance
    key = (cls, tuple(sorted(bound.arguments.items())))
    if key not in _INSTANCES:
        log.info("loading encoder %s %s", name, options or "")
        _INSTANCES[key] = cls(**options)
    return _INSTANCES[key]
