"""SRPLitModule: trains an ``ovsg`` SRPModel (held as ``self.model``) with binary cross-entropy.

Every pose pair of a batch is scored against every phrase feature of the batch; the
label of (pair, phrase) is whether all base relations the phrase asserts hold for the
pair (the relations come from the rules, in the pair's frame). The pose goes through
``normalise_pose`` here exactly as in ``ovsg.spatial.srp_scorer``.
"""

from __future__ import annotations

from typing import Any

import lightning as L
import torch
import torch.nn.functional as F

from ovsg.evaluation.srp_report import binary_auroc
from ovsg.models import create_model
from ovsg.models.srp import SRPModel
from train.optim import adamw_warmup_cosine


def phrase_targets(relations: torch.Tensor, masks: torch.Tensor) -> torch.Tensor:
    """1 where a pair satisfies every relation a phrase asserts.

    Shapes: relations (B, R) bool, masks (P, R) bool -> (B, P) float
    """
    hits = relations.float() @ masks.float().T  # (B, P): asserted relations that hold
    return (hits == masks.sum(dim=1).float()).float()


class SRPLitModule(L.LightningModule):
    def __init__(
        self,
        preset: str = "srp_base",
        text_dim: int = 384,
        hidden: int | None = None,
        pose_layers: int | None = None,
        text_layers: int | None = None,
        head_hidden: int | None = None,
        head_layers: int | None = None,
        dropout: float | None = None,
        pose_scale: float | None = None,
        margin_outputs: int | None = None,
        phrase_templates: list[str] | None = None,
        margin_weight: float = 0.5,
        margin_clip: float = 1.0,
        lr: float = 5e-3,
        weight_decay: float = 0.01,
        warmup: float = 0.03,
        min_lr_ratio: float = 0.02,
    ) -> None:
        """Architecture = the preset (``ovsg/model_configs/<preset>.json``) with any non-null field overridden.

        ``text_dim`` is set by the trainer from the text encoder. ``margin_weight`` weighs the auxiliary
        regression of the base relations' margins (clipped to +-``margin_clip`` metres) against the BCE.
        """
        super().__init__()
        self.save_hyperparameters()
        arch = dict(
            hidden=hidden,
            pose_layers=pose_layers,
            text_layers=text_layers,
            head_hidden=head_hidden,
            head_layers=head_layers,
            dropout=dropout,
            pose_scale=pose_scale,
            margin_outputs=margin_outputs,
            phrase_templates=phrase_templates,
        )
        overrides = {k: v for k, v in arch.items() if v is not None}
        self.model: SRPModel = create_model(preset, text_dim=text_dim, **overrides)  # type: ignore[assignment]
        self._val: list[tuple[torch.Tensor, torch.Tensor]] = []

    def _logits_targets(self, batch: dict[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        pose = self.model.pose_from_boxes(batch["subject"], batch["anchor"])  # (B, 18)
        logits = self.model.grid_logits(pose, batch["text"])  # (B, P)
        return pose, logits, phrase_targets(batch["relations"], batch["masks"])

    def training_step(self, batch: dict[str, torch.Tensor], batch_idx: int) -> torch.Tensor:
        pose, logits, target = self._logits_targets(batch)
        bce = F.binary_cross_entropy_with_logits(logits, target)
        loss = bce
        if self.hparams.margin_weight > 0 and self.model.margin_head is not None:
            clip = self.hparams.margin_clip
            margin = F.smooth_l1_loss(self.model.margins(pose), batch["margins"].clamp(-clip, clip), beta=0.02)
            loss = bce + self.hparams.margin_weight * margin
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
        self.log("val/loss", F.binary_cross_entropy_with_logits(logits, target))
        self.log("val/acc", 100.0 * ((logits > 0).float() == target).float().mean(), prog_bar=True)
        self.log("val/auroc", binary_auroc(logits.numpy(), target.numpy().astype(bool)))

    def configure_optimizers(self) -> dict[str, Any]:
        return adamw_warmup_cosine(self)
