"""GNNScorerModel on tiny hand-built MatchTables: shapes, export -> load, permutation invariance."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from ovsg.models import GNNScorerConfig, create_model, export, load
from ovsg.models.factory import state_dicts_close
from ovsg.query.graph import Neighbour, QueryEdge, QueryNode
from ovsg.scorers.gnn_features import CAND_DIM, GROUP_DIM, PAIR_DIM, featurize
from ovsg.scorers.match_table import EdgePairs, MatchTable


def _neighbour(phrase: str, other: str, type_: str = "spatial", other_type: str = "object") -> Neighbour:
    node = QueryNode(other, other_type)
    edge = QueryEdge(QueryNode("cup"), phrase, node, type_)
    return Neighbour((node,), edge, True)


def tiny_table(rng: np.random.Generator, c: int = 4) -> MatchTable:
    """c candidates, a spatial relation with 0-3 pairs per candidate and an abstract one."""
    edges = []
    for nb, kind in (
        (_neighbour("left of", "lamp"), "pose"),
        (_neighbour("likes", "zoro", "abstract", "agent"), "stated"),
    ):
        owner = np.concatenate([np.full(int(rng.integers(0, 4)), i) for i in range(c)]).astype(np.int64)
        p = len(owner)
        edges.append(
            EdgePairs(
                nb, kind, owner, rng.integers(0, 20, p), rng.uniform(0, 1, p), rng.uniform(0, 8, p), np.full(p, -1)
            )
        )
    return MatchTable(np.arange(10, 10 + c), rng.uniform(0, 0.3, c), edges)


def run(model: torch.nn.Module, table: MatchTable) -> tuple[torch.Tensor, torch.Tensor]:
    f = featurize(table)
    with torch.no_grad():
        return model(
            *(torch.from_numpy(a) for a in (f.pair_x, f.pair_group, f.group_x, f.group_cand, f.cand_x, f.prior))
        )


def randomised(**kw: object) -> torch.nn.Module:
    torch.manual_seed(0)
    model = create_model("gnn_base", **kw)
    with torch.no_grad():  # the head starts at zero (= OVSG-L); perturb it so the tests see the network
        for p in model.parameters():
            p.add_(0.1 * torch.randn_like(p))
    return model.eval()


def test_feature_and_score_shapes() -> None:
    table = tiny_table(np.random.default_rng(0))
    f = featurize(table)
    p = sum(len(e.owner) for e in table.edges)
    assert f.pair_x.shape == (p, PAIR_DIM) and f.pair_group.shape == (p,)
    assert f.group_x.shape == (8, GROUP_DIM) and f.cand_x.shape == (4, CAND_DIM) and f.prior.shape == (4,)
    scores, attention = run(randomised(), table)
    assert scores.shape == (4,) and attention.shape == (p,)
    assert torch.isfinite(scores).all()


def test_untrained_model_is_ovsg_l() -> None:
    """With the zero-initialised head the score is log tau_L: the same ranking as the likelihood scorer."""
    from ovsg.scorers.graph_scorers import ScorerParams, likelihood

    table = tiny_table(np.random.default_rng(1))
    torch.manual_seed(0)
    scores, _ = run(create_model("gnn_base").eval(), table)
    tau = likelihood(table, ScorerParams()).scores
    ok = tau > 0  # a candidate with no pair for a relation: OVSG-L gives 0, the prior a clipped floor
    np.testing.assert_allclose(scores.numpy()[ok], np.log(tau[ok]), atol=1e-4)
    assert (scores.numpy()[~ok] < scores.numpy()[ok].min()).all()


def test_no_relations_and_empty_groups() -> None:
    table = MatchTable(np.arange(3), np.array([0.1, 0.2, 0.0]), [])
    scores, attention = run(randomised(), table)
    assert scores.shape == (3,) and attention.shape == (0,)


@pytest.mark.parametrize("preset", ["gnn_base"])
def test_export_load_round_trip(preset: str, tmp_path) -> None:
    model = randomised()
    export(model, tmp_path / "gnn", {"experiment": "test"})
    loaded = load(tmp_path / "gnn")
    assert state_dicts_close(model, loaded)
    table = tiny_table(np.random.default_rng(2))
    torch.testing.assert_close(run(model, table)[0], run(loaded, table)[0])


def _permute(table: MatchTable, rng: np.random.Generator) -> tuple[MatchTable, np.ndarray]:
    """The same table with candidates and every relation's pairs reordered; returns perm (new -> old)."""
    c = len(table.candidates)
    perm = rng.permutation(c)
    inverse = np.argsort(perm)
    edges = []
    for e in table.edges:
        order = rng.permutation(len(e.owner))
        edges.append(
            EdgePairs(
                e.neighbour,
                e.kind,
                inverse[e.owner[order]],
                e.scene_node[order],
                e.node_dist[order],
                e.edge_dist[order],
                e.relation[order],
            )
        )
    return MatchTable(table.candidates[perm], table.target_dist[perm], edges), perm


def test_permutation_invariance_over_candidates_and_pairs() -> None:
    rng = np.random.default_rng(3)
    table = tiny_table(rng, c=6)
    model = randomised()
    scores, _ = run(model, table)
    shuffled, perm = _permute(table, rng)
    scores2, _ = run(model, shuffled)
    torch.testing.assert_close(scores2, scores[perm], atol=1e-5, rtol=1e-5)


def test_ablation_and_config_validation() -> None:
    base = tiny_table(np.random.default_rng(4))
    changed = MatchTable(
        base.candidates,
        base.target_dist,
        [
            EdgePairs(e.neighbour, e.kind, e.owner, e.scene_node, e.node_dist, e.edge_dist * 3, e.relation)
            for e in base.edges
        ],
    )
    model = randomised(drop_inputs=("edge_dist",))
    torch.testing.assert_close(run(model, base)[0], run(model, changed)[0])
    with pytest.raises(ValueError, match="drop_inputs"):
        create_model("gnn_base", drop_inputs=("colour",))
    with pytest.raises(ValueError, match="unknown config field"):
        create_model("gnn_base", width=3)


def test_config_input_widths_are_the_featurizer_widths() -> None:
    """The model file keeps literal widths (models import no scorers); they must be the featurizer's."""
    config = GNNScorerConfig()
    assert (config.pair_dim, config.group_dim, config.cand_dim) == (PAIR_DIM, GROUP_DIM, CAND_DIM)
