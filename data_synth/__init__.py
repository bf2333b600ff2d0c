"""Synthetic data generators for training (never imported by ``ovsg``).

Every generator takes ``(cfg, rng)`` and can write its output with a ``manifest.json``
(generator, version, seed, counts). Bump ``DATA_SYNTH_VERSION`` when a generator's
output for a given config and seed changes; checkpoints record it.
"""

from __future__ import annotations

DATA_SYNTH_VERSION = "2"
