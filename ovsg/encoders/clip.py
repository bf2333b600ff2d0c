"""CLIP text-tower encoder, for features that must live in CLIP's image-text space."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from ovsg.encoders.base import ENCODERS, ImageTextEncoder

log = logging.getLogger(__name__)

#: Strings per forward pass; bounds activation memory (context length 77 per string).
_BATCH = 64


@ENCODERS.register("clip")
class ClipTextEncoder(ImageTextEncoder):
    """Encodes strings with the text tower of an open_clip model.

    No CLIP weights ship with ovsg, so ``pretrained`` is required: a local checkpoint
    file (what works offline) or an open_clip tag (which downloads from a hub).
    """

    def __init__(self, model: str, pretrained: str = "", model_config: str = "", device: str = "cpu") -> None:
        """Check the weights exist before building, so a missing checkpoint fails clearly.

        Args:
            model: open_clip architecture name, e.g. ``"ViT-B-32"``.
            pretrained: A local checkpoint file (``.pt``, ``.bin``, ``.safetensors``)
                or an open_clip tag.
            model_config: Optional open_clip model-config JSON for an architecture open_clip
                does not ship; open_clip names it after the file stem, which must equal ``model``.
            device: Torch device for the text tower.
        """
        super().__init__()
        import open_clip

        model = model.replace("/", "-")  # open_clip's own spelling: "ViT-B/32" is "ViT-B-32"
        if model_config:
            if not Path(model_config).is_file():
                raise FileNotFoundError(
                    f"clip: model_config {model_config!r} not found; pass the path of an "
                    "open_clip model-config JSON, or leave it empty for a built-in architecture"
                )
            if Path(model_config).stem != model:
                raise ValueError(
                    f"clip: open_clip registers {model_config!r} as {Path(model_config).stem!r}, "
                    f"not model={model!r}; name the file {model}.json"
                )
            open_clip.add_model_config(model_config)
        config = open_clip.get_model_config(model)
        if config is None:
            raise ValueError(
                f"clip: unknown open_clip architecture {model!r}; use a name from "
                "open_clip.list_models() or pass model_config=<path to a JSON named after it>"
            )
        if not (Path(pretrained).is_file() or open_clip.is_pretrained_cfg(model, pretrained)):
            raise ValueError(
                f"clip: pretrained={pretrained!r} is neither an existing checkpoint file nor an "
                f"open_clip tag for {model}; no CLIP weights ship with ovsg, so pass "
                "pretrained=<path to a local checkpoint> "
                "(tags download from a hub, which fails offline)"
            )
        self.encoder_id = f"clip:{model}:{Path(pretrained).name}"
        self.dim = int(config["embed_dim"])
        self._device = device
        self._model = open_clip.create_model(model, pretrained=pretrained, device=device).eval()
        self._tokenizer = open_clip.get_tokenizer(model)
        self.logit_scale = float(self._model.logit_scale.detach().exp())
        log.info("loaded %s (dim %d) on %s", self.encoder_id, self.dim, device)

    def _encode_batch(self, texts: list[str]) -> np.ndarray:
        """Shapes: returns (len(texts), dim), unit rows."""
        import torch

        chunks = []
        with torch.no_grad():
            for start in range(0, len(texts), _BATCH):
                tokens = self._tokenizer(texts[start : start + _BATCH]).to(self._device)
                features = self._model.encode_text(tokens, normalize=True)
                chunks.append(features.float().cpu().numpy())
        return np.concatenate(chunks)
