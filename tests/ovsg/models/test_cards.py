"""Exports are reproducible files: the same weights give the same bytes, so sha256 compares checkpoints."""

from __future__ import annotations

import hashlib
from pathlib import Path

import torch

from ovsg.models import create_model, export, read_card


def test_the_same_weights_export_to_the_same_bytes(tmp_path: Path) -> None:
    torch.manual_seed(0)
    model = create_model("srp_base", hidden=8, head_hidden=8).eval()
    digests = set()
    for i in range(6):  # safetensors wrote a two-key metadata map in a random order on each save
        weights = export(model, tmp_path / f"m{i}", {"experiment": "test"})
        digests.add(hashlib.sha256(weights.read_bytes()).hexdigest())
    assert len(digests) == 1
    assert read_card(tmp_path / "m0")["arch"] == "srp"  # the card names the architecture
