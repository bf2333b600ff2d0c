"""The optimiser every training module here uses: AdamW (no decay on biases and norms), warm-up, cosine."""

from __future__ import annotations

import math
from typing import Any

import lightning as L
import torch


def adamw_warmup_cosine(module: L.LightningModule) -> dict[str, Any]:
    """``configure_optimizers`` for a module whose hparams hold lr, weight_decay, warmup and min_lr_ratio."""
    hp = module.hparams
    decay = [p for p in module.model.parameters() if p.ndim >= 2]
    no_decay = [p for p in module.model.parameters() if p.ndim < 2]
    optimizer = torch.optim.AdamW(
        [{"params": decay, "weight_decay": hp.weight_decay}, {"params": no_decay, "weight_decay": 0.0}], lr=hp.lr
    )
    total = max(1, int(module.trainer.estimated_stepping_batches))
    warm = max(1, int(hp.warmup * total))

    def schedule(step: int) -> float:  # linear warm-up, then cosine down to min_lr_ratio
        if step < warm:
            return (step + 1) / warm
        progress = min(1.0, (step - warm) / max(1, total - warm))
        return hp.min_lr_ratio + (1 - hp.min_lr_ratio) * 0.5 * (1 + math.cos(math.pi * progress))

    scheduler = torch.optim.lr_scheduler.LambdaLR(optimizer, schedule)
    return {"optimizer": optimizer, "lr_scheduler": {"scheduler": scheduler, "interval": "step"}}
