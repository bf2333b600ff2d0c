"""Unit feature vectors: every feature in a scene or query graph is one (distances are ``1 - dot``)."""

from __future__ import annotations

import numpy as np


def unit_rows(x: np.ndarray) -> np.ndarray:
    """Scale rows to unit norm; all-zero rows stay zero (an encoder that knows nothing)."""
    x = np.asarray(x, dtype=np.float32)
    norms = np.linalg.norm(x, axis=-1, keepdims=True)
    return np.divide(x, norms, out=np.zeros_like(x), where=norms > 0)
