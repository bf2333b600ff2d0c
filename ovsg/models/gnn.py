"""GNN graph scorer: tau(G_q, G_s^c) learned over the same distances OVSG-L multiplies.

Reads top to bottom: an MLP block, the pair encoder with attention pooling over each
(candidate, query relation) group, the star message passing (one target node per candidate,
one relation node per query relation, relations -> target), the config, the model. Inputs
come from ``ovsg.scorers.gnn_features.featurize`` (a ``MatchTable`` flattened to pairs, groups
and candidates). The score is ``w * log tau_L + head(target node)``: with the head at zero it
is OVSG-L, so the network learns a correction to the paper's likelihood rather than a
ranking from scratch. Trained listwise over each query's candidates (``train/gnn.py``).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import torch
from torch import Tensor, nn

with warnings.catch_warnings():
    # torch_geometric scripts helpers with torch.jit.script at import, which this torch deprecates with a
    # FutureWarning on every `--method gnn` run: nothing a user of ovsg can act on
    warnings.filterwarnings("ignore", message=r".*torch\.jit\.script.* is deprecated", category=FutureWarning)
    from torch_geometric.nn import MessagePassing
    from torch_geometric.utils import scatter, softmax

from ovsg.models.factory import MODELS
from ovsg.models.layers import MLP


class PairPooling(nn.Module):
    """Encode each pair, pool each group with a softmax-weighted sum and a max (``torch_geometric`` scatter)."""

    def __init__(self, config: GNNScorerConfig) -> None:
        super().__init__()
        h = config.hidden
        self.encode = MLP(config.pair_dim, h, h, config.layers, config.dropout)
        self.attend = nn.Linear(h, 1)

    def forward(self, pair_x: Tensor, pair_group: Tensor, n_groups: int) -> tuple[Tensor, Tensor]:
        """Shapes: pair_x: (P, F_p), pair_group: (P,) -> pooled: (G, 2h), attention logits: (P,)"""
        e = torch.relu(self.encode(pair_x))  # (P, h)
        a = self.attend(e).squeeze(-1)  # (P,)
        w = softmax(a, pair_group, num_nodes=n_groups)  # (P,) sums to 1 per group
        att = scatter(w.unsqueeze(-1) * e, pair_group, dim=0, dim_size=n_groups, reduce="sum")  # (G, h)
        mx = scatter(e, pair_group, dim=0, dim_size=n_groups, reduce="max")  # (G, h); empty groups 0
        return torch.cat([att, mx], dim=-1), a


class StarConv(MessagePassing):
    """Relation nodes -> target node: message MLP([x_i, x_j]), mean and max aggregation, residual update."""

    def __init__(self, hidden: int, dropout: float = 0.0) -> None:
        super().__init__(aggr=["mean", "max"])
        self.message_mlp = MLP(2 * hidden, hidden, hidden, 2, dropout)
        self.update_mlp = MLP(3 * hidden, hidden, hidden, 2, dropout)

    def forward(self, x: Tensor, edge_index: Tensor) -> Tensor:
        """Shapes: x: (N, h), edge_index: (2, E) source -> target -> (N, h)"""
        agg = self.propagate(edge_index, x=x)  # (N, 2h)
        return x + self.update_mlp(torch.cat([x, agg], dim=-1))

    def message(self, x_i: Tensor, x_j: Tensor) -> Tensor:  # type: ignore[override]
        return self.message_mlp(torch.cat([x_i, x_j], dim=-1))  # (E, h)


@dataclass(frozen=True)
class GNNScorerConfig:
    #: Width of every hidden layer.
    hidden: int = 64
    #: Linear layers of the pair encoder and of the node encoders.
    layers: int = 2
    #: Rounds of star message passing (relations -> target).
    rounds: int = 1
    dropout: float = 0.0
    #: Input widths of ``ovsg.scorers.gnn_features`` (PAIR_DIM, GROUP_DIM, CAND_DIM; a test checks they agree,
    #: and loading a checkpoint whose widths differ fails: that means another feature version).
    pair_dim: int = 18
    group_dim: int = 20
    cand_dim: int = 8
    #: Inputs switched off (zeroed) for ablations: any of "node_dist", "edge_dist", "target_dist", "prior".
    drop_inputs: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.hidden < 1 or self.layers < 1 or self.rounds < 0:
            raise ValueError(f"GNNScorerConfig: hidden, layers >= 1 and rounds >= 0, got {self}")
        if not 0.0 <= self.dropout < 1.0:
            raise ValueError(f"GNNScorerConfig.dropout must be in [0, 1), got {self.dropout}")
        object.__setattr__(self, "drop_inputs", tuple(self.drop_inputs))
        unknown = set(self.drop_inputs) - set(ABLATIONS)
        if unknown:
            raise ValueError(f"GNNScorerConfig.drop_inputs: unknown {sorted(unknown)}; allowed: {sorted(ABLATIONS)}")


#: Ablation name -> (pair columns, group columns, candidate columns) zeroed; see gnn_features.featurize.
ABLATIONS: dict[str, tuple[tuple[int, ...], tuple[int, ...], tuple[int, ...]]] = {
    # node distance and every likelihood that contains it
    "node_dist": ((0, 3, 4, 5, 6), (0, 1, 4, 5, 6, 7, 8), (5, 6)),
    # edge distance and every likelihood that contains it
    "edge_dist": ((1, 2, 3, 4, 5, 6), (0, 1, 4, 5, 7, 8), (5, 6)),
    "target_dist": ((), (), (0, 1, 2, 5, 6)),
    # the OVSG-L skip term
    "prior": ((), (), ()),
}


@MODELS.register("gnn")
class GNNScorerModel(nn.Module):
    """Scores every candidate of a batch of queries; higher is better (a logit, comparable within a query)."""

    arch = "gnn"
    config_class = GNNScorerConfig

    def __init__(self, config: GNNScorerConfig) -> None:
        super().__init__()
        self.config = config
        h = config.hidden
        self.pairs = PairPooling(config)
        self.relation = MLP(2 * h + config.group_dim, h, h, config.layers, config.dropout)
        self.target = MLP(config.cand_dim, h, h, config.layers, config.dropout)
        self.convs = nn.ModuleList(StarConv(h, config.dropout) for _ in range(config.rounds))
        self.head = MLP(h, h, 1, 2, config.dropout)
        self.prior_weight = nn.Parameter(torch.ones(()))
        nn.init.zeros_(self.head.net[-1].weight)  # start at OVSG-L
        nn.init.zeros_(self.head.net[-1].bias)
        masks = [torch.ones(d) for d in (config.pair_dim, config.group_dim, config.cand_dim)]
        for name in config.drop_inputs:
            for mask, cols in zip(masks, ABLATIONS[name]):
                mask[list(cols)] = 0.0
        self.register_buffer("pair_mask", masks[0], persistent=False)
        self.register_buffer("group_mask", masks[1], persistent=False)
        self.register_buffer("cand_mask", masks[2], persistent=False)
        self.use_prior = "prior" not in config.drop_inputs and not {"node_dist", "edge_dist"} & set(config.drop_inputs)

    def forward(
        self,
        pair_x: Tensor,
        pair_group: Tensor,
        group_x: Tensor,
        group_cand: Tensor,
        cand_x: Tensor,
        prior: Tensor,
    ) -> tuple[Tensor, Tensor]:
        """Candidate scores and pair attention logits (the explanation: which pair played each relation).

        Shapes:
            pair_x: (P, pair_dim), pair_group: (P,) in [0, G), group_x: (G, group_dim),
            group_cand: (G,) in [0, C), cand_x: (C, cand_dim), prior: (C,) -> scores: (C,), attention: (P,)
        """
        n_groups, n_cand = group_x.shape[0], cand_x.shape[0]
        pooled, attention = self.pairs(pair_x * self.pair_mask, pair_group, n_groups)  # (G, 2h), (P,)
        rel = self.relation(torch.cat([pooled, group_x * self.group_mask], dim=-1))  # (G, h)
        tgt = self.target(cand_x * self.cand_mask)  # (C, h)
        x = torch.cat([tgt, rel], dim=0)  # (C + G, h): targets first, then relation nodes
        src = torch.arange(n_groups, device=x.device) + n_cand
        edge_index = torch.stack([src, group_cand])  # (2, G) relation -> its candidate
        for conv in self.convs:
            x = conv(x, edge_index)
        score = self.head(x[:n_cand]).squeeze(-1)  # (C,)
        if self.use_prior:
            score = score + self.prior_weight * prior
        return score, attention
