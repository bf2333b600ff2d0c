"""SRPLitModule: trains an ``ovsg`` SRPModel (held as ``self.model``) with binary cross-entropy.

Every pose pair of a batch is scored against every phrase feature of the batch; the
label of (pair, phrase) is whether all base relations the phrase asserts hold for the
pair (the relations come from the rules, in the pair's frame). The pose goes through
``normalise_pose`` here exactly as in ``ovsg.spatial.srp_scorer``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import lightning as L
import torch
import torch.nn.functional as F

from ovsg.evaluation.srp_report import binary_auroc
from ovsg.models.srp import SRPConfig, SRPModel
from train.optim import OptimConfig, adamw_warmup_cosine
from train.run import primitive


def phrase_targets(relations: torch.Tensor, masks: torch.Tensor) -> torch.Tensor:
    """1 where a pair satisfies every relation a phrase asserts.

    Shapes: relations (B, R) bool, masks (P, R) bool -> (B, P) float
    """
    hits = relations.float() @ masks.float().T  # (B, P): asserted relations that hold
    return (hits == masks.sum(dim=1).float()).float()


@dataclass(frozen=True)
class SRPLoss:
    """BCE plus ``margin_weight`` times the regression of the base relations' margins, clipped to
    +-``margin_clip`` metres (a dense signal for the pose encoder); ``loss:`` in configs/srp/train.yaml."""

    margin_weight: float
    margin_clip: float


class SRPLitModule(L.LightningModule):
    def __init__(self, config: SRPConfig, optim: OptimConfig, loss: SRPLoss) -> None:
        """The dataclasses come from the run config once (``train.run``); hparams keep their plain values."""
        super().__init__()
        self.save_hyperparameters({"model": primitive(config), "optim": primitive(optim), "loss": primitive(loss)})
        self.model = SRPModel(config)
        self.optim = optim
        self.loss = loss
        self._val: list[tuple[torch.Tensor, torch.Tensor]] = []

    def _logits_targets(self, batch: dict[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        pose = self.model.pose_from_boxes(batch["subject"], batch["anchor"])  # (B, 18)
        logits = self.model.grid_logits(pose, batch["text"])  # (B, P)
        return pose, logits, phrase_targets(batch["relations"], batch["masks"])

    def training_step(self, batch: dict[str, torch.Tensor], batch_idx: int) -> torch.Tensor:
        pose, logits, target = self._logits_targets(batch)
        bce = F.binary_cross_entropy_with_logits(logits, target)
        loss = bce
        if self.loss.margin_weight > 0 and self.model.margin_head is not None:
            clip = self.loss.margin_clip
            margin = F.smooth_l1_loss(self.model.margins(pose), batch["margins"].clamp(-clip, clip), beta=0.02)
            loss = bce + self.loss.margin_weight * margin
            self.log("train/margin_loss", margin)
        acc = 100.0 * ((logits > 0).float() == target).float().mean()
        self.log("train/loss", loss, prog_bar=True)
        self.log("train/bce", bce)
        self.log("train/acc", acc, prog_bar=True)
        return loss

    def validation_step(self, batch: dict[str, torch.Tensor], batch_idx: int) -> None:
        _, logits, target = self._logits_targets(batch)
        self._val.append((logits.detach(), target))

    def on_validation_epoch_end(self) -> None:
        if not self._val:
            return
        logits = torch.cat([v[0] for v in self._val])
        target = torch.cat([v[1] for v in self._val])
        self._val.clear()
        # under DDP every process validates the whole set on the same weights: the mean over them is the value
        self.log("val/loss", F.binary_cross_entropy_with_logits(logits, target), sync_dist=True)
        self.log("val/acc", 100.0 * ((logits > 0).float() == target).float().mean(), prog_bar=True, sync_dist=True)
        self.log("val/auroc", binary_auroc(logits.numpy(), target.numpy().astype(bool)), sync_dist=True)

    def configure_optimizers(self) -> dict[str, Any]:
        return adamw_warmup_cosine(self, self.optim)
