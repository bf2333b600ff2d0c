"""GNNScorerLitModule: trains an ``ovsg`` GNNScorerModel (held as ``self.model``) listwise.

Each query's candidates form one softmax; the loss is the cross-entropy of the generated
target against its distractors (ListNet/softmax ranking loss). Validation reports top-1 and
top-3 of the target among the candidates, per query kind, next to OVSG-L's (the prior alone)
on the same tables, so a run shows at once whether the learned scorer beats the likelihood.
"""

from __future__ import annotations

from typing import Any

import lightning as L
import torch
from torch_geometric.utils import scatter

from ovsg.models.gnn import GNNScorerConfig, GNNScorerModel
from train.optim import OptimConfig, adamw_warmup_cosine
from train.run import primitive


def listwise_loss(scores: torch.Tensor, query: torch.Tensor, label: torch.Tensor, n_queries: int) -> torch.Tensor:
    """Mean over queries of -log softmax(scores of the query's candidates)[target].

    Shapes: scores (C,), query (C,) in [0, Q), label (Q,) positions into scores -> ()
    """
    top = scatter(scores, query, dim=0, dim_size=n_queries, reduce="max").detach()  # (Q,)
    z = torch.exp(scores - top[query])
    log_norm = torch.log(scatter(z, query, dim=0, dim_size=n_queries, reduce="sum")) + top  # (Q,)
    return (log_norm - scores[label]).mean()


def target_rank(scores: torch.Tensor, query: torch.Tensor, label: torch.Tensor) -> torch.Tensor:
    """0 when the target scores highest in its query; ties count against it. Shapes: (C,), (C,), (Q,) -> (Q,)"""
    better = (scores >= scores[label][query]).float()  # (C,)
    n = scatter(better, query, dim=0, dim_size=len(label), reduce="sum")
    return n - 1.0


class GNNScorerLitModule(L.LightningModule):
    def __init__(self, config: GNNScorerConfig, optim: OptimConfig) -> None:
        """The dataclasses come from the run config once (``train.run``); hparams keep their plain values."""
        super().__init__()
        self.save_hyperparameters({"model": primitive(config), "optim": primitive(optim)})
        self.model = GNNScorerModel(config)
        self.optim = optim
        self._val: list[dict[str, torch.Tensor]] = []

    def _scores(self, batch: dict[str, torch.Tensor]) -> torch.Tensor:
        scores, _ = self.model(
            batch["pair_x"], batch["pair_group"], batch["group_x"], batch["group_cand"], batch["cand_x"], batch["prior"]
        )
        return scores

    def training_step(self, batch: dict[str, torch.Tensor], batch_idx: int) -> torch.Tensor:
        scores = self._scores(batch)
        loss = listwise_loss(scores, batch["query"], batch["label"], len(batch["label"]))
        self.log("train/loss", loss, prog_bar=True, batch_size=len(batch["label"]))
        return loss

    def validation_step(self, batch: dict[str, torch.Tensor], batch_idx: int) -> None:
        scores = self._scores(batch)
        q, y = batch["query"], batch["label"]
        self._val.append(
            {
                "loss": listwise_loss(scores, q, y, len(y)) * len(y),
                "rank": target_rank(scores, q, y),
                "prior_rank": target_rank(batch["prior"], q, y),
                "whole": batch["whole"],
            }
        )

    def on_validation_epoch_end(self) -> None:
        if not self._val:
            return
        rank = torch.cat([v["rank"] for v in self._val])
        prior = torch.cat([v["prior_rank"] for v in self._val])
        whole = torch.cat([v["whole"] for v in self._val])
        # under DDP every process validates the whole set on the same weights: the mean over them is the value
        self.log("val/loss", sum(v["loss"] for v in self._val) / len(rank), sync_dist=True)
        self._val.clear()
        for name, mask in (("all", torch.ones_like(whole)), ("whole", whole), ("object-only", ~whole)):
            if mask.any():
                for k in (1, 3):
                    top = 100.0 * (rank[mask] < k).float().mean()
                    self.log(f"val/{name}/top{k}", top, prog_bar=k == 1, sync_dist=True)
                    self.log(f"val/{name}/likelihood_top{k}", 100.0 * (prior[mask] < k).float().mean(), sync_dist=True)

    def configure_optimizers(self) -> dict[str, Any]:
        return adamw_warmup_cosine(self, self.optim)
