"""The optimiser every training module here uses: AdamW (no decay on biases and norms), warm-up, cosine."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import lightning as L
import torch


@dataclass(frozen=True)
class OptimConfig:
    """AdamW with linear warm-up and cosine decay; the values are each task's (``optim:`` in its train.yaml)."""

    lr: float
    weight_decay: float
    #: Share of the steps spent warming up linearly to ``lr``.
    warmup: float
    #: The cosine ends at ``min_lr_ratio * lr``.
    min_lr_ratio: float


def adamw_warmup_cosine(module: L.LightningModule, config: OptimConfig) -> dict[str, Any]:
    """``configure_optimizers`` for a module holding its ovsg model as ``module.model``."""
    decay = [p for p in module.model.parameters() if p.ndim >= 2]
    no_decay = [p for p in module.model.parameters() if p.ndim < 2]
    optimizer = torch.optim.AdamW(
        [{"params": decay, "weight_decay": config.weight_decay}, {"params": no_decay, "weight_decay": 0.0}],
        lr=config.lr,
    )
    total = max(1, int(module.trainer.estimated_stepping_batches))
    warm = max(1, int(config.warmup * total))

    def schedule(step: int) -> float:  # linear warm-up, then cosine down to min_lr_ratio
        if step < warm:
            return (step + 1) / warm
        progress = min(1.0, (step - warm) / max(1, total - warm))
        return config.min_lr_ratio + (1 - config.min_lr_ratio) * 0.5 * (1 + math.cos(math.pi * progress))

    scheduler = torch.optim.lr_scheduler.LambdaLR(optimizer, schedule)
    return {"optimizer": optimizer, "lr_scheduler": {"scheduler": scheduler, "interval": "step"}}
